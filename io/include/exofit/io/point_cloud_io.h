// SPDX-License-Identifier: GPL-3.0-or-later
// Reading and writing point clouds: PLY and PCD through PCL, XYZ and CSV text.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/core/units.h"

namespace exofit::io {

struct CloudReadOptions {
  std::optional<LengthUnit> units = LengthUnit::Millimetre;  // nullopt: infer (body-sized)
};

struct LoadedCloud {
  PointCloud cloud;                          // mm; normals unit length when present
  std::string format;                        // "ply", "pcd", "xyz", "csv"
  LengthUnit unit = LengthUnit::Millimetre;  // the file's unit (given or inferred)
  Eigen::Index droppedInvalidPoints = 0;     // PLY/PCD points with a NaN coordinate (PCL's marker
                                             // of "no measurement" in organised clouds), removed
  bool normalsDiscarded = false;  // the file had normals, but some were zero or not finite
};

// Reads a cloud. PLY faces, when present, are ignored. XYZ/CSV: one point per line,
// x y z [nx ny nz], separated by spaces, tabs, commas or semicolons; a header line naming the
// columns (x, y, z, nx, ny, nz) and '#' or '//' comments are allowed. Without a header, columns
// 4–6 are normals when every row's triple has unit length, and are ignored otherwise.
// Errors (all name the file): FileNotFound, NotARegularFile, FileUnreadable, EmptyFile,
// UnsupportedFormat, TruncatedFile, MalformedFile (bad numbers with their line), NonFiniteValue,
// MissingData (no points), UnitsUndetermined.
Result<LoadedCloud> readPointCloud(const std::filesystem::path& path,
                                   const CloudReadOptions& options = {});

// Writes a cloud (mm) atomically as binary PLY or binary PCD (both float32, through PCL), XYZ or
// CSV (shortest round-trip decimals) by extension. Errors: UnsupportedFormat, InvalidArgument
// (empty cloud, non-finite points, normals of the wrong size), OutputWriteFailed.
Status writePointCloud(const std::filesystem::path& path, const PointCloud& cloud);

}  // namespace exofit::io
