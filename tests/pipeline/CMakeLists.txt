# SPDX-License-Identifier: GPL-3.0-or-later
find_package(nlohmann_json 3.11 REQUIRED)
exofit_test(pipeline
  SOURCES
    cli_check_test.cpp
    cli_inspect_test.cpp
    cli_workspace_test.cpp
    cli_kinematics_test.cpp
    cmd_mannequin_test.cpp
    samples_test.cpp
    part_design_test.cpp
    simulate_scan_cli_test.cpp
    cmd_subject_test.cpp
    ../support/cli_runner.cpp
    ../support/makehuman_test_data.cpp
    ../support/synthetic_subject.cpp
    ../support/test_files.cpp
    ../support/test_meshes.cpp
  DEPS exofit::io exofit::kinematics exofit::mannequin exofit::pipeline exofit::cadgen
       nlohmann_json::nlohmann_json)
# The tests run the built CLI, so it must exist before they do.
add_dependencies(exofit_pipeline_tests exofit)

# scripts/make-samples.sh remakes samples/ (three mannequins and their simulated scans): minutes.
exofit_test(samples
  SOURCES
    samples_regeneration_test.cpp
    ../support/test_files.cpp
  DEPS exofit::io nlohmann_json::nlohmann_json
  LABELS slow)
add_dependencies(exofit_samples_tests exofit)
