// SPDX-License-Identifier: GPL-3.0-or-later
// The whole content of a small file (a stage's JSON, a child's log) as bytes; private to pipeline.
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace exofit::pipeline::detail {

// nullopt when the file cannot be opened; the bytes as they are otherwise (no newline handling).
inline std::optional<std::string> readFileText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace exofit::pipeline::detail
