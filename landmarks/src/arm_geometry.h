// SPDX-License-Identifier: GPL-3.0-or-later
// Internal: axes of the limb segments from cross-sections, and mesh helpers. Eigen only.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "exofit/core/mesh.h"

namespace exofit::landmarks::detail {

// A straight axis fitted to the centres of circles fitted to cross-sections of a limb.
struct LimbAxis {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();       // centroid of the section centres
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit, from `from` toward `to`
  double radiusMm = 0.0;                                 // median section radius
  double rmsMm = 0.0;  // RMS distance of the section centres from the axis
  int sections = 0;    // sections that gave a circle
};

// Fits the axis of the tube the points `members` of `points` form between the points `from` and
// `to`, using sections from fraction `lo` to `hi` of the way. Falls back to the line from→to.
LimbAxis fitLimbAxis(const Vertices& points, const std::vector<int>& members,
                     const Eigen::Vector3d& from, const Eigen::Vector3d& to, double lo, double hi);

// Closest points of two lines (p1 + s·d1, p2 + t·d2): their midpoint and the gap between them.
std::pair<Eigen::Vector3d, double> closestApproach(const Eigen::Vector3d& p1,
                                                   const Eigen::Vector3d& d1,
                                                   const Eigen::Vector3d& p2,
                                                   const Eigen::Vector3d& d2);

// The faces for which keep(centroid) holds, with their vertices (re-indexed).
Mesh subMesh(const Mesh& mesh, const std::function<bool(const Eigen::Vector3d&)>& keep);

}  // namespace exofit::landmarks::detail
