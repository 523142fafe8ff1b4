cmake_minimum_required(VERSION 3.22)
project(phrisim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PHRISIM_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(PHRISIM_BUILD_TESTS "Build the test suite" ON)
option(PHRISIM_BUILD_BENCH "Build the benchmarks" ON)

if(PHRISIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer targets (tests/fuzz, scripts/fuzz.sh): every library instrumented for coverage and
# ASan + UBSan; clang only, in its own build directory (the main build is GCC).
option(PHRISIM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(PHRISIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PHRISIM_FUZZ needs clang: CC=clang-14 CXX=clang++-14 (see scripts/fuzz.sh)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(mujoco REQUIRED)
find_package(urdfdom REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(LAPACK REQUIRED)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil)
find_library(SLICOT_LIBRARY NAMES slicot REQUIRED)

# Warnings as errors on our own code only (imported targets' headers are SYSTEM).
function(phrisim_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror -Wno-maybe-uninitialized -Wno-restrict)  # GCC 12 false positives
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")  # the fuzz build: GCC-only -Wno-* are unknown there
    target_compile_options(${target} PRIVATE -Wno-unknown-warning-option)
  endif()
endfunction()

# Where the source tree's data live, for running from the build tree.
set(PHRISIM_DATA_SOURCE_DIR "${CMAKE_SOURCE_DIR}")
set(PHRISIM_DATA_INSTALL_DIR "${CMAKE_INSTALL_FULL_DATADIR}/phrisim")

# Unity build of src/'s libraries (scripts/build.sh's Release build): each library compiles as
# two units, so Eigen's headers and its kernels are parsed and instantiated once per unit, not
# once per file (cold compile CPU of `--target phrisim`: BENCHMARKS.md). The tests, benchmarks
# and the sanitizer build (scripts/test.sh) compile every file alone.
option(PHRISIM_UNITY "Compile src/'s libraries as unity builds (two units per library)" OFF)
foreach(room common controllers human_models io scenario sim sim/mujoco render runner batch cli python)
  if(EXISTS "${CMAKE_SOURCE_DIR}/src/${room}/CMakeLists.txt")
    add_subdirectory(src/${room})
  endif()
endforeach()
if(PHRISIM_UNITY)
  # Two units per library keep both cores of a small machine busy (Makefiles build one library
  # after the libraries it links).
  foreach(lib common controllers human io scenario sim sim_spec mujoco render runner batch)
    get_target_property(srcs phrisim_${lib} SOURCES)
    list(LENGTH srcs n)
    math(EXPR half "(${n} + 1) / 2")
    set_target_properties(phrisim_${lib} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${half})
    # A class of one file with members of that file's anonymous-namespace types (the pimpls):
    # GCC warns about it only when the file is included, as in a unity unit.
    target_compile_options(phrisim_${lib} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)
  endforeach()
endif()

if(PHRISIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PHRISIM_BUILD_BENCH AND EXISTS "${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()

install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/phrisim/models)
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/phrisim/scenarios)
# Data the scenarios read (the committed IOC fit): scenarios/ holds scenarios only.
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/phrisim/data)
