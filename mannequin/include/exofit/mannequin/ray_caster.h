// SPDX-License-Identifier: GPL-3.0-or-later
// First-hit ray casting against a triangle mesh through a bounding-volume hierarchy (CGAL's
// AABB tree, built once and queried from several threads). Lengths in mm.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "exofit/core/mesh.h"

namespace exofit::mannequin {

// Where a ray first meets the mesh.
struct RayHit {
  double distanceMm = 0.0;                            // along the unit ray direction
  Eigen::Vector3d pointMm = Eigen::Vector3d::Zero();  // origin + distanceMm · direction
  int face = -1;                                      // row of the mesh's faces that was hit
};

// A mesh prepared for ray queries. Immutable after construction; every query is thread-safe.
class RayCaster {
 public:
  // Builds the hierarchy over the triangles of `mesh` (degenerate triangles are skipped).
  // Asserts that the face indices are in range (the door check guarantees it).
  explicit RayCaster(const Mesh& mesh);
  ~RayCaster();
  RayCaster(RayCaster&&) noexcept;
  RayCaster& operator=(RayCaster&&) noexcept;

  // The nearest intersection of the ray from `originMm` along the unit vector `direction`,
  // nullopt when the ray misses.
  std::optional<RayHit> firstHit(const Eigen::Vector3d& originMm,
                                 const Eigen::Vector3d& direction) const;

  // firstHit for every row of `directions` (unit vectors) from the common `originMm`, in
  // parallel; element i answers row i.
  std::vector<std::optional<RayHit>> firstHits(const Eigen::Vector3d& originMm,
                                               const Vertices& directions) const;

  // Unit outward normal of `face` (from the winding of the mesh's triangle).
  Eigen::Vector3d faceNormal(int face) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace exofit::mannequin
