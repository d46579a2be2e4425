// SPDX-License-Identifier: GPL-3.0-or-later
// Small mesh measurements for the MakeHuman truth (internal to mannequin): the cross-section
// loop around an axis point and the perimeter of a closed polygon. (Ray hits: ray_caster.h.)
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "exofit/core/mesh.h"

namespace exofit::mannequin::detail {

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
