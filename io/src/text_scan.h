// SPDX-License-Identifier: GPL-3.0-or-later
// Small tokenising helpers for the text formats io checks or parses itself (internal to io).
#pragma once

#include <charconv>
#include <cstdint>
#include <string_view>

namespace exofit::io::detail {

// Whitespace-separated tokens of a text with their 1-based line numbers. With `hashComments`,
// '#' starts a comment that runs to the end of its line.
class TextScanner {
 public:
  explicit TextScanner(std::string_view text, bool hashComments = false)
      : text_(text), hashComments_(hashComments) {}

  // The next token, or an empty view at the end of the text.
  std::string_view next() {
    skipSpace();
    const size_t start = pos_;
    tokenLine_ = line_;
    while (pos_ < text_.size() && !isSpace(text_[pos_]) && !(hashComments_ && text_[pos_] == '#'))
      ++pos_;
    return text_.substr(start, pos_ - start);
  }

  // Skips the rest of the current line (e.g. the name after "solid").
  void skipLine() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }

  // True when only whitespace and comments remain.
  bool atEnd() {
    skipSpace();
    return pos_ >= text_.size();
  }

  // Line of the token last returned by next().
  int line() const { return tokenLine_; }

 private:
  static bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
  }
  void skipSpace() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (isSpace(c)) {
        ++pos_;
      } else if (hashComments_ && c == '#') {
        skipLine();
      } else {
        break;
      }
    }
  }

  std::string_view text_;
  bool hashComments_;
  size_t pos_ = 0;
  int line_ = 1;
  int tokenLine_ = 1;
};

// Parses the whole token as a number ("1", "-2.5e3", "nan", "inf"; a leading '+' is allowed).
inline bool parseNumber(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

// Parses the whole token as a decimal integer.
inline bool parseInteger(std::string_view token, int64_t& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

// The token shortened for an error message.
inline std::string_view clipToken(std::string_view token) { return token.substr(0, 40); }

}  // namespace exofit::io::detail
