phrisim_test(test_render test_render.cc decode.cc)
target_link_libraries(test_render PRIVATE phrisim_render mujoco::mujoco PkgConfig::LIBAV
                                          ${CMAKE_DL_LIBS})
