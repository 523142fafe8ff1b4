phrisim_bench(bench_human bench_human.cc)
target_link_libraries(bench_human PRIVATE phrisim_runner)
# The exact closed-loop generator of the tests makes the recordings.
target_include_directories(bench_human PRIVATE ${CMAKE_SOURCE_DIR}/tests/human_models)
