# SPDX-License-Identifier: GPL-3.0-or-later
# io: the door of exofit. assimp reads and writes meshes, PCL reads point clouds, lib3mf writes
# 3MF; all three stay private to this module.
find_package(assimp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIB3MF REQUIRED IMPORTED_TARGET lib3MF)
# VTK (pulled in by PCL) needs MPI's C target before PCL is searched.
find_package(MPI COMPONENTS C)
find_package(PCL 1.13 REQUIRED COMPONENTS common io)

exofit_module(io
  SOURCES
    src/file_access.cpp
    src/json_support.cpp
    src/mesh_io.cpp
    src/mocap_c3d.cpp src/mocap_io.cpp src/mocap_text.cpp src/mocap_trc.cpp src/mocap_vicon_csv.cpp
    src/point_cloud_io.cpp
    src/truth_json.cpp
  PUBLIC_DEPS exofit::core
  PRIVATE_DEPS assimp::assimp fmt::fmt nlohmann_json::nlohmann_json PkgConfig::LIB3MF ${PCL_LIBRARIES})
target_include_directories(exofit_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(exofit_io PRIVATE ${PCL_DEFINITIONS})
