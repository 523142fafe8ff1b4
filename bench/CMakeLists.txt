find_package(benchmark REQUIRED)

function(phrisim_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)  # support/*.h
  phrisim_warnings(${name})
  target_compile_definitions(${name} PRIVATE PHRISIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endfunction()

foreach(room controllers human_models scenario sim mujoco render batch arbitration estimation memory)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${room}/CMakeLists.txt")
    add_subdirectory(${room})
  endif()
endforeach()
