// SPDX-License-Identifier: GPL-3.0-or-later
// Content hashes of input files, recorded in outputs so a result names the exact scan it came
// from.
#pragma once

#include <filesystem>
#include <string>

#include "exofit/core/error.h"

namespace exofit::io {

// SHA-256 of the file's bytes as 64 lowercase hex digits (OpenSSL libcrypto).
// Errors: FileNotFound, NotARegularFile, FileUnreadable (an empty file hashes normally).
Result<std::string> sha256File(const std::filesystem::path& path);

}  // namespace exofit::io
