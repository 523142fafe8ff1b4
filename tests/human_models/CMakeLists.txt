phrisim_test(test_human test_human.cc test_ioc.cc)
target_link_libraries(test_human PRIVATE phrisim_human)
