// SPDX-License-Identifier: GPL-3.0-or-later
// The exofit subcommands, one registrar each (cli/cmd_<name>.cpp).
#pragma once

#include "cli_support.h"

namespace exofit::cli {

void addInspectCommand(CLI::App& app, CommandRunner& runner);
void addDesignCommand(CLI::App& app, CommandRunner& runner);
void addBatchCommand(CLI::App& app, CommandRunner& runner);
void addMannequinCommand(CLI::App& app, CommandRunner& runner);
void addCheckCommand(CLI::App& app, CommandRunner& runner);
void addCadgenCommand(CLI::App& app, CommandRunner& runner);
void addLandmarksCommand(CLI::App& app, CommandRunner& runner);
void addMocapCommand(CLI::App& app, CommandRunner& runner);
void addVolumeCommand(CLI::App& app, CommandRunner& runner);
void addFitCommand(CLI::App& app, CommandRunner& runner);
void addSimulateScanCommand(CLI::App& app, CommandRunner& runner);
void addSubjectCommand(CLI::App& app, CommandRunner& runner);
void addParamsCommand(CLI::App& app, CommandRunner& runner);
void addFkCommand(CLI::App& app, CommandRunner& runner);
void addSsmCommand(CLI::App& app, CommandRunner& runner);
void addWorkspaceCommand(CLI::App& app, CommandRunner& runner);

}  // namespace exofit::cli
