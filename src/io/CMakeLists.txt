# Small readers of data files (no YAML): the IOC CSV reader.
add_library(phrisim_io ioc_csv.cc)
target_include_directories(phrisim_io PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(phrisim_io PUBLIC phrisim_human phrisim_common)
phrisim_warnings(phrisim_io)
