# SPDX-License-Identifier: GPL-3.0-or-later
# Cheap contracts in the default suite (also run under ASan in Debug).
exofit_test(cadgen
  SOURCES
    implicit_mesher_test.cpp
    part_gate_test.cpp
    part_layout_test.cpp
    scissors_mechanism_test.cpp
    skin_surface_test.cpp
    ../support/test_meshes.cpp
  DEPS exofit::cadgen)
# Whole parts (skin closure, level-set shells, CGAL gate on 10⁵-face meshes, mesh interference):
# tens of seconds to minutes each, so under the slow label.
exofit_test(cadgen_slow
  SOURCES
    offset_shell_test.cpp
    exoskeleton_parts_test.cpp
    scissors_parts_test.cpp
    synthetic_body.cpp
    ../support/test_meshes.cpp
  DEPS exofit::cadgen
  LABELS slow)
