# trajectory.csv formatting against a bare std::to_chars + fwrite loop (BENCHMARKS.md).
phrisim_bench(bench_trajectory bench_trajectory.cc)
target_link_libraries(bench_trajectory PRIVATE phrisim_sim)
# `phrisim stability` for 6 DOF against the gains solve of the same game (BENCHMARKS.md).
phrisim_bench(bench_safety bench_safety.cc)
target_link_libraries(bench_safety PRIVATE phrisim_sim)
