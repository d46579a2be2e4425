# SPDX-License-Identifier: GPL-3.0-or-later
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt REQUIRED)

configure_file(include/exofit/pipeline/version.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/exofit/pipeline/version.h @ONLY)
add_library(exofit_pipeline_version INTERFACE)
target_include_directories(exofit_pipeline_version INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# The stages as library calls (the CLI and `exofit design` share them).
exofit_module(pipeline
  SOURCES
    src/part_design.cpp
  PUBLIC_DEPS exofit::core exofit::cadgen
  PRIVATE_DEPS exofit::io fmt::fmt)

add_executable(exofit
  cli/main.cpp
  cli/cli_support.cpp
  cli/report_json.cpp
  cli/cmd_inspect.cpp
  cli/cmd_mannequin.cpp
  cli/cmd_check.cpp
  cli/cmd_cadgen.cpp
  cli/part_output.cpp
  cli/ssm_output.cpp
  cli/cmd_landmarks.cpp
  cli/cmd_fit.cpp
  cli/cmd_mocap.cpp
  cli/cmd_simulate_scan.cpp
  cli/cmd_volume.cpp
  cli/cmd_workspace.cpp
  cli/workspace_cli.cpp
  cli/cmd_subject.cpp
  cli/cmd_fk.cpp
  cli/cmd_params.cpp
  cli/cmd_ssm.cpp
  cli/kinematics_json.cpp)
target_link_libraries(exofit PRIVATE exofit::core exofit::io exofit::kinematics exofit::landmarks
                                     exofit::workspace exofit::mannequin exofit::cadgen
                                     exofit::pipeline
                                     exofit_pipeline_version
                                     CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
exofit_apply_warnings(exofit)
set_target_properties(exofit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
