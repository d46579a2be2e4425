# SPDX-License-Identifier: GPL-3.0-or-later
exofit_test(mannequin
  SOURCES
    scan_simulator_test.cpp
    ray_caster_test.cpp
    ../support/implicit_bodies.cpp
    ../support/test_meshes.cpp
  DEPS exofit::mannequin)
