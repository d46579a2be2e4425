# SPDX-License-Identifier: GPL-3.0-or-later
# io: the door of exofit. assimp reads meshes, lib3mf reads and writes 3MF, PCL reads and writes
# point clouds, OpenSSL hashes inputs; all of them stay private to this module.
find_package(assimp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIB3MF REQUIRED IMPORTED_TARGET lib3MF)
# VTK (pulled in by PCL) needs MPI's C target before PCL is searched.
find_package(MPI COMPONENTS C)
find_package(PCL 1.13 REQUIRED COMPONENTS common io)

exofit_module(io
  SOURCES
    src/assimp_import.cpp
    src/body_frame_json.cpp
    src/device_json.cpp
    src/document_schema.cpp
    src/file_access.cpp
    src/file_hash.cpp
    src/format_checks.cpp
    src/gltf_checks.cpp
    src/json_support.cpp
    src/landmark_overrides_json.cpp
    src/landmarks_json.cpp
    src/mesh_io.cpp
    src/mesh_writers.cpp
    src/mocap_c3d.cpp src/mocap_io.cpp src/mocap_text.cpp src/mocap_trc.cpp src/mocap_vicon_csv.cpp
    src/off_format.cpp
    src/parts_json.cpp
    src/params_json.cpp
    src/ply_binary_reader.cpp
    src/point_cloud_io.cpp
    src/point_cloud_text.cpp
    src/stl_binary_reader.cpp
    src/threemf_assembly.cpp
    src/threemf_io.cpp
    src/truth_json.cpp
    src/vertex_welder.cpp
  PUBLIC_DEPS exofit::core
  PRIVATE_DEPS assimp::assimp fmt::fmt nlohmann_json::nlohmann_json OpenSSL::Crypto
               PkgConfig::LIB3MF ${PCL_LIBRARIES})
target_include_directories(exofit_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(exofit_io PRIVATE ${PCL_DEFINITIONS})
