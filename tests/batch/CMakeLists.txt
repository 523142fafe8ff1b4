# The batch room is tested through the phrisim binary (child processes: kill, signals, shards).
phrisim_test(test_batch test_batch.cc)
target_link_libraries(test_batch PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_batch PRIVATE PHRISIM_BIN="$<TARGET_FILE:phrisim>")
add_dependencies(test_batch phrisim)

# A real single-node Slurm (munged, slurmctld, slurmd started and stopped by the script);
# skipped (exit 77) where slurm-wlm or munge is not installed.
add_test(NAME batch_slurm_array
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:phrisim> ${CMAKE_SOURCE_DIR})
set_tests_properties(batch_slurm_array PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 240)

# Regression against the goldens in tests/golden (regenerate with --update, never automatic).
add_test(NAME regress_paper
         COMMAND $<TARGET_FILE:phrisim> regress
                 ${CMAKE_SOURCE_DIR}/scenarios/paper/sim1.yaml ${CMAKE_SOURCE_DIR}/scenarios/paper/sim2.yaml
                 ${CMAKE_SOURCE_DIR}/scenarios/paper/sim3.yaml ${CMAKE_SOURCE_DIR}/scenarios/paper/fig4.yaml
                 --golden ${CMAKE_SOURCE_DIR}/tests/golden)
add_test(NAME regress_ur5
         COMMAND $<TARGET_FILE:phrisim> regress ${CMAKE_SOURCE_DIR}/scenarios/ur5/experiment.yaml
                 --golden ${CMAKE_SOURCE_DIR}/tests/golden)
# Every shipped scenario (scenarios/**/*.yaml) against its goldens: a new scenario without
# goldens fails here ("golden(s) missing") until `phrisim regress ... --update` made them.
file(GLOB_RECURSE phrisim_shipped_scenarios CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scenarios/*.yaml)
add_test(NAME regress_shipped
         COMMAND $<TARGET_FILE:phrisim> regress ${phrisim_shipped_scenarios} -j 2
                 --golden ${CMAKE_SOURCE_DIR}/tests/golden)
set_tests_properties(regress_paper regress_ur5 regress_shipped PROPERTIES LABELS regress TIMEOUT 600)
