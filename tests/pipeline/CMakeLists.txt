# SPDX-License-Identifier: GPL-3.0-or-later
find_package(nlohmann_json 3.11 REQUIRED)
exofit_test(pipeline
  SOURCES
    simulate_scan_cli_test.cpp
    ../support/test_meshes.cpp
  DEPS exofit::io nlohmann_json::nlohmann_json)
add_dependencies(exofit_pipeline_tests exofit)
