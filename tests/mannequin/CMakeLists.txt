# SPDX-License-Identifier: GPL-3.0-or-later
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(ZLIB REQUIRED)
exofit_test(mannequin
  SOURCES
    anthropometry_test.cpp
    makehuman_assets_test.cpp
    makehuman_morph_test.cpp
    makehuman_pose_test.cpp
    makehuman_sample_checks.cpp
    makehuman_subject_test.cpp
    makehuman_synthetic.cpp
    makehuman_truth_checks.cpp
    mannequin_test.cpp
    ray_caster_test.cpp
    scan_simulator_contract_test.cpp
    ../support/makehuman_test_data.cpp
    ../support/mesh_probes.cpp
    ../support/test_files.cpp
    ../support/test_meshes.cpp
  DEPS exofit::mannequin fmt::fmt nlohmann_json::nlohmann_json ZLIB::ZLIB)
# The mesh probes walk every triangle through Eigen: optimise them like the module itself.
target_compile_options(exofit_mannequin_tests PRIVATE $<$<CONFIG:Debug>:-O2>)

# Whole simulated scans (seconds each in Release, far longer under the sanitizers), real
# third-party bodies (skipped without ../shared/data), the 30 MakeHuman bodies of the accuracy
# study, every posed sample and SOURCE.md's tables (20–50 s each under ASan).
exofit_test(mannequin_slow
  SOURCES
    makehuman_sample_checks.cpp
    makehuman_slow_test.cpp
    makehuman_truth_checks.cpp
    scan_simulator_test.cpp
    scan_simulator_makehuman_test.cpp
    ../support/implicit_bodies.cpp
    ../support/makehuman_test_data.cpp
    ../support/test_meshes.cpp
  DEPS exofit::mannequin exofit::io nlohmann_json::nlohmann_json
  LABELS slow)
