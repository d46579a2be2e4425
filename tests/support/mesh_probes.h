// SPDX-License-Identifier: GPL-3.0-or-later
// Geometric probes of triangle meshes for tests: inside by ray parity, plane sections, distance
// to the surface. Brute force (O(#faces) per query), exact enough for test meshes.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "exofit/core/mesh.h"

namespace exofit::test {

// Whether `p` is inside the closed mesh: the majority over three ray directions of the parity of
// the ray's crossings.
bool insideByRayParity(const Mesh& mesh, const Eigen::Vector3d& p);

// Unsigned distance from `p` to the nearest triangle, mm.
double distanceToMesh(const Mesh& mesh, const Eigen::Vector3d& p);

// One closed loop of the intersection of a mesh with a plane.
struct SectionLoop {
  std::vector<Eigen::Vector3d> points;  // in order, last joined to first
  double perimeterMm = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // area centroid of the planar polygon
  bool contains(const Eigen::Vector3d& p, const Eigen::Vector3d& normal) const;
};

// The loops of the section by the plane through `point` with `normal`.
std::vector<SectionLoop> planeSection(const Mesh& mesh, const Eigen::Vector3d& point,
                                      const Eigen::Vector3d& normal);

// The loop that encloses `point` (in the plane), if any.
std::optional<SectionLoop> sectionAround(const Mesh& mesh, const Eigen::Vector3d& point,
                                         const Eigen::Vector3d& normal);

}  // namespace exofit::test
