# SPDX-License-Identifier: GPL-3.0-or-later
find_package(benchmark REQUIRED)

# Concave-hull volumes and intersections (docs/performance.md, "Workspace volumes").
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt REQUIRED)
add_executable(exofit_bench_workspace workspace_bench.cpp)
target_link_libraries(exofit_bench_workspace PRIVATE exofit::workspace benchmark::benchmark)
add_executable(exofit_bench_workspace_peer workspace_peer.cpp)
target_link_libraries(exofit_bench_workspace_peer PRIVATE exofit::workspace fmt::fmt
                                                          nlohmann_json::nlohmann_json)
foreach(bench exofit_bench_workspace exofit_bench_workspace_peer)
  target_include_directories(${bench} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${bench} PRIVATE EXOFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  exofit_apply_warnings(${bench})
endforeach()

add_executable(scan_simulator_bench scan_simulator_bench.cpp
               ${PROJECT_SOURCE_DIR}/tests/support/implicit_bodies.cpp)
target_include_directories(scan_simulator_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(scan_simulator_bench PRIVATE exofit::mannequin)
exofit_apply_warnings(scan_simulator_bench)
