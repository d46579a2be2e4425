// SPDX-License-Identifier: GPL-3.0-or-later
// Reading and writing point clouds: PLY, PCD (through PCL), XYZ and CSV text.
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
  PointCloud cloud;    // mm
  std::string format;  // "ply", "pcd", "xyz", "csv"
  LengthUnit unit = LengthUnit::Millimetre;
};

// Reads a cloud. PLY faces, when present, are ignored. XYZ/CSV: one point per line,
// x y z [nx ny nz], separated by spaces, tabs, commas or semicolons; a header line and '#'
// comments are skipped. Errors: as readMesh, plus MissingData (no points).
Result<LoadedCloud> readPointCloud(const std::filesystem::path& path,
                                   const CloudReadOptions& options = {});

// Writes a cloud (mm) atomically as binary PLY, PCD (binary), XYZ or CSV by extension.
Status writePointCloud(const std::filesystem::path& path, const PointCloud& cloud);

}  // namespace exofit::io
