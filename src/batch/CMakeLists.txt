add_library(phrisim_batch batch.cc merge.cc progress.cc records.cc regress.cc)
target_link_libraries(phrisim_batch PUBLIC phrisim_runner Threads::Threads)
phrisim_warnings(phrisim_batch)
# report.md's plots: the installed tree finds the script under share/phrisim/scripts.
install(FILES ${CMAKE_SOURCE_DIR}/scripts/plot_batch.py DESTINATION ${CMAKE_INSTALL_DATADIR}/phrisim/scripts)
install(PROGRAMS ${CMAKE_SOURCE_DIR}/scripts/slurm/phrisim-array.sh DESTINATION ${CMAKE_INSTALL_DATADIR}/phrisim/scripts/slurm)
