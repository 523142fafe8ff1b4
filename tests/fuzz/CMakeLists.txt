# Fuzz targets of every parser that reads user input. Each target is one source file defining
# LLVMFuzzerTestOneInput, built two ways:
#  - always: fuzz_replay_<name>, the target with a tiny main that feeds it every seed and crash
#    regression once (a ctest test, so scripts/test.sh replays them in Release and ASan builds);
#  - with -DPHRISIM_FUZZ=ON under clang (scripts/fuzz.sh): fuzz_<name>, a libFuzzer binary with
#    ASan + UBSan, the libraries instrumented by the top-level PHRISIM_FUZZ flags.
# Seeds: corpus/<name>/ here, plus the shipped scenarios and the test data; crashes found by
# fuzzing go to regressions/<name>/ and stay there.

set(phrisim_fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(fuzz_scenario_libs phrisim_scenario)
set(fuzz_scenario_extends_libs phrisim_scenario)
set(fuzz_set_libs phrisim_scenario)
set(fuzz_ioc_csv_libs phrisim_io)
set(fuzz_ioc_fit_libs phrisim_scenario)
set(fuzz_urdf_libs phrisim_mujoco)

set(fuzz_scenario_seeds ${CMAKE_SOURCE_DIR}/scenarios ${CMAKE_SOURCE_DIR}/tests/data/scenarios)
set(fuzz_scenario_extends_seeds ${CMAKE_SOURCE_DIR}/tests/data/scenarios/extends)
set(fuzz_set_seeds)
set(fuzz_ioc_csv_seeds)
set(fuzz_ioc_fit_seeds ${CMAKE_SOURCE_DIR}/tests/data/scenarios/fits)
set(fuzz_urdf_seeds ${CMAKE_SOURCE_DIR}/models/ur5/ur5.urdf)

set(fuzz_manifest "")
set(phrisim_fuzz_targets fuzz_scenario fuzz_scenario_extends fuzz_set fuzz_ioc_csv fuzz_ioc_fit
                         fuzz_urdf)

foreach(t ${phrisim_fuzz_targets})
  string(REPLACE "fuzz_" "" short ${t})
  set(inputs ${phrisim_fuzz_dir}/corpus/${short} ${${t}_seeds})
  if(EXISTS ${phrisim_fuzz_dir}/regressions/${short})
    list(APPEND inputs ${phrisim_fuzz_dir}/regressions/${short})
  endif()

  add_executable(fuzz_replay_${short} ${t}.cc replay_main.cc)
  target_include_directories(fuzz_replay_${short} PRIVATE ${phrisim_fuzz_dir})
  target_link_libraries(fuzz_replay_${short} PRIVATE ${${t}_libs})
  phrisim_warnings(fuzz_replay_${short})
  add_test(NAME fuzz_replay_${short} COMMAND fuzz_replay_${short} ${inputs})
  # Under ASan the replay needs the fuzzing suppressions (urdfdom's own leak on joint loops).
  set_tests_properties(fuzz_replay_${short} PROPERTIES TIMEOUT 300 LABELS fuzz ENVIRONMENT
                       "LSAN_OPTIONS=suppressions=${phrisim_fuzz_dir}/lsan_fuzz.supp")

  if(PHRISIM_FUZZ)
    add_executable(${t} ${t}.cc)
    target_include_directories(${t} PRIVATE ${phrisim_fuzz_dir})
    target_link_libraries(${t} PRIVATE ${${t}_libs})
    target_link_options(${t} PRIVATE -fsanitize=fuzzer)
    phrisim_warnings(${t})
    # scripts/fuzz.sh reads the seed directories of each target from this file.
    string(REPLACE ";" " " seeds_text "${inputs}")
    string(APPEND fuzz_manifest "${t} ${seeds_text}\n")
  endif()
endforeach()

if(PHRISIM_FUZZ)
  file(WRITE ${CMAKE_BINARY_DIR}/fuzz_targets.txt "${fuzz_manifest}")
  add_custom_target(fuzz_all DEPENDS ${phrisim_fuzz_targets})
endif()
