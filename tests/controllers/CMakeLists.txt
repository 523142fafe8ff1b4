phrisim_test(test_controllers test_care.cc test_games.cc test_costs.cc test_small_gemm.cc
             test_checks.cc)
target_link_libraries(test_controllers PRIVATE phrisim_controllers)
