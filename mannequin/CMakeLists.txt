# SPDX-License-Identifier: GPL-3.0-or-later
# mannequin: virtual subjects with ground truth (parametric mannequin, MakeHuman bodies, scan
# simulator). zlib reads MakeHuman's gzipped targets; nlohmann-json its skeleton and weights.
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(ZLIB REQUIRED)

exofit_module(mannequin
  SOURCES
    src/makehuman_assets.cpp
    src/makehuman_geometry.cpp
    src/makehuman_morph.cpp
    src/makehuman_pose.cpp
    src/makehuman_subject.cpp
    src/makehuman_text.cpp
  PUBLIC_DEPS exofit::core
  PRIVATE_DEPS fmt::fmt nlohmann_json::nlohmann_json ZLIB::ZLIB)
