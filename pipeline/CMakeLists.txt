# SPDX-License-Identifier: GPL-3.0-or-later
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt REQUIRED)

configure_file(include/exofit/pipeline/version.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/exofit/pipeline/version.h @ONLY)
add_library(exofit_pipeline_version INTERFACE)
target_include_directories(exofit_pipeline_version INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated)

add_subdirectory(report)

# The pipeline library: the stages as library calls (the CLI commands and `exofit design`
# share them), the design run with its stage cache, the report and batch runs.
exofit_module(pipeline
  SOURCES
    src/batch.cpp
    src/design.cpp
    src/design_landmarks.cpp
    src/design_parts.cpp
    src/design_report.cpp
    src/design_workspace.cpp
    src/part_design.cpp
    src/report_html.cpp
    src/skin_cache.cpp
    src/stage_cache.cpp
    ${EXOFIT_REPORT_ASSETS_CPP}
  PUBLIC_DEPS exofit::core exofit::cadgen
  PRIVATE_DEPS exofit::io exofit::kinematics exofit::landmarks exofit::workspace
               exofit_pipeline_version nlohmann_json::nlohmann_json fmt::fmt)
set_source_files_properties(${EXOFIT_REPORT_ASSETS_CPP} PROPERTIES GENERATED TRUE)
add_dependencies(exofit_pipeline exofit_report_assets)

add_executable(exofit
  cli/main.cpp
  cli/cli_support.cpp
  cli/report_json.cpp
  cli/cmd_inspect.cpp
  cli/cmd_batch.cpp
  cli/cmd_design.cpp
  cli/cmd_landmarks.cpp
  cli/cmd_fit.cpp
  cli/cmd_mocap.cpp
  cli/cmd_mannequin.cpp
  cli/cmd_check.cpp
  cli/cmd_cadgen.cpp
  cli/part_output.cpp
  cli/ssm_output.cpp
  cli/cmd_simulate_scan.cpp
  cli/cmd_volume.cpp
  cli/cmd_workspace.cpp
  cli/workspace_cli.cpp
  cli/cmd_subject.cpp
  cli/cmd_fk.cpp
  cli/cmd_params.cpp
  cli/cmd_ssm.cpp
  cli/kinematics_json.cpp)
# Every command file includes CLI11 2.1, whose header alone costs ~8 s of CPU per translation
# unit (its validator objects are compiled in each): one unity batch per 8 files compiles it 3
# times instead of 23 (EXOFIT_UNITY_CLI=OFF for one file per unit while working on a command).
option(EXOFIT_UNITY_CLI "Compile the exofit command files in unity batches" ON)
if(EXOFIT_UNITY_CLI)
  set_target_properties(exofit PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
target_link_libraries(exofit PRIVATE exofit::pipeline exofit::core exofit::io exofit::kinematics
                                     exofit::landmarks exofit::workspace exofit::cadgen
                                     exofit::mannequin exofit_pipeline_version
                                     CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
exofit_apply_warnings(exofit)
set_target_properties(exofit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
