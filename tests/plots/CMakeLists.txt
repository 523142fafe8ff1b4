# The plot scripts as tools: --help, exit 2 and nothing written for a missing results folder.
add_test(NAME plot_scripts
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_scripts.py
                 ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(plot_scripts PROPERTIES LABELS docs TIMEOUT 120)
