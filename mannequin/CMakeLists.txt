# SPDX-License-Identifier: GPL-3.0-or-later
# mannequin: virtual subjects with ground truth (parametric mannequin, MakeHuman bodies, scan
# simulator). OpenVDB and TBB stay private to this module.
find_package(fmt REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenVDB REQUIRED)

exofit_module(mannequin
  SOURCES
    src/anthropometry.cpp
    src/mannequin_anatomy.cpp
    src/mannequin_measure.cpp
    src/mannequin_mesher.cpp
    src/mannequin_model.cpp
    src/mannequin_sdf.cpp
    src/mannequin_truth.cpp
  PUBLIC_DEPS exofit::core
  PRIVATE_DEPS fmt::fmt OpenVDB::openvdb TBB::tbb)
