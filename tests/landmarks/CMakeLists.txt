# SPDX-License-Identifier: GPL-3.0-or-later
find_package(nlohmann_json 3.11 REQUIRED)
exofit_test(landmarks
  SOURCES
    detect_landmarks_test.cpp
    landmarks_cli_test.cpp
    landmarks_json_test.cpp
    ../support/test_meshes.cpp
  DEPS exofit::landmarks exofit::io nlohmann_json::nlohmann_json)
