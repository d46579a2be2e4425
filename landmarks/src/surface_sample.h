// SPDX-License-Identifier: GPL-3.0-or-later
// Internal: an even sample of a mesh surface and a nearest-neighbour index over it.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "exofit/core/mesh.h"

namespace exofit::landmarks::detail {

// Points spread evenly over the surface (one per occupied voxel of size spacingMm), each with
// the area it stands for and an (unoriented) unit normal.
struct SurfaceSample {
  Vertices points;           // #S×3, mm
  Vertices normals;          // #S×3, unit; sign follows the face winding
  std::vector<double> area;  // mm² each point stands for
  double spacingMm = 0.0;

  Eigen::Index size() const { return points.rows(); }
};

// Samples every triangle at about spacingMm (large triangles are subdivided) and merges the
// samples voxel by voxel.
SurfaceSample sampleSurface(const Mesh& mesh, double spacingMm);

// Nearest-neighbour queries over a fixed point set (a uniform grid for queries near the points,
// a k-d tree for the rest; PCL inside).
class PointIndex {
 public:
  explicit PointIndex(const Vertices& points);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  // Index of the nearest point and its squared distance (mm²); -1 when the set is empty.
  std::pair<int, double> nearest(const Eigen::Vector3d& query) const;
  // The same when the nearest point is certain from the index's grid alone (a query near the
  // points; much faster than the tree); nullopt means the nearest point is at least
  // certainRadiusMm() away (or the set has fewer than two points).
  std::optional<std::pair<int, double>> nearestIfNear(const Eigen::Vector3d& query) const;
  double certainRadiusMm() const;
  // Indices of the points within radiusMm of query.
  std::vector<int> within(const Eigen::Vector3d& query, double radiusMm) const;
  // The k nearest indices.
  std::vector<int> knn(const Eigen::Vector3d& query, int k) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace exofit::landmarks::detail
