# SPDX-License-Identifier: GPL-3.0-or-later
find_package(benchmark REQUIRED)

add_executable(makehuman_bench makehuman_bench.cpp)
target_link_libraries(makehuman_bench PRIVATE exofit::mannequin benchmark::benchmark)
target_compile_definitions(makehuman_bench PRIVATE
                           EXOFIT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
exofit_apply_warnings(makehuman_bench)
