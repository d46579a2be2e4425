# SPDX-License-Identifier: GPL-3.0-or-later
find_package(nlohmann_json 3.11 REQUIRED)
exofit_test(landmarks
  SOURCES
    arm_geometry_test.cpp
    detect_landmarks_test.cpp
    point_index_test.cpp
    landmarks_json_test.cpp
    ../support/test_meshes.cpp
  DEPS exofit::landmarks exofit::io nlohmann_json::nlohmann_json)
# The internal limb-axis fit and point index are tested through their private headers.
target_include_directories(exofit_landmarks_tests PRIVATE ${PROJECT_SOURCE_DIR}/landmarks/src)
# Detection on whole bodies takes seconds each: these run in the slow suite.
exofit_test(landmarks_slow
  SOURCES
    detect_landmarks_slow_test.cpp
    frame_whole_forearm_test.cpp
    landmarks_cli_test.cpp
    ../support/test_meshes.cpp
  DEPS exofit::landmarks exofit::mannequin exofit::io nlohmann_json::nlohmann_json
  LABELS slow)
