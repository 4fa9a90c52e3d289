cmake_minimum_required(VERSION 3.22)
project(capsule_pore VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: the solvers are useless at -O0.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CAPSULE_TESTS "Build the GoogleTest suite" ON)
# On by default: the suite is built where it runs, and the Stokeslet sum, the 3D hot loop,
# is 4x faster with AVX-512 (rsqrt14 + Newton; threed/single_layer.cpp) than with SSE2.
# Off for a binary that must run on other CPUs (a plain loop replaces the AVX-512 one).
option(CAPSULE_NATIVE "Compile for this machine's CPU (-march=native)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wpedantic)
if(CAPSULE_NATIVE)
  # GCC 12 warns inside its own AVX-512 headers when Eigen inlines them (GCC bug 105593).
  add_compile_options(-march=native -Wno-maybe-uninitialized -Wno-uninitialized)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(SUNDIALS 6.4 REQUIRED CONFIG COMPONENTS cvode arkode kinsol nvecserial sunmatrixdense sunlinsoldense sunlinsolspgmr sunlinsolspfgmr)
find_package(spectra 1.0 REQUIRED CONFIG)
set(HDF5_PREFER_PARALLEL FALSE)
find_package(HDF5 REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(OpenMP REQUIRED)
# OpenBLAS's LAPACK factors the large dense matrices of the 3D model (common/dense_lu.hpp)
# 2.3 times faster than Eigen; without it Eigen's LU is used. Only OpenBLAS: the reference
# LAPACK that Debian installs by default is slower than Eigen.
set(BLA_VENDOR OpenBLAS)
find_package(LAPACK)

# Version string for summary.json: git describe when available.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE CAPSULE_GIT_VERSION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CAPSULE_GIT_VERSION)
  set(CAPSULE_GIT_VERSION ${PROJECT_VERSION})
endif()

add_subdirectory(common)
add_subdirectory(axisym)
add_subdirectory(threed)
add_subdirectory(compare)
add_subdirectory(bench)

if(CAPSULE_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# Benchmarks are the `capsule bench` subcommand (compare/bench.cpp): a table on the machine
# at hand, not timed tests.
