// SPDX-License-Identifier: GPL-3.0-or-later
// Progress and log reporting without a dependency on the CLI: algorithms call these, the CLI
// decides where the messages go (a terminal bar, a log file, nowhere).
#pragma once

#include <functional>
#include <string_view>

namespace exofit {

// Called with a stage name and the completed fraction 0–1 of that stage.
using ProgressCallback = std::function<void(std::string_view stage, double fraction)>;

enum class LogLevel { Debug, Info, Warning, Error };

// Where log lines go; the default writes "exofit: warning: …" to stderr for Warning and above.
using LogSink = std::function<void(LogLevel level, std::string_view message)>;

// Replaces the process-wide log sink (thread-safe); returns the previous one.
LogSink setLogSink(LogSink sink);

// Sends one line to the current sink.
void log(LogLevel level, std::string_view message);

inline void logInfo(std::string_view m) { log(LogLevel::Info, m); }
inline void logWarning(std::string_view m) { log(LogLevel::Warning, m); }

}  // namespace exofit
