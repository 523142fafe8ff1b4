phrisim_test(test_sim test_linear_loop.cc test_metrics.cc test_trajectory_writer.cc)
target_link_libraries(test_sim PRIVATE phrisim_sim)
