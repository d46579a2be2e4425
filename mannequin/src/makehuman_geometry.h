// SPDX-License-Identifier: GPL-3.0-or-later
// Small mesh measurements for the MakeHuman truth (internal to mannequin): first skin hit of a
// ray, the cross-section loop around an axis point, perimeters of vertex loops.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "exofit/core/mesh.h"

namespace exofit::mannequin::detail {

// The nearest intersection of the ray origin + s·direction (s > 0) with the triangles, and its
// distance s (direction need not be unit; s is in units of |direction|); nullopt on a miss.
struct RayHit {
  Eigen::Vector3d point;
  double distance = 0.0;
};
std::optional<RayHit> firstRayHit(const Vertices& vertices, const Faces& triangles,
                                  const Eigen::Vector3d& origin, const Eigen::Vector3d& direction);

// The closed loop where the plane through `centre` with unit `normal` cuts the triangles that
// winds around `centre` and is the shortest of those; its points in order. nullopt when no
// closed loop encloses the centre.
std::optional<std::vector<Eigen::Vector3d>> sectionLoopAround(const Vertices& vertices,
                                                              const Faces& triangles,
                                                              const Eigen::Vector3d& centre,
                                                              const Eigen::Vector3d& normal);

// Length of the closed polygon through `points`.
double closedPerimeter(const std::vector<Eigen::Vector3d>& points);

}  // namespace exofit::mannequin::detail
