# SPDX-License-Identifier: GPL-3.0-or-later
find_package(nlohmann_json 3.11 REQUIRED)
exofit_test(pipeline
  SOURCES
    cli_inspect_test.cpp
    cli_kinematics_test.cpp
    simulate_scan_cli_test.cpp
    ../support/cli_runner.cpp
    ../support/synthetic_subject.cpp
    ../support/test_files.cpp
    ../support/test_meshes.cpp
  DEPS exofit::io exofit::kinematics nlohmann_json::nlohmann_json)
# The tests run the built CLI, so it must exist before they do.
add_dependencies(exofit_pipeline_tests exofit)
