# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.25)
# C is declared because VTK's CMake config (pulled in by PCL) needs MPI's C target.
project(exofit VERSION 0.1.0 DESCRIPTION "Scan-to-exoskeleton pipeline" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(EXOFIT_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(EXOFIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EXOFIT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(EXOFIT_BUILD_SLOW_TESTS "Build the test executables labelled slow" ON)
option(EXOFIT_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(EXOFIT_UNITY_TESTS "Compile each test executable in unity batches of 8 files" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake"
     "/usr/lib/x86_64-linux-gnu/cmake/OpenVDB")
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()
include(ExofitModule)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# Module order: every arrow points down this list, never up or sideways.
#   core                       Eigen only: meshes, clouds, frames, units, errors, domain types
#   kinematics                 on core; pure math, Eigen only
#   io, landmarks, workspace,  on core (workspace and cadgen may also use kinematics);
#   cadgen, mannequin          siblings never include each other
#   pipeline                   composes the modules; holds the exofit CLI
add_subdirectory(core)
add_subdirectory(kinematics)
add_subdirectory(io)
add_subdirectory(landmarks)
add_subdirectory(workspace)
add_subdirectory(cadgen)
add_subdirectory(mannequin)
add_subdirectory(pipeline)

if(EXOFIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EXOFIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
