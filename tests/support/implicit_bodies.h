// SPDX-License-Identifier: GPL-3.0-or-later
// Analytic test bodies: signed distance functions of spheres, capsules and boxes, their unions,
// and a marching-tetrahedra mesher that turns them into closed, edge-manifold, outward meshes.
#pragma once

#include <functional>

#include "exofit/core/mesh.h"

namespace exofit::test {

// A signed distance (mm): negative inside, positive outside.
using SignedDistance = std::function<double(const Eigen::Vector3d&)>;

// Ball of `radiusMm` about `centreMm`.
SignedDistance sphereDistance(const Eigen::Vector3d& centreMm, double radiusMm);

// Points within `radiusMm` of the segment a–b.
SignedDistance capsuleDistance(const Eigen::Vector3d& aMm, const Eigen::Vector3d& bMm,
                               double radiusMm);

// Axis-aligned box with corners `lowMm` and `highMm`.
SignedDistance boxDistance(const Eigen::Vector3d& lowMm, const Eigen::Vector3d& highMm);

// The union of the solids (minimum of the distances).
SignedDistance unionOf(std::vector<SignedDistance> parts);

// The zero level set of `distance` inside the box [lowMm, highMm], sampled on a grid of
// `cellMm` cubes split into six tetrahedra each (Kuhn triangulation). Closed wherever the solid
// stays inside the box; faces outward.
Mesh meshSignedDistance(const SignedDistance& distance, const Eigen::Vector3d& lowMm,
                        const Eigen::Vector3d& highMm, double cellMm);

}  // namespace exofit::test
