// SPDX-License-Identifier: GPL-3.0-or-later
// Reading motion-capture marker trajectories: C3D, OpenSim TRC and Vicon Nexus CSV exports.
// Every reader checks what it reads and hands back positions in mm with the file's facts.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/core/marker_trajectories.h"
#include "exofit/core/units.h"

namespace exofit::io {

enum class MocapFormat { C3d, Trc, ViconCsv };

std::string_view mocapFormatName(MocapFormat format);  // "c3d", "trc", "vicon-csv"

// The format named by a path's extension (.c3d, .trc, .csv; case-insensitive); nullopt else.
std::optional<MocapFormat> mocapFormatFromPath(const std::filesystem::path& path);

// What a reader does when a file holds fewer frames than its header declares (C3D), or its
// last text row is cut short (TRC, CSV).
enum class TruncatedData {
  Fail,                // TruncatedFile error (the default: a cut file is usually a copy gone wrong)
  KeepCompleteFrames,  // keep every complete frame and say so in MocapFileInfo::warnings
};

struct MocapReadOptions {
  TruncatedData truncated = TruncatedData::Fail;  // see TruncatedData
  std::optional<LengthUnit> units =
      std::nullopt;  // overrides the unit the file declares; nullopt: the file's
};

// What the reader found besides the trajectories.
struct MocapFileInfo {
  MocapFormat format = MocapFormat::C3d;
  std::string encoding;  // C3D: "intel-float", "dec-integer", "mips-float", …; text: "text"
  LengthUnit unit = LengthUnit::Millimetre;  // unit of the stored numbers (scaled to mm on read)
  Eigen::Index declaredFrames = 0;           // frames the header announces (CSV: the rows found)
  Eigen::Index storedFrames = 0;             // frames read
  Eigen::Index missingSamples = 0;    // marker-frames without a position (gap, invalid residual)
  Eigen::Index nonFiniteSamples = 0;  // of those, coordinates stored as NaN or infinity
  double pointScale = 0.0;            // C3D POINT:SCALE (negative: float storage); 0 for text
  int analogChannelsPerFrame = 0;     // C3D analog words per 3D frame (skipped)
  std::vector<std::string> warnings;  // facts a user should know (frame-count mismatch, …)
};

// A recording as read.
struct LoadedMocap {
  MarkerTrajectories trajectories;  // positions in mm
  MocapFileInfo info;
  MarkerPositions residualsMm;  // C3D only: #frames × #markers residuals, mm (NaN if invalid)
};

// Reads a C3D, TRC or Vicon CSV file, chosen by extension. Errors (all name the file):
// FileNotFound, NotARegularFile, FileUnreadable, EmptyFile, UnsupportedFormat (extension or
// content), TruncatedFile, MalformedFile, UnitsUndetermined (unknown unit), MissingData (no
// markers or no frames).
Result<LoadedMocap> readMocap(const std::filesystem::path& path,
                              const MocapReadOptions& options = {});

}  // namespace exofit::io
