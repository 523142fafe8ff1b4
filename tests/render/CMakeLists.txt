phrisim_test(test_render test_render.cc decode.cc)
target_link_libraries(test_render PRIVATE phrisim_render mujoco::mujoco PkgConfig::LIBAV
                                          ${CMAKE_DL_LIBS})
# The cart recording's frame from one GL backend, in its own process (the EGL test compares
# EGL's frame with OSMesa's, which cannot both be used in one process).
add_executable(render_cart_frame render_cart_frame.cc)
target_include_directories(render_cart_frame PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(render_cart_frame PRIVATE
                           PHRISIM_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")
target_link_libraries(render_cart_frame PRIVATE phrisim_render mujoco::mujoco)
phrisim_warnings(render_cart_frame)
target_compile_definitions(test_render PRIVATE
                           PHRISIM_RENDER_CART_FRAME="$<TARGET_FILE:render_cart_frame>")
add_dependencies(test_render render_cart_frame)
