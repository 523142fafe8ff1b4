# Fault injection: the phrisim binary under output faults (a path that cannot be a directory,
# a file-size limit, a full disk through an LD_PRELOAD shim or a tiny tmpfs) and signals.
add_library(phrisim_fault_shim SHARED fault_shim.c)
target_link_libraries(phrisim_fault_shim PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(phrisim_fault_shim PRIVATE -Wall -Wextra -Werror)
# The shim must not carry the sanitizer runtime (an LD_PRELOADed ASan would come first).
if(PHRISIM_SANITIZE OR PHRISIM_FUZZ)
  target_compile_options(phrisim_fault_shim PRIVATE -fno-sanitize=all)
  target_link_options(phrisim_fault_shim PRIVATE -fno-sanitize=all)
endif()

phrisim_test(test_faults test_faults.cc)
target_compile_definitions(test_faults PRIVATE PHRISIM_BIN="$<TARGET_FILE:phrisim>"
                                               FAULT_SHIM="$<TARGET_FILE:phrisim_fault_shim>")
target_link_libraries(test_faults PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_faults phrisim phrisim_fault_shim)

# One test per class of reliability fault (hijacked outputs, destroyed results, resume, stops,
# SIGPIPE, unchecked writes, unbounded readers), through the binary.
phrisim_test(test_reliability test_reliability.cc)
target_compile_definitions(test_reliability PRIVATE PHRISIM_BIN="$<TARGET_FILE:phrisim>")
if(PHRISIM_SANITIZE)
  target_compile_definitions(test_reliability PRIVATE PHRISIM_SANITIZED=1)
endif()
target_link_libraries(test_reliability PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_reliability phrisim)

# The adversarial pass of docs/hardening.md (about 300 hostile attempts over the whole CLI):
# Release only (label slow), a few minutes.
add_test(NAME adversarial_cli
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/adversarial.py $<TARGET_FILE:phrisim>
                 ${CMAKE_SOURCE_DIR}/scenarios ${CMAKE_CURRENT_BINARY_DIR}/adversarial)
set_tests_properties(adversarial_cli PROPERTIES TIMEOUT 1200 LABELS slow)
