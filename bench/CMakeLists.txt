
# SPDX-License-Identifier: GPL-3.0-or-later
add_executable(scan_simulator_bench scan_simulator_bench.cpp
               ${PROJECT_SOURCE_DIR}/tests/support/implicit_bodies.cpp)
target_include_directories(scan_simulator_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(scan_simulator_bench PRIVATE exofit::mannequin)
exofit_apply_warnings(scan_simulator_bench)
# landmarks: time and peak memory of detection on a finely meshed body, and the accuracy study.
find_package(nlohmann_json 3.11 REQUIRED)
add_executable(exofit_bench_landmarks landmarks_bench.cpp)
target_link_libraries(exofit_bench_landmarks PRIVATE exofit::landmarks exofit::io)
exofit_apply_warnings(exofit_bench_landmarks)
add_executable(exofit_landmark_accuracy landmark_accuracy.cpp)
target_link_libraries(exofit_landmark_accuracy PRIVATE exofit::landmarks exofit::io
                                                       nlohmann_json::nlohmann_json)
exofit_apply_warnings(exofit_landmark_accuracy)
