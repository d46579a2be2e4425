# SPDX-License-Identifier: GPL-3.0-or-later
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(ZLIB REQUIRED)
exofit_test(mannequin
  SOURCES
    makehuman_assets_test.cpp
    makehuman_morph_test.cpp
    makehuman_pose_test.cpp
    makehuman_subject_test.cpp
    makehuman_synthetic.cpp
    makehuman_truth_checks.cpp
    ../support/makehuman_test_data.cpp
    ../support/test_files.cpp
  DEPS exofit::mannequin fmt::fmt nlohmann_json::nlohmann_json ZLIB::ZLIB)
exofit_test(mannequin_slow
  SOURCES
    makehuman_slow_test.cpp
    makehuman_truth_checks.cpp
    ../support/makehuman_test_data.cpp
  DEPS exofit::mannequin nlohmann_json::nlohmann_json
  LABELS slow)
