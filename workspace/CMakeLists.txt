# SPDX-License-Identifier: GPL-3.0-or-later
# workspace: reachable workspaces, their concave-hull volumes, intersections and the anatomic
# fitting index ([PM18] §4–5). CGAL (triangulation, alpha shapes, corefinement, alpha wrap),
# TBB and OpenCV stay private; CGAL headers are confined to delaunay.cpp and mesh_boolean.cpp.
find_package(CGAL REQUIRED)
find_package(TBB QUIET)
include(CGAL_TBB_support)
find_package(fmt REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

exofit_module(workspace
  SOURCES
    src/analytical_workspace.cpp
    src/anatomical_workspace.cpp
    src/cell_complex.cpp
    src/concave_hull.cpp
    src/column_volume.cpp
    src/device_workspace.cpp
    src/delaunay.cpp
    src/fit_plot.cpp
    src/fitting_index.cpp
    src/low_discrepancy.cpp
    src/mesh_boolean.cpp
  PUBLIC_DEPS exofit::core exofit::kinematics
  PRIVATE_DEPS CGAL::CGAL TBB::tbb fmt::fmt opencv_core opencv_imgproc)
if(TARGET CGAL::TBB_support)
  target_link_libraries(exofit_workspace PRIVATE CGAL::TBB_support)
endif()
