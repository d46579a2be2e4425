# SPDX-License-Identifier: GPL-3.0-or-later
exofit_test(mannequin
  SOURCES
    anthropometry_test.cpp
    mannequin_test.cpp
    ../support/mesh_probes.cpp
  DEPS exofit::mannequin)
# The mesh probes walk every triangle through Eigen: optimise them like the module itself.
target_compile_options(exofit_mannequin_tests PRIVATE $<$<CONFIG:Debug>:-O2>)
