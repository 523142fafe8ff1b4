phrisim_test(test_sim test_linear_loop.cc test_metrics.cc test_trajectory_writer.cc test_stepper.cc)
target_link_libraries(test_sim PRIVATE phrisim_sim)
# task.ref_h_schedule end to end (policies, human, loops, runner).
phrisim_test(test_ref_schedule test_ref_schedule.cc)
target_link_libraries(test_ref_schedule PRIVATE phrisim_runner)
# Interaction safety: energy, stability of the sampled loop, passivity, the energy tank.
phrisim_test(test_safety test_safety.cc)
target_link_libraries(test_safety PRIVATE phrisim_runner)
# Moving references (task.ref_h / ref_r trajectories) end to end.
phrisim_test(test_moving_refs test_moving_refs.cc)
target_link_libraries(test_moving_refs PRIVATE phrisim_runner)
# scenarios/li2019: Li et al. 2019's Nash gains and the sharing rule's convergence.
phrisim_test(test_li2019 test_li2019.cc)
target_link_libraries(test_li2019 PRIVATE phrisim_runner)
# SO(3) helpers (Eigen only) against closed forms.
phrisim_test(test_so3 test_so3.cc)
target_include_directories(test_so3 PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(test_so3 PRIVATE Eigen3::Eigen)
# The force/torque sensor's imperfections (bias, noise, filter, deadband).
phrisim_test(test_force_sensor test_force_sensor.cc)
target_link_libraries(test_force_sensor PRIVATE phrisim_sim)
