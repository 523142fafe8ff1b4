add_library(phrisim_scenario yaml_tree.cc fields.cc schema.cc convert.cc emit.cc loader.cc
                             key_doc.cc ioc_fit_file.cc)
target_include_directories(phrisim_scenario PUBLIC ${CMAKE_SOURCE_DIR}/src)
# The scenario composes the rooms' specs (controllers/controller_spec.h, human_models/human_spec.h,
# sim/sim_spec.h with its checks in phrisim_sim_spec, render/video_spec.h: header only;
# human_models/ioc.h for the fit file's IocFit).
target_link_libraries(phrisim_scenario PUBLIC phrisim_common phrisim_controllers phrisim_human
                                       phrisim_sim_spec PRIVATE yaml-cpp)
phrisim_warnings(phrisim_scenario)
