phrisim_test(test_human test_human.cc test_ioc.cc)
# The fit file and CSV readers and the whole-scenario fit live above the room (runner).
target_link_libraries(test_human PRIVATE phrisim_runner)
