// SPDX-License-Identifier: GPL-3.0-or-later
#include "mocap_text.h"

#include <charconv>
#include <cmath>
#include <limits>

namespace exofit::io::detail {

std::vector<TextLine> splitLines(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  std::vector<TextLine> lines;
  size_t start = 0, number = 1;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    const bool terminated = end != std::string_view::npos;
    std::string_view line = text.substr(start, terminated ? end - start : std::string_view::npos);
    if (line.ends_with('\r')) line.remove_suffix(1);
    lines.push_back({line, number++, terminated});
    if (!terminated) break;
    start = end + 1;
  }
  return lines;
}

std::vector<std::string_view> splitCells(std::string_view line, char delimiter) {
  std::vector<std::string_view> cells;
  size_t start = 0;
  while (true) {
    const size_t end = line.find(delimiter, start);
    std::string_view cell = line.substr(start, end == std::string_view::npos ? end : end - start);
    while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t')) cell.remove_prefix(1);
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t')) cell.remove_suffix(1);
    cells.push_back(cell);
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return cells;
}

void dropTrailingEmpty(std::vector<std::string_view>& cells) {
  while (!cells.empty() && cells.back().empty()) cells.pop_back();
}

std::optional<double> parseNumber(std::string_view cell) {
  if (cell == "NaN" || cell == "nan" || cell == "NAN" || cell == "-nan")
    return std::numeric_limits<double>::quiet_NaN();
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  if (ec != std::errc() || end != cell.data() + cell.size()) return std::nullopt;
  return value;
}

}  // namespace exofit::io::detail
