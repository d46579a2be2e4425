// SPDX-License-Identifier: GPL-3.0-or-later
// Line and cell splitting for the text mocap formats (internal to io).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace exofit::io::detail {

// One line of a text file without its line break; `number` counts from 1.
struct TextLine {
  std::string_view text;
  size_t number = 0;
  bool terminated = true;  // false for a last line without a line break
};

// The lines of `text` (LF or CRLF), a UTF-8 byte-order mark removed from the first.
std::vector<TextLine> splitLines(std::string_view text);

// Cells of a line split at `delimiter`, each trimmed of spaces.
std::vector<std::string_view> splitCells(std::string_view line, char delimiter);

// Trailing empty cells removed.
void dropTrailingEmpty(std::vector<std::string_view>& cells);

// A decimal number, or nullopt when the cell is not one; "NaN"/"nan" gives NaN.
std::optional<double> parseNumber(std::string_view cell);

}  // namespace exofit::io::detail
