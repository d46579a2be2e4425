// SPDX-License-Identifier: GPL-3.0-or-later
// A user-given body frame ("exofit.frame", schema version 1; docs/formats.md). A landmarks file
// is accepted too: its detected frame is reused.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "exofit/core/anatomy.h"
#include "exofit/core/error.h"

namespace exofit::io {

inline constexpr int kFrameSchemaVersion = 1;

// A frame as read: bodyFromScan (scan mm → body mm) and the side when the file names one.
struct GivenFrame {
  Rigid3 bodyFromScan = Rigid3::Identity();
  std::optional<Side> side;
};

// The frame as JSON text.
std::string frameToJson(const GivenFrame& frame);

// Parses an "exofit.frame" or "exofit.landmarks" document. Errors: MalformedFile, SchemaMismatch
// (the transform is not rigid, a field is missing), NonFiniteValue.
Result<GivenFrame> frameFromJson(std::string_view text);

// Reads a frame file. Errors: as frameFromJson, plus FileNotFound, FileUnreadable.
Result<GivenFrame> readFrame(const std::filesystem::path& path);

}  // namespace exofit::io
