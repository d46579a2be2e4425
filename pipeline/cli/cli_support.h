// SPDX-License-Identifier: GPL-3.0-or-later
// Shared plumbing of the exofit subcommands: how a command is registered, how results and
// errors are printed (--json on stdout, logs on stderr), and progress on a terminal.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "exofit/core/error.h"
#include "exofit/core/progress.h"

namespace exofit::cli {

// The command chosen on the command line, run after parsing; returns the process exit code.
using CommandRunner = std::function<int()>;

// Registers one subcommand on `app`; when it is chosen, `runner` is set to run it.
using CommandRegistrar = void (*)(CLI::App& app, CommandRunner& runner);

// Options every command shares.
struct CommonOptions {
  bool json = false;  // machine-readable result on stdout
};

// Adds --json to `command`.
void addJsonFlag(CLI::App& command, CommonOptions& options);

// Prints `result` (pretty, one document) on stdout.
void printJson(const nlohmann::json& result);

// Reports a failure: one line "exofit: error: <message>" on stderr and, with --json, a
// {"status": "error", "error": {"code", "message"}} document on stdout. Returns the exit code.
int reportError(const Error& error, const CommonOptions& options);

// The JSON form of an error.
nlohmann::json errorJson(const Error& error);

// A progress callback that draws a one-line bar on stderr when stderr is a terminal and does
// nothing otherwise (pipes, CI logs).
ProgressCallback terminalProgress();

// Checks that `output` does not name the same file as `input`. Error: InvalidArgument.
Status refuseToOverwriteInput(const std::string& input, const std::string& output);

}  // namespace exofit::cli
