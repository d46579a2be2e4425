# SPDX-License-Identifier: GPL-3.0-or-later
# landmarks: from a scan to P1–P11, A1–A5 and the joint centres (spec §1–2). PCL (k-d tree, in
# src/surface_sample.cpp only), OpenCV (2D images, in src/image_analysis.cpp and
# src/debug_images.cpp only) and TBB (the mirror-plane search's nearest-point queries) stay private
# to this module.
find_package(fmt REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
# VTK (pulled in by PCL) needs MPI's C target before PCL is searched.
find_package(MPI COMPONENTS C)
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree)

exofit_module(landmarks
  SOURCES
    src/arm_geometry.cpp
    src/body_analysis.cpp
    src/debug_images.cpp
    src/detect_landmarks.cpp
    src/image_analysis.cpp
    src/landmark_stage.cpp
    src/mesh_queries.cpp
    src/surface_sample.cpp
  PUBLIC_DEPS exofit::core
  PRIVATE_DEPS fmt::fmt TBB::tbb opencv_core opencv_imgproc ${PCL_LIBRARIES})
target_include_directories(exofit_landmarks SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(exofit_landmarks PRIVATE ${PCL_DEFINITIONS})
