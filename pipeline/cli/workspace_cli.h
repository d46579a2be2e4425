// SPDX-License-Identifier: GPL-3.0-or-later
// What the workspace commands (workspace, mocap, volume, fit) share: cloud input with units,
// the --alpha MM|auto option, hull reports.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/workspace/concave_hull.h"

namespace exofit::cli {

// How clouds and volumes are framed in every report.
inline constexpr const char* kBaseFrameDescription =
    "kinematic base frame: x lateral toward the arm, y anterior, z superior (mm)";

// "auto" → nullopt; a positive number of mm → that R. Errors: InvalidArgument.
Result<std::optional<double>> parseAlphaRadius(const std::string& text);

// The points of a cloud file (PLY, XYZ, CSV, PCD) in mm; `units` is mm, cm, dm, m or auto.
// Errors: those of io::readPointCloud, InvalidArgument (unknown unit).
Result<Vertices> readCloudPoints(const std::string& path, const std::string& units);

// Every fact of a hull as JSON (volumes in m³, lengths in mm).
nlohmann::json hullJson(const workspace::Hull& hull);

// One line for people: volume, R and how it was chosen, points, boundary shape.
std::string hullText(const workspace::Hull& hull);

}  // namespace exofit::cli
