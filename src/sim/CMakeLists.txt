add_library(phrisim_sim linear_engine.cc metrics.cc loop.cc trajectory_writer.cc trajectory_table.cc
            stability.cc energy.cc force_sensor.cc)
target_link_libraries(phrisim_sim PUBLIC phrisim_controllers phrisim_human phrisim_common)
phrisim_warnings(phrisim_sim)
