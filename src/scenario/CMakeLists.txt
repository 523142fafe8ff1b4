add_library(phrisim_scenario yaml_tree.cc schema.cc convert.cc emit.cc loader.cc)
target_include_directories(phrisim_scenario PUBLIC ${CMAKE_SOURCE_DIR}/src)
# Only the types of controllers/game.h are used (no functions): link the room when it exists.
target_link_libraries(phrisim_scenario PUBLIC phrisim_common PRIVATE yaml-cpp)
if(TARGET phrisim_controllers)
  target_link_libraries(phrisim_scenario PUBLIC phrisim_controllers)
endif()
phrisim_warnings(phrisim_scenario)
