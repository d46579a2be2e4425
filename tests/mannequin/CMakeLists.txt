# SPDX-License-Identifier: GPL-3.0-or-later
exofit_test(mannequin
  SOURCES
    ray_caster_test.cpp
    scan_simulator_contract_test.cpp
    ../support/test_meshes.cpp
  DEPS exofit::mannequin)

# Whole simulated scans (seconds each in Release, far longer under the sanitizers) and real
# third-party bodies (skipped without ../shared/data).
find_package(nlohmann_json 3.11 REQUIRED)
exofit_test(mannequin_slow
  SOURCES
    scan_simulator_test.cpp
    scan_simulator_makehuman_test.cpp
    ../support/implicit_bodies.cpp
    ../support/test_meshes.cpp
  DEPS exofit::mannequin exofit::io nlohmann_json::nlohmann_json
  LABELS slow)
