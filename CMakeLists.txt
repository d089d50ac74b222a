cmake_minimum_required(VERSION 3.25)
project(railval VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5 probes with the C compiler

# railval: on-track test processing and train-dynamics model validation.
# Modules are one library each (railval::<module>); see docs/ and
# README.md ("Layout") for who may use whom.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RAILVAL_WERROR "Treat compiler warnings as errors" OFF)
option(RAILVAL_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(RAILVAL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(RAILVAL_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(RAILVAL_FUZZ "Build only the libFuzzer targets (needs clang)" OFF)

include(cmake/railval_warnings.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)

# fast-cpp-csv-parser and fast_float are header-only Debian packages without
# CMake configs; check the headers are there so a missing package fails here.
find_path(FCCP_INCLUDE_DIR libfccp/csv.h REQUIRED)
find_path(FAST_FLOAT_INCLUDE_DIR fast_float/fast_float.h REQUIRED)

# A module joins the build once its folder has a CMakeLists.txt. The fuzz
# build needs only the readers its targets feed (tests/fuzz/CMakeLists.txt):
# building the simulator, campaigns and reports with clang there would only
# cost CI time.
if(RAILVAL_FUZZ)
  set(railval_modules acquisition calibration)
else()
  set(railval_modules acquisition calibration assessment simulation validation reports)
endif()
foreach(module ${railval_modules})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

if(RAILVAL_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

find_package(CLI11 REQUIRED)
add_subdirectory(datasets)
add_subdirectory(apps)

if(RAILVAL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(RAILVAL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
