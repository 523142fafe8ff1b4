add_library(phrisim_sim linear_engine.cc metrics.cc loop.cc trajectory_writer.cc trajectory_table.cc
            stability.cc energy.cc force_sensor.cc)
target_link_libraries(phrisim_sim PUBLIC phrisim_sim_spec phrisim_controllers phrisim_human phrisim_common)
# The sim room's checks of its spec, apart so the scenario loader links them without the loop.
add_library(phrisim_sim_spec sim_check.cc)
target_link_libraries(phrisim_sim_spec PUBLIC phrisim_controllers phrisim_common)
phrisim_warnings(phrisim_sim_spec)
phrisim_warnings(phrisim_sim)
