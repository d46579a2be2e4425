// SPDX-License-Identifier: GPL-3.0-or-later
// Runs the built exofit CLI (EXOFIT_CLI_PATH) as a child process and captures what it says.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace exofit::test {

struct CliResult {
  int exitCode = -1;  // the process exit status; -1 when it did not exit normally (a crash)
  std::string out;    // stdout
  std::string err;    // stderr
};

// Runs `exofit args...` and waits for it.
CliResult runCli(const std::vector<std::string>& args);

// The same as user nobody (65534); nullopt when privileges cannot be dropped.
std::optional<CliResult> runCliAsNobody(const std::vector<std::string>& args);

// The lines of a text, without their newlines.
std::vector<std::string> lines(const std::string& text);

}  // namespace exofit::test
