// SPDX-License-Identifier: GPL-3.0-or-later
// The override file ("exofit.landmark_overrides", schema version 1; docs/formats.md): hand-placed
// landmark positions in the input scan's frame, mm, that replace detected ones.
#pragma once

#include <filesystem>
#include <string>

#include "exofit/core/error.h"
#include "exofit/core/landmark_result.h"

namespace exofit::io {

inline constexpr int kOverridesSchemaVersion = 1;

// The overrides as JSON text (scanSha256 may be empty).
std::string overridesToJson(const LandmarkOverrides& overrides, const std::string& scanSha256);

// Parses an override document; `scanSha256`, when the document names one, is returned in
// `namedSha256`. Errors: MalformedFile, SchemaMismatch (unknown landmark, wrong units or frame),
// NonFiniteValue.
Result<LandmarkOverrides> overridesFromJson(std::string_view text,
                                            std::string* namedSha256 = nullptr);

// Reads an override file. Errors: as overridesFromJson, plus FileNotFound, FileUnreadable.
Result<LandmarkOverrides> readOverrides(const std::filesystem::path& path,
                                        std::string* namedSha256 = nullptr);

// Writes an override file atomically. Errors: OutputWriteFailed.
Status writeOverrides(const std::filesystem::path& path, const LandmarkOverrides& overrides,
                      const std::string& scanSha256);

}  // namespace exofit::io
