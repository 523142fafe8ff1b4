# The `phrisim` Python package: phrisim/__init__.py and the _phrisim extension (pybind11).
# Optional: built when Debian's pybind11-dev, python3-dev and python3-numpy are installed.
# Debian's interpreter by default (a pyenv or venv python3 earlier on PATH usually lacks
# numpy); another one with -DPython3_EXECUTABLE=...
if(PHRISIM_SANITIZE OR PHRISIM_FUZZ)
  # An instrumented extension cannot be loaded by the uninstrumented interpreter.
  message(STATUS "phrisim: the Python module is not built in sanitizer or fuzz builds")
  set(PHRISIM_PYTHON_MODULE OFF PARENT_SCOPE)
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "phrisim: the Python module is not built (needs pybind11-dev, python3-dev and "
                 "python3-numpy: scripts/deps.sh installs them)")
  set(PHRISIM_PYTHON_MODULE OFF PARENT_SCOPE)
  return()
endif()
set(PHRISIM_PYTHON_MODULE ON PARENT_SCOPE)
set(PHRISIM_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)

# build/python is what PYTHONPATH points at in the build tree.
set(package_dir ${CMAKE_BINARY_DIR}/python/phrisim)
# NO_EXTRAS: no LTO (the static libraries it links are not LTO objects).
pybind11_add_module(_phrisim NO_EXTRAS module.cc env_core.cc)
target_link_libraries(_phrisim PRIVATE phrisim_runner Python3::NumPy)
target_include_directories(_phrisim PRIVATE ${CMAKE_SOURCE_DIR}/src)
set_target_properties(_phrisim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir}
                                          CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
phrisim_warnings(_phrisim)
configure_file(phrisim/__init__.py ${package_dir}/__init__.py COPYONLY)

# Installed into the interpreter's own site-packages (Debian: /usr/local/lib/python3.X/
# dist-packages), where `import phrisim` finds it.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE default_site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(PHRISIM_PYTHON_INSTALL_DIR "${default_site}" CACHE PATH "where `cmake --install` puts the phrisim package")
install(TARGETS _phrisim LIBRARY DESTINATION ${PHRISIM_PYTHON_INSTALL_DIR}/phrisim)
install(FILES phrisim/__init__.py DESTINATION ${PHRISIM_PYTHON_INSTALL_DIR}/phrisim)
