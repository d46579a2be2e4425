// SPDX-License-Identifier: GPL-3.0-or-later
// Reading MakeHuman's text files with the project's named errors (internal to mannequin).
#pragma once

#include <charconv>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "exofit/core/error.h"

namespace exofit::mannequin::detail {

// The whole file as bytes. Errors: FileNotFound, NotARegularFile, FileUnreadable, EmptyFile,
// each message starting with the path.
Result<std::string> readTextFile(const std::filesystem::path& path);

// The whole file, gunzipped when it is a gzip stream (plain text passes through unchanged).
// Errors: as readTextFile, plus MalformedFile (corrupt stream), TruncatedFile (stream cut short).
Result<std::string> readMaybeGzipFile(const std::filesystem::path& path);

// Splits `text` at spaces and tabs (no empty fields).
std::vector<std::string_view> splitFields(std::string_view text);

// Calls `f(line, lineNumber)` for every line of `text` (without "\n" or "\r\n"); stops early and
// returns the first error `f` returns.
template <class F>
Status forEachLine(std::string_view text, F&& f) {
  int number = 0;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++number;
    if (Status s = f(line, number); !s) return s;
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
  return {};
}

// Whole-field number parsing (locale-independent); nullopt when the field is not a number.
inline std::optional<double> parseDouble(std::string_view field) {
  double value = 0.0;
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || end != field.data() + field.size()) return std::nullopt;
  return value;
}

inline std::optional<long long> parseInteger(std::string_view field) {
  long long value = 0;
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || end != field.data() + field.size()) return std::nullopt;
  return value;
}

}  // namespace exofit::mannequin::detail
