// SPDX-License-Identifier: GPL-3.0-or-later
// The landmarks file LANDMARKS.json ("exofit.landmarks", schema version 1; docs/formats.md):
// landmarks, axes and joint centres in the input scan's frame (mm), the body frame, quality,
// the options used and the scan's identity.
#pragma once

#include <filesystem>
#include <string>

#include "exofit/core/error.h"
#include "exofit/core/landmark_result.h"
#include "exofit/core/units.h"

namespace exofit::io {

inline constexpr int kLandmarksSchemaVersion = 1;

// A landmark result with the identity of the scan it was found on.
struct LandmarksDocument {
  LandmarkResult result;
  std::string scanFile;                          // path as given on the command line
  std::string scanSha256;                        // hex digest of the scan file's bytes
  LengthUnit scanUnit = LengthUnit::Millimetre;  // unit of the scan file's numbers
  bool scanUnitInferred = true;                  // false when --units was given
  std::string generator;                         // e.g. "exofit 0.1.0"
};

// The document as JSON text.
std::string landmarksToJson(const LandmarksDocument& doc);

// Parses a landmarks document. Errors: MalformedFile, SchemaMismatch (naming the field),
// NonFiniteValue.
Result<LandmarksDocument> landmarksFromJson(std::string_view text);

// Reads a landmarks file. Errors: as landmarksFromJson, plus FileNotFound, FileUnreadable.
Result<LandmarksDocument> readLandmarks(const std::filesystem::path& path);

// Writes a landmarks file atomically. Errors: OutputWriteFailed.
Status writeLandmarks(const std::filesystem::path& path, const LandmarksDocument& doc);

}  // namespace exofit::io
