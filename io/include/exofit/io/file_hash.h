// SPDX-License-Identifier: GPL-3.0-or-later
// Content hashes of input files, recorded in outputs so a result names the exact scan it came
// from, and used as cache keys by the design pipeline.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "exofit/core/error.h"

namespace exofit::io {

// SHA-256 of the file's bytes as 64 lowercase hex digits (OpenSSL libcrypto).
// Errors: FileNotFound, NotARegularFile, FileUnreadable (an empty file hashes normally).
Result<std::string> sha256File(const std::filesystem::path& path);

// SHA-256 of `bytes` as 64 lowercase hex digits.
std::string sha256Hex(std::string_view bytes);

}  // namespace exofit::io
