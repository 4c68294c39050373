cmake_minimum_required(VERSION 3.25)
project(hsgsim VERSION 0.1.0 LANGUAGES C CXX)   # C: HDF5's C component

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HSGSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HSGSIM_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(HSGSIM_BUILD_APP "Build the hsgsim command and its pipeline" ON)
option(HSGSIM_BUILD_FUZZERS "Build the libFuzzer targets (clang; the fuzz preset, docs/fuzzing.md)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

include(cmake/Dependencies.cmake)

add_library(hsgsim_warnings INTERFACE)
target_compile_options(hsgsim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion)

# The module layers (no include points up): pipeline -> pbm -> compartments -> cfd.
add_subdirectory(cfd)
add_subdirectory(compartments)
add_subdirectory(pbm)
if(HSGSIM_BUILD_APP)
  add_subdirectory(pipeline)
endif()

if(HSGSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HSGSIM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
# The fuzz targets, and the replay of their corpora and regressions as ordinary tests.
if(HSGSIM_BUILD_FUZZERS OR (HSGSIM_BUILD_TESTS AND HSGSIM_BUILD_APP))
  add_subdirectory(tests/fuzz)
endif()
