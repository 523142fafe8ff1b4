# The MuJoCo UR5 engine, its scene and model checks, and the admittance law it uses.
add_library(phrisim_mujoco
  ../admittance.cc
  mujoco_messages.cc
  mujoco_scene.cc
  mujoco_engine.cc
  human_wrench.cc
  ur5_urdf.cc)
target_include_directories(phrisim_mujoco PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(phrisim_mujoco PUBLIC phrisim_sim phrisim_common Eigen3::Eigen mujoco::mujoco
                                     PRIVATE urdfdom::urdfdom_model)
phrisim_warnings(phrisim_mujoco)
