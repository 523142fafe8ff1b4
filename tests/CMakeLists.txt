find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per room; each room's folder adds its own.
function(phrisim_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)  # support/*.h
  phrisim_warnings(${name})
  target_compile_definitions(${name} PRIVATE PHRISIM_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data"
                                             PHRISIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(room common controllers human_models scenario sim mujoco render cli batch arbitration estimation fuzz faults stress python docs plots)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${room}/CMakeLists.txt")
    add_subdirectory(${room})
  endif()
endforeach()
