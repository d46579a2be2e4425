# SPDX-License-Identifier: GPL-3.0-or-later
exofit_test(mannequin
  SOURCES
    anthropometry_test.cpp
  DEPS exofit::mannequin)
