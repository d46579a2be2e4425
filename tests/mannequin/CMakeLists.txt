# SPDX-License-Identifier: GPL-3.0-or-later
find_package(nlohmann_json 3.11 REQUIRED)
exofit_test(mannequin
  SOURCES
    makehuman_subject_test.cpp
    makehuman_test_data.cpp
  DEPS exofit::mannequin nlohmann_json::nlohmann_json)
