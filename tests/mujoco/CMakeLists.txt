phrisim_test(test_mujoco test_admittance.cc test_ur5_model.cc test_mujoco_engine.cc
             test_mujoco_six_dof.cc test_human_wrench.cc)
target_link_libraries(test_mujoco PRIVATE phrisim_mujoco phrisim_controllers urdfdom::urdfdom_model)
