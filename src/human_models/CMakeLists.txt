add_library(phrisim_human human.cc ioc.cc)
target_link_libraries(phrisim_human PUBLIC phrisim_controllers)
phrisim_warnings(phrisim_human)
