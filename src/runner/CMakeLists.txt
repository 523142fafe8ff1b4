add_library(phrisim_runner output_dir.cc runner.cc stop_signals.cc from_scenario.cc safety.cc
            estimation_summary.cc)
target_link_libraries(phrisim_runner PUBLIC phrisim_sim phrisim_mujoco phrisim_render phrisim_scenario phrisim_io
                                            nlohmann_json::nlohmann_json)
phrisim_warnings(phrisim_runner)
