// SPDX-License-Identifier: GPL-3.0-or-later
// Checks and reads input files with the project's named errors (internal to io).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "exofit/core/error.h"

namespace exofit::io::detail {

// Fails with FileNotFound, NotARegularFile, FileUnreadable or EmptyFile (0 bytes), each message
// starting with the path; otherwise returns the size in bytes.
Result<std::uintmax_t> checkInputFile(const std::filesystem::path& path);

// The whole file as bytes, after checkInputFile.
Result<std::string> readWholeFile(const std::filesystem::path& path);

}  // namespace exofit::io::detail
