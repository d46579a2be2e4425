# SPDX-License-Identifier: GPL-3.0-or-later
exofit_test(kinematics
  SOURCES
    batch_fk_test.cpp
    forward_kinematics_test.cpp
    parameter_derivation_test.cpp
    parameters_from_landmarks_test.cpp
    sample_parameters_test.cpp
    scissors_mechanism_test.cpp
    ../support/synthetic_subject.cpp
  DEPS exofit::kinematics exofit::io)
