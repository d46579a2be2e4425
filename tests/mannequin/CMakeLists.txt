# SPDX-License-Identifier: GPL-3.0-or-later
exofit_test(mannequin
  SOURCES
    anthropometry_test.cpp
    mannequin_test.cpp
    ../support/mesh_probes.cpp
  DEPS exofit::mannequin)
