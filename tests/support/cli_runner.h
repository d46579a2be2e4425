// SPDX-License-Identifier: GPL-3.0-or-later
// Runs the built exofit CLI (EXOFIT_CLI_PATH) as a child process and captures what it says.
#pragma once

#include <nlohmann/json_fwd.hpp>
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

// A CLI's --json output as a document; a discarded (is_discarded()) value when it is not JSON.
nlohmann::json parseJson(const std::string& text);

// The lines of a text, without their newlines.
std::vector<std::string> lines(const std::string& text);

}  // namespace exofit::test
