# SPDX-License-Identifier: GPL-3.0-or-later
# mannequin: virtual subjects with ground truth and the scan simulator. CGAL, OpenVDB and TBB stay
# private to this module, each in few translation units.
find_package(CGAL REQUIRED)
find_package(OpenVDB REQUIRED)
find_package(TBB REQUIRED)
find_package(fmt REQUIRED)

exofit_module(mannequin
  SOURCES
    src/ray_caster.cpp
    src/scan_path.cpp
    src/scan_mesh_repair.cpp
    src/scan_noise.cpp
    src/scan_simulator.cpp
    src/tsdf_fusion.cpp
  PUBLIC_DEPS exofit::core
  PRIVATE_DEPS CGAL::CGAL OpenVDB::openvdb TBB::tbb fmt::fmt)
