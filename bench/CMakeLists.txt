# SPDX-License-Identifier: GPL-3.0-or-later
# Benchmarks print figures; docs/performance.md records them with the command that reproduces them.
find_package(assimp REQUIRED)
find_package(benchmark REQUIRED)

# io: read + validate a 1 M-triangle binary STL and binary PLY, one fresh process per measurement.
add_executable(exofit_bench_io io_read_bench.cpp)
target_link_libraries(exofit_bench_io PRIVATE exofit::io assimp::assimp)
exofit_apply_warnings(exofit_bench_io)
if(EXOFIT_BUILD_TESTS)
  # A tiny run keeps the benchmark from rotting; figures come from full runs only.
  add_test(NAME bench_io_smoke COMMAND exofit_bench_io --triangles 2000 --runs 1)
  set_tests_properties(bench_io_smoke PROPERTIES LABELS bench)
endif()

# Concave-hull volumes and intersections (docs/performance.md, "Workspace volumes").
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt REQUIRED)
add_executable(exofit_bench_workspace workspace_bench.cpp)
target_link_libraries(exofit_bench_workspace PRIVATE exofit::workspace benchmark::benchmark)
add_executable(exofit_bench_workspace_peer workspace_peer.cpp)
target_link_libraries(exofit_bench_workspace_peer PRIVATE exofit::workspace fmt::fmt
                                                          nlohmann_json::nlohmann_json)
# The reproduction study of [PM18] Tables 6–7 (docs/reproduction.md).
add_executable(exofit_reproduction_study reproduction_study.cpp)
target_link_libraries(exofit_reproduction_study PRIVATE exofit::workspace exofit::io fmt::fmt)
foreach(bench exofit_bench_workspace exofit_bench_workspace_peer exofit_reproduction_study)
  target_include_directories(${bench} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${bench} PRIVATE EXOFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  exofit_apply_warnings(${bench})
endforeach()

# mannequin: the scan simulator.
add_executable(scan_simulator_bench scan_simulator_bench.cpp
               ${PROJECT_SOURCE_DIR}/tests/support/implicit_bodies.cpp)
target_include_directories(scan_simulator_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(scan_simulator_bench PRIVATE exofit::mannequin)
exofit_apply_warnings(scan_simulator_bench)
# landmarks: time and peak memory of detection on a finely meshed body, and the accuracy study.
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt REQUIRED)
add_executable(exofit_bench_landmarks landmarks_bench.cpp)
target_link_libraries(exofit_bench_landmarks PRIVATE exofit::landmarks exofit::io)
exofit_apply_warnings(exofit_bench_landmarks)
find_package(Threads REQUIRED)
add_executable(exofit_landmark_accuracy landmark_accuracy.cpp)
target_link_libraries(exofit_landmark_accuracy PRIVATE exofit::landmarks exofit::io
                                                       exofit::mannequin nlohmann_json::nlohmann_json
                                                       fmt::fmt Threads::Threads)
exofit_apply_warnings(exofit_landmark_accuracy)

# mannequin: MakeHuman bodies (skips without the shared data).
add_executable(makehuman_bench makehuman_bench.cpp)
target_link_libraries(makehuman_bench PRIVATE exofit::mannequin benchmark::benchmark)
target_compile_definitions(makehuman_bench PRIVATE
                           EXOFIT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
exofit_apply_warnings(makehuman_bench)

# Forward-kinematics throughput (docs/performance.md, "Kinematics").
add_executable(exofit_bench_kinematics kinematics_bench.cpp)
target_link_libraries(exofit_bench_kinematics PRIVATE exofit::kinematics benchmark::benchmark)
exofit_apply_warnings(exofit_bench_kinematics)

# cadgen: every part for one subject (docs/performance.md, "cadgen").
add_executable(cadgen_parts_bench cadgen_parts_bench.cpp
               ${PROJECT_SOURCE_DIR}/tests/cadgen/synthetic_body.cpp)
target_include_directories(cadgen_parts_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/cadgen)
target_link_libraries(cadgen_parts_bench PRIVATE exofit::cadgen)
exofit_apply_warnings(cadgen_parts_bench)

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(fmt REQUIRED)

# mannequin: debug pictures of a mannequin (docs/mannequin.md).
add_executable(mannequin_render mannequin_render.cpp)
target_link_libraries(mannequin_render PRIVATE exofit::mannequin opencv_core opencv_imgproc
                                               opencv_imgcodecs fmt::fmt)
exofit_apply_warnings(mannequin_render)

# mannequin: time and peak memory of one mannequin (docs/performance.md).
add_executable(mannequin_bench mannequin_bench.cpp)
target_link_libraries(mannequin_bench PRIVATE exofit::mannequin)
exofit_apply_warnings(mannequin_bench)
