# SPDX-License-Identifier: GPL-3.0-or-later
# mannequin: virtual subjects with ground truth (parametric mannequin, MakeHuman bodies) and the
# scan simulator. CGAL, OpenVDB and TBB stay private to this module, each in few translation units.
# zlib reads MakeHuman's gzipped targets, nlohmann-json its skeleton and weights.
find_package(CGAL REQUIRED)
find_package(OpenVDB REQUIRED)
find_package(TBB REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(ZLIB REQUIRED)

exofit_module(mannequin
  SOURCES
    src/anthropometry.cpp
    src/mannequin_anatomy.cpp
    src/mannequin_measure.cpp
    src/mannequin_mesher.cpp
    src/mannequin_model.cpp
    src/mannequin_sdf.cpp
    src/mannequin_truth.cpp
    src/makehuman_assets.cpp
    src/makehuman_geometry.cpp
    src/makehuman_morph.cpp
    src/makehuman_pose.cpp
    src/makehuman_subject.cpp
    src/makehuman_text.cpp
    src/ray_caster.cpp
    src/scan_path.cpp
    src/scan_mesh_repair.cpp
    src/scan_noise.cpp
    src/scan_simulator.cpp
    src/tsdf_fusion.cpp
  PUBLIC_DEPS exofit::core
  PRIVATE_DEPS CGAL::CGAL OpenVDB::openvdb TBB::tbb fmt::fmt nlohmann_json::nlohmann_json
               ZLIB::ZLIB)
# The implicit bodies are evaluated millions of times through Eigen, which unoptimised runs two
# orders of magnitude slower (a mannequin's model then takes ~45 s instead of 0.3 s), too slow for
# the Debug + sanitizer suite. Optimise this target in every configuration; the sanitizers still
# instrument it and -g keeps it debuggable.
target_compile_options(exofit_mannequin PRIVATE $<$<CONFIG:Debug>:-O2>)
