phrisim_bench(bench_render bench_render.cc)
target_link_libraries(bench_render PRIVATE phrisim_render mujoco::mujoco)
