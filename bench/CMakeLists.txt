# SPDX-License-Identifier: GPL-3.0-or-later
find_package(benchmark REQUIRED)

add_executable(scan_simulator_bench scan_simulator_bench.cpp
               ${PROJECT_SOURCE_DIR}/tests/support/implicit_bodies.cpp)
target_include_directories(scan_simulator_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(scan_simulator_bench PRIVATE exofit::mannequin)
exofit_apply_warnings(scan_simulator_bench)

add_executable(makehuman_bench makehuman_bench.cpp)
target_link_libraries(makehuman_bench PRIVATE exofit::mannequin benchmark::benchmark)
target_compile_definitions(makehuman_bench PRIVATE
                           EXOFIT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
exofit_apply_warnings(makehuman_bench)
