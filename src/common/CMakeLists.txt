add_library(phrisim_common atomic_file.cc bounded_read.cc error.cc numfmt.cc paths.cc suggest.cc reference.cc)
target_include_directories(phrisim_common PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(phrisim_common PUBLIC Eigen3::Eigen)
target_compile_definitions(phrisim_common PRIVATE
  PHRISIM_DATA_SOURCE_DIR="${PHRISIM_DATA_SOURCE_DIR}"
  PHRISIM_DATA_INSTALL_DIR="${PHRISIM_DATA_INSTALL_DIR}")
phrisim_warnings(phrisim_common)
