# SPDX-License-Identifier: GPL-3.0-or-later
# OpenCV's decoder checks exofit's PNG encoder; only the tests link it.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
exofit_test(core
  SOURCES
    anatomy_test.cpp
    atomic_file_test.cpp
    device_config_test.cpp
    mesh_test.cpp
    mesh_validation_test.cpp
    png_test.cpp
    subject_parameters_test.cpp
    transform_test.cpp
    units_test.cpp
    ../support/test_meshes.cpp
  DEPS exofit::core opencv_core opencv_imgcodecs)
