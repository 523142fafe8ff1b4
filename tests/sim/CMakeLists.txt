phrisim_test(test_sim test_linear_loop.cc test_metrics.cc test_trajectory_writer.cc test_stepper.cc)
target_link_libraries(test_sim PRIVATE phrisim_sim)
# task.ref_h_schedule end to end (policies, human, loops, runner).
phrisim_test(test_ref_schedule test_ref_schedule.cc)
target_link_libraries(test_ref_schedule PRIVATE phrisim_runner)
# Interaction safety: energy, stability of the sampled loop, passivity, the energy tank.
phrisim_test(test_safety test_safety.cc)
target_link_libraries(test_safety PRIVATE phrisim_runner)
