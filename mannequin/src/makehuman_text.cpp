// SPDX-License-Identifier: GPL-3.0-or-later
#include "makehuman_text.h"

#include <fmt/format.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

namespace exofit::mannequin::detail {

namespace {

Status checkReadable(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    return fail(ErrorCode::FileNotFound, fmt::format("{}: no such file", path.string()));
  if (!std::filesystem::is_regular_file(status))
    return fail(ErrorCode::NotARegularFile,
                fmt::format("{}: not a regular file (a folder or device?)", path.string()));
  return {};
}

}  // namespace

Result<std::string> readTextFile(const std::filesystem::path& path) {
  if (Status s = checkReadable(path); !s) return std::unexpected(s.error());
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return fail(ErrorCode::FileUnreadable,
                fmt::format("{}: cannot open ({})", path.string(), std::strerror(errno)));
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad())
    return fail(ErrorCode::FileUnreadable, fmt::format("{}: read error", path.string()));
  std::string text = std::move(bytes).str();
  if (text.empty()) return fail(ErrorCode::EmptyFile, fmt::format("{}: empty file", path.string()));
  return text;
}

Result<std::string> readMaybeGzipFile(const std::filesystem::path& path) {
  if (Status s = checkReadable(path); !s) return std::unexpected(s.error());
  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr)
    return fail(ErrorCode::FileUnreadable,
                fmt::format("{}: cannot open ({})", path.string(), std::strerror(errno)));
  std::string text;
  char buffer[1 << 16];
  int got = 0;
  while ((got = gzread(file, buffer, sizeof buffer)) > 0) text.append(buffer, got);
  int zerr = Z_OK;
  const char* message = gzerror(file, &zerr);
  const std::string reason = message ? message : "";
  gzclose(file);
  if (got < 0 || (zerr != Z_OK && zerr != Z_STREAM_END)) {
    // zlib reports a stream that ends early as Z_BUF_ERROR ("unexpected end of file").
    if (zerr == Z_BUF_ERROR)
      return fail(
          ErrorCode::TruncatedFile,
          fmt::format("{}: gzip stream ends early ({}); re-copy the file", path.string(), reason));
    return fail(
        ErrorCode::MalformedFile,
        fmt::format("{}: corrupt gzip stream ({}); re-copy the file", path.string(), reason));
  }
  return text;
}

std::vector<std::string_view> splitFields(std::string_view text) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
    if (i > start) fields.push_back(text.substr(start, i - start));
  }
  return fields;
}

}  // namespace exofit::mannequin::detail
