# SPDX-License-Identifier: GPL-3.0-or-later
# cadgen: printable parts. OpenVDB samples and meshes level sets, CGAL repairs, measures and
# closes meshes; both stay private to this module (CGAL in the files that include cgal_mesh.h,
# OpenVDB in implicit_mesher.cpp only).
find_package(fmt REQUIRED)
find_package(OpenVDB REQUIRED)
# FindOpenVDB turns BUILD_SHARED_LIBS on in this directory; exofit's modules are static.
set(BUILD_SHARED_LIBS OFF)
find_package(TBB REQUIRED)
find_package(CGAL REQUIRED)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)

exofit_module(cadgen
  SOURCES
    src/bearing_catalogue.cpp
    src/exoskeleton_parts.cpp
    src/fit_check.cpp
    src/implicit_mesher.cpp
    src/joint_stack.cpp
    src/materials.cpp
    src/mesh_queries.cpp
    src/mesh_repair.cpp
    src/offset_shell.cpp
    src/part_gate.cpp
    src/part_layout.cpp
    src/part_model.cpp
    src/scissors_fit.cpp
    src/scissors_mechanism.cpp
    src/scissors_part_set.cpp
    src/scissors_parts.cpp
    src/skin_distance_field.cpp
    src/skin_surface.cpp
    src/sliding_ring.cpp
  PUBLIC_DEPS exofit::core
  PRIVATE_DEPS fmt::fmt OpenVDB::openvdb TBB::tbb CGAL::CGAL)
if(TARGET CGAL::TBB_support)
  target_link_libraries(exofit_cadgen PRIVATE CGAL::TBB_support)
endif()
