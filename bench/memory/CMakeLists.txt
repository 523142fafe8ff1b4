# Bounded memory: peak RSS of the phrisim binary (getrusage of the child) on hour-long 1 kHz
# runs and a 1,000-point sweep, against a 1-second run of the same kind as the baseline.
phrisim_bench(bench_memory bench_memory.cc)
target_compile_definitions(bench_memory PRIVATE PHRISIM_BIN="$<TARGET_FILE:phrisim>")
target_link_libraries(bench_memory PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(bench_memory phrisim)
