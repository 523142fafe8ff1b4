# Docs that stay true: links and the README synopsis (check_links.py), and every marked
# command block of README.md and docs/*.md run as written (run_doc_commands.py).
add_test(NAME docs_links
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py ${CMAKE_SOURCE_DIR}
                 $<TARGET_FILE:phrisim>)
add_test(NAME docs_commands
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_doc_commands.py
                 ${CMAKE_SOURCE_DIR} $<TARGET_FILE_DIR:phrisim> ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(docs_links PROPERTIES LABELS docs TIMEOUT 60)
set_tests_properties(docs_commands PROPERTIES LABELS "docs;slow" TIMEOUT 900)
