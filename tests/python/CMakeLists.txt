# The Python module's tests (pytest, Debian's python3-pytest), one ctest per file, label python.
if(NOT PHRISIM_PYTHON_MODULE)
  return()
endif()
execute_process(COMMAND ${PHRISIM_PYTHON_EXECUTABLE} -c "import pytest"
                RESULT_VARIABLE no_pytest OUTPUT_QUIET ERROR_QUIET)
if(no_pytest)
  message(STATUS "phrisim: the Python tests are not run (needs python3-pytest)")
  return()
endif()
foreach(file test_run test_env test_errors)
  add_test(NAME python_${file}
           COMMAND ${PHRISIM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/${file}.py)
  set_tests_properties(python_${file} PROPERTIES
    LABELS python TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PHRISIM_BIN=$<TARGET_FILE:phrisim>;PHRISIM_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endforeach()
