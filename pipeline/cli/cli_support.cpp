// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli_support.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <mutex>

#include "exofit/core/atomic_file.h"

namespace exofit::cli {

void addJsonFlag(CLI::App& command, CommonOptions& options) {
  command.add_flag("--json", options.json,
                   "Print the result as one JSON document on stdout (logs stay on stderr)");
}

void printJson(const nlohmann::json& result) { std::cout << result.dump(2) << std::endl; }

nlohmann::json errorJson(const Error& error) {
  return {{"code", std::string(errorCodeName(error.code))}, {"message", error.message}};
}

int reportError(const Error& error, const CommonOptions& options) {
  std::fprintf(stderr, "exofit: error: %s\n", error.message.c_str());
  if (options.json) printJson({{"status", "error"}, {"error", errorJson(error)}});
  return exitCodeFor(error.code);
}

ProgressCallback terminalProgress() {
  if (!::isatty(STDERR_FILENO)) return [](std::string_view, double) {};
  struct State {
    std::mutex mutex;
    std::string stage;
    int lastPercent = -1;
  };
  auto state = std::make_shared<State>();
  return [state](std::string_view stage, double fraction) {
    std::lock_guard lock(state->mutex);
    const int percent = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100.0 + 0.5);
    if (stage == state->stage && percent == state->lastPercent) return;
    state->stage = std::string(stage);
    state->lastPercent = percent;
    const int filled = percent * 30 / 100;
    std::fprintf(stderr, "\r\033[K%-24.24s [%.*s%*s] %3d%%", state->stage.c_str(), filled,
                 "##############################", 30 - filled, "", percent);
    if (percent >= 100) std::fputc('\n', stderr);
    std::fflush(stderr);
  };
}

Status refuseToOverwriteInput(const std::string& input, const std::string& output) {
  if (sameFile(input, output))
    return fail(
        ErrorCode::InvalidArgument,
        fmt::format("{}: the output would overwrite the input; choose another path", output));
  return {};
}

}  // namespace exofit::cli
