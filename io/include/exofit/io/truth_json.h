// SPDX-License-Identifier: GPL-3.0-or-later
// The ground-truth file of a virtual subject ("exofit.truth", schema version 1; documented in
// docs/formats.md): JSON, coordinates in mm in the frame of the mesh it describes.
#pragma once

#include <filesystem>
#include <string>

#include "exofit/core/error.h"
#include "exofit/core/subject_truth.h"

namespace exofit::io {

inline constexpr int kTruthSchemaVersion = 1;

// The truth as a JSON text.
std::string truthToJson(const SubjectTruth& truth);

// Parses a truth document. Errors: MalformedFile (not JSON), SchemaMismatch (wrong schema or
// version, a missing or mistyped field, naming the field).
Result<SubjectTruth> truthFromJson(std::string_view text);

// Reads a truth file. Errors: as truthFromJson, plus FileNotFound, FileUnreadable.
Result<SubjectTruth> readTruth(const std::filesystem::path& path);

// Writes a truth file atomically. Errors: OutputWriteFailed.
Status writeTruth(const std::filesystem::path& path, const SubjectTruth& truth);

}  // namespace exofit::io
