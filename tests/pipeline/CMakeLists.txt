# SPDX-License-Identifier: GPL-3.0-or-later
find_package(nlohmann_json 3.11 REQUIRED)
exofit_test(pipeline
  SOURCES
    cmd_subject_test.cpp
    ../support/makehuman_test_data.cpp
  DEPS exofit::io exofit::mannequin nlohmann_json::nlohmann_json)
add_dependencies(exofit_pipeline_tests exofit)
