# Numerical stress corpus: scenario files under cases/, each with its expected outcome in its
# first line, run through the phrisim binary; every "ok" is verified independently.
phrisim_test(test_stress test_stress.cc)
target_compile_definitions(test_stress PRIVATE PHRISIM_BIN="$<TARGET_FILE:phrisim>"
                                               STRESS_CASES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/cases")
target_link_libraries(test_stress PRIVATE nlohmann_json::nlohmann_json yaml-cpp Eigen3::Eigen)
add_dependencies(test_stress phrisim)

# Bounded-memory positions of long runs against the in-memory computation.
phrisim_test(test_position_record test_position_record.cc)
target_link_libraries(test_position_record PRIVATE phrisim_sim)
