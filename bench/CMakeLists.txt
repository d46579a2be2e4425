
# SPDX-License-Identifier: GPL-3.0-or-later
add_executable(scan_simulator_bench scan_simulator_bench.cpp
               ${PROJECT_SOURCE_DIR}/tests/support/implicit_bodies.cpp)
target_include_directories(scan_simulator_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(scan_simulator_bench PRIVATE exofit::mannequin)
exofit_apply_warnings(scan_simulator_bench)

# Forward-kinematics throughput (docs/performance.md, "Kinematics").
find_package(benchmark REQUIRED)
add_executable(exofit_bench_kinematics kinematics_bench.cpp)
target_link_libraries(exofit_bench_kinematics PRIVATE exofit::kinematics benchmark::benchmark)
exofit_apply_warnings(exofit_bench_kinematics)
