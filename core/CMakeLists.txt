# SPDX-License-Identifier: GPL-3.0-or-later
find_package(fmt REQUIRED)
find_package(ZLIB REQUIRED)
exofit_module(core
  SOURCES
    src/anatomy.cpp
    src/angles.cpp
    src/atomic_file.cpp
    src/device_config.cpp
    src/error.cpp
    src/landmark_result.cpp
    src/marker_trajectories.cpp
    src/mesh.cpp
    src/mesh_validation.cpp
    src/part_report.cpp
    src/png.cpp
    src/parameter_inputs.cpp
    src/progress.cpp
    src/quality_flag.cpp
    src/subject_parameters.cpp
    src/subject_truth.cpp
    src/transform.cpp
    src/units.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt ZLIB::ZLIB)
