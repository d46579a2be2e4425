// SPDX-License-Identifier: GPL-3.0-or-later
// XYZ and CSV point clouds, read and written by exofit (no library reads them; internal to io).
#pragma once

#include <filesystem>
#include <string>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"

namespace exofit::io::detail {

// Points (and normals) of an XYZ/CSV text in the file's units; grammar in point_cloud_io.h.
// Errors: MalformedFile (with the line), NonFiniteValue, MissingData, EmptyFile.
Result<PointCloud> readCloudText(const std::filesystem::path& path);

enum class CloudTextStyle { Xyz, Csv };

// "x y z [nx ny nz]" lines (Xyz), or a "x,y,z[,nx,ny,nz]" header and comma-separated rows (Csv).
std::string cloudText(const PointCloud& cloud, CloudTextStyle style);

}  // namespace exofit::io::detail
