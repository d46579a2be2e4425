// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/progress.h"

#include <cstdio>
#include <mutex>
#include <string>

namespace exofit {

namespace {

std::mutex& sinkMutex() {
  static std::mutex m;
  return m;
}

void defaultSink(LogLevel level, std::string_view message) {
  if (level < LogLevel::Warning) return;
  const char* tag = level == LogLevel::Error ? "error" : "warning";
  std::fprintf(stderr, "exofit: %s: %.*s\n", tag, static_cast<int>(message.size()), message.data());
}

LogSink& currentSink() {
  static LogSink sink = defaultSink;
  return sink;
}

}  // namespace

LogSink setLogSink(LogSink sink) {
  std::lock_guard lock(sinkMutex());
  LogSink previous = std::move(currentSink());
  currentSink() = sink ? std::move(sink) : LogSink(defaultSink);
  return previous;
}

void log(LogLevel level, std::string_view message) {
  std::lock_guard lock(sinkMutex());
  currentSink()(level, message);
}

}  // namespace exofit
