add_library(phrisim_runner output_dir.cc runner.cc stop_signals.cc)
target_link_libraries(phrisim_runner PUBLIC phrisim_sim phrisim_mujoco phrisim_render
                                            nlohmann_json::nlohmann_json)
phrisim_warnings(phrisim_runner)
