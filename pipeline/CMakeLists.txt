# SPDX-License-Identifier: GPL-3.0-or-later
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt REQUIRED)

configure_file(include/exofit/pipeline/version.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/exofit/pipeline/version.h @ONLY)
add_library(exofit_pipeline_version INTERFACE)
target_include_directories(exofit_pipeline_version INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated)

add_executable(exofit
  cli/main.cpp
  cli/cli_support.cpp
  cli/report_json.cpp
  cli/cmd_inspect.cpp
  cli/cmd_simulate_scan.cpp
  cli/cmd_fk.cpp
  cli/cmd_params.cpp
  cli/cmd_ssm.cpp
  cli/kinematics_json.cpp)
target_link_libraries(exofit PRIVATE exofit::core exofit::io exofit::kinematics exofit::mannequin
                                     exofit_pipeline_version
                                     CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
exofit_apply_warnings(exofit)
set_target_properties(exofit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
