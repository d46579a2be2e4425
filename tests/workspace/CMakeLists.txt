# SPDX-License-Identifier: GPL-3.0-or-later
exofit_test(workspace
  SOURCES
    ../support/synthetic_subject.cpp
    ../support/test_meshes.cpp
    analytical_workspace_test.cpp
    anatomical_workspace_test.cpp
    concave_hull_test.cpp
    device_workspace_test.cpp
    fit_plot_test.cpp
    fitting_index_test.cpp
    intersection_test.cpp
    low_discrepancy_test.cpp
  DEPS exofit::workspace exofit::io)
exofit_test(workspace_slow
  SOURCES
    workspace_slow_test.cpp
  DEPS exofit::workspace
  LABELS slow)
