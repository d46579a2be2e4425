# SPDX-License-Identifier: GPL-3.0-or-later
find_package(nlohmann_json 3.11 REQUIRED)
find_package(assimp REQUIRED)
find_package(PkgConfig REQUIRED)
# libzip reads the XML inside written 3MF packages, independently of lib3mf which wrote them.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
exofit_test(io
  SOURCES
    device_json_test.cpp
    file_hash_test.cpp
    mesh_io_bad_input_test.cpp
    mesh_io_test.cpp
    mocap_c3d_test.cpp
    mocap_io_test.cpp
    mocap_trc_test.cpp
    mocap_vicon_csv_test.cpp
    parts_output_test.cpp
    params_json_test.cpp
    point_cloud_io_test.cpp
    truth_json_test.cpp
    ../support/test_files.cpp
    ../support/test_meshes.cpp
  DEPS exofit::io nlohmann_json::nlohmann_json assimp::assimp PkgConfig::LIBZIP)
