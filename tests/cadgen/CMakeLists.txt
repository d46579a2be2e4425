# SPDX-License-Identifier: GPL-3.0-or-later
exofit_test(cadgen
  SOURCES
    implicit_mesher_test.cpp
    offset_shell_test.cpp
    part_gate_test.cpp
    scissors_mechanism_test.cpp
    exoskeleton_parts_test.cpp
    synthetic_body.cpp
    ../support/test_meshes.cpp
  DEPS exofit::cadgen)
