// SPDX-License-Identifier: GPL-3.0-or-later
// Which kind of exofit JSON document a file holds, so a command can accept several kinds
// (a truth file or a landmarks file) and dispatch on the answer.
#pragma once

#include <filesystem>
#include <string>

#include "exofit/core/error.h"

namespace exofit::io {

// The "schema" string of a JSON document ("exofit.truth", "exofit.landmarks", …).
// Errors: FileNotFound, FileUnreadable, EmptyFile, MalformedFile (not JSON), SchemaMismatch
// (not an object, or no "schema" string); each message starts with the path.
Result<std::string> readDocumentSchema(const std::filesystem::path& path);

}  // namespace exofit::io
