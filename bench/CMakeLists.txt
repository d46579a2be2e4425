# SPDX-License-Identifier: GPL-3.0-or-later
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(fmt REQUIRED)

# Debug pictures of a mannequin (docs/mannequin.md).
add_executable(mannequin_render mannequin_render.cpp)
target_link_libraries(mannequin_render PRIVATE exofit::mannequin opencv_core opencv_imgproc
                                               opencv_imgcodecs fmt::fmt)
exofit_apply_warnings(mannequin_render)

# Time and peak memory of one mannequin (docs/performance.md).
add_executable(mannequin_bench mannequin_bench.cpp)
target_link_libraries(mannequin_bench PRIVATE exofit::mannequin)
exofit_apply_warnings(mannequin_bench)
