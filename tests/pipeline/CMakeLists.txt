# SPDX-License-Identifier: GPL-3.0-or-later
find_package(nlohmann_json 3.11 REQUIRED)
# The fk, ssm and params commands (issue 5), run through the built exofit binary.
exofit_test(cli_kinematics
  SOURCES
    cli_kinematics_test.cpp
    ../support/synthetic_subject.cpp
  DEPS exofit::io exofit::kinematics nlohmann_json::nlohmann_json)
add_dependencies(exofit_cli_kinematics_tests exofit)
