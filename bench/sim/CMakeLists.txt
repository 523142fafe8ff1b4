# trajectory.csv formatting against a bare std::to_chars + fwrite loop (BENCHMARKS.md).
phrisim_bench(bench_trajectory bench_trajectory.cc)
target_link_libraries(bench_trajectory PRIVATE phrisim_sim)
