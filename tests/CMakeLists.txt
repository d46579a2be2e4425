# SPDX-License-Identifier: GPL-3.0-or-later
find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(core)
add_subdirectory(kinematics)
add_subdirectory(io)
add_subdirectory(landmarks)
add_subdirectory(workspace)
add_subdirectory(cadgen)
add_subdirectory(mannequin)
add_subdirectory(pipeline)
