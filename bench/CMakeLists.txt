# SPDX-License-Identifier: GPL-3.0-or-later
find_package(benchmark REQUIRED)

# Forward-kinematics throughput (docs/performance.md, "Kinematics").
add_executable(exofit_bench_kinematics kinematics_bench.cpp)
target_link_libraries(exofit_bench_kinematics PRIVATE exofit::kinematics benchmark::benchmark)
exofit_apply_warnings(exofit_bench_kinematics)
