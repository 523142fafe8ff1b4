# End-to-end tests of the phrisim binary: exit codes, messages, files, determinism.
phrisim_test(test_cli test_cli.cc)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE PHRISIM_BIN="$<TARGET_FILE:phrisim>")
add_dependencies(test_cli phrisim)

# Gains, trajectories and costs against an independent SciPy implementation.
execute_process(COMMAND /usr/bin/python3 -c "import scipy, numpy" RESULT_VARIABLE scipy_missing
                OUTPUT_QUIET ERROR_QUIET)
if(scipy_missing EQUAL 0)
  add_test(NAME reference_check_scipy
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reference_check.py
                   $<TARGET_FILE:phrisim> ${CMAKE_CURRENT_BINARY_DIR}/reference_check)
  # Release only (label slow): it runs the binary ~90 times.
  set_tests_properties(reference_check_scipy PROPERTIES TIMEOUT 900 LABELS slow)
else()
  message(STATUS "python3-scipy missing: the SciPy reference check is not registered")
endif()
