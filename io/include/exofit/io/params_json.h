// SPDX-License-Identifier: GPL-3.0-or-later
// The per-user parameter file params.json ("exofit.params", schema version 1; JSON Schema in
// docs/params.schema.json, fields explained in docs/kinematics.md): provenance, units, the
// landmarks and axes used, every [PM18] Table 1 length, joint ranges, rest angles, the device
// configuration and quality flags. Lengths mm, angles degrees, positions in the body frame.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "exofit/core/error.h"
#include "exofit/core/subject_parameters.h"

namespace exofit::io {

inline constexpr int kParamsSchemaVersion = 1;

// The parameters as a params.json text.
std::string paramsToJson(const SubjectParameters& parameters);

// Parses and validates a params.json text. Errors: MalformedFile (not JSON), SchemaMismatch
// (wrong schema name or version), InvalidParameters (a missing, unknown or mistyped field, a
// unit other than mm/deg, an out-of-range or inconsistent value — validateSubjectParameters;
// each names the field).
Result<SubjectParameters> paramsFromJson(std::string_view text);

// Reads a params.json file. Errors: as paramsFromJson, plus FileNotFound, FileUnreadable.
Result<SubjectParameters> readParams(const std::filesystem::path& path);

// Writes a params.json file atomically. Errors: OutputWriteFailed.
Status writeParams(const std::filesystem::path& path, const SubjectParameters& parameters);

}  // namespace exofit::io
