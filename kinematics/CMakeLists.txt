# SPDX-License-Identifier: GPL-3.0-or-later
# kinematics: pure math on core types (Eigen only): the exoskeleton chain, its variants, batch
# forward kinematics, the scissors shoulder mechanism and the per-user parameter derivation.
exofit_module(kinematics
  SOURCES
    src/batch_fk.cpp
    src/exoskeleton_model.cpp
    src/forward_kinematics.cpp
    src/parameter_derivation.cpp
    src/scissors_mechanism.cpp
  PUBLIC_DEPS exofit::core
  PRIVATE_DEPS Threads::Threads)
