add_library(phrisim_scenario yaml_tree.cc schema.cc convert.cc emit.cc loader.cc)
target_include_directories(phrisim_scenario PUBLIC ${CMAKE_SOURCE_DIR}/src)
# controllers/game.h: the Plant/Weights/ControllerType types and to_string(ControllerType).
target_link_libraries(phrisim_scenario PUBLIC phrisim_common phrisim_controllers PRIVATE yaml-cpp)
phrisim_warnings(phrisim_scenario)
