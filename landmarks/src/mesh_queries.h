// SPDX-License-Identifier: GPL-3.0-or-later
// Internal: exact queries on a triangle mesh (plane sections, line intersections) and a software
// depth rasteriser used for projections, height maps and the debug renders. Eigen only.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <vector>

#include "exofit/core/mesh.h"

namespace exofit::landmarks::detail {

using Segment3 = std::array<Eigen::Vector3d, 2>;

// Plane sections of a mesh along one direction: faces are bucketed once by their extent along
// `normal`, so each section only visits the faces that can cross it.
class MeshSlicer {
 public:
  MeshSlicer(const Mesh& mesh, const Eigen::Vector3d& normal, double bucketMm = 10.0);
  // The segments where the plane {x : normal·x = offsetMm} cuts the faces.
  std::vector<Segment3> slice(double offsetMm) const;

 private:
  const Mesh& mesh_;
  Eigen::Vector3d normal_;
  double bucketMm_;
  double minOffset_ = 0.0;
  std::vector<std::vector<int>> buckets_;
};

// The segments where an arbitrary plane (point, unit normal) cuts the mesh (visits every face).
std::vector<Segment3> slicePlane(const Mesh& mesh, const Eigen::Vector3d& pointMm,
                                 const Eigen::Vector3d& normal);

// Parameters t (mm along the unit `direction`) of every crossing of the line origin + t·direction
// with the mesh, sorted.
std::vector<double> lineHits(const Mesh& mesh, const Eigen::Vector3d& originMm,
                             const Eigen::Vector3d& direction);

// A regular pixel grid over a 2D view: column = (u − uMin)/pixel, row = (vMax − v)/pixel.
struct Grid2 {
  double uMin = 0.0, vMax = 0.0, pixelMm = 1.0;
  int width = 0, height = 0;

  Eigen::Vector2d toPixel(const Eigen::Vector2d& uv) const {
    return {(uv.x() - uMin) / pixelMm, (vMax - uv.y()) / pixelMm};
  }
  Eigen::Vector2d toMm(double col, double row) const {
    return {uMin + col * pixelMm, vMax - row * pixelMm};
  }
  // A grid covering [lo, hi] with a margin, pixelMm per pixel (at most maxPixels per side).
  static Grid2 covering(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double pixelMm,
                        double marginMm, int maxPixels = 4096);
};

// A view: u, v span the image, depth points toward the viewer (all unit, orthogonal).
struct View {
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d depth = Eigen::Vector3d::UnitY();
};

// Per pixel the largest depth (nearest surface) and its face; NaN / -1 where empty.
struct DepthImage {
  Grid2 grid;
  std::vector<float> depth;
  std::vector<int> face;

  bool covered(int col, int row) const {
    return col >= 0 && row >= 0 && col < grid.width && row < grid.height &&
           face[static_cast<std::size_t>(row) * grid.width + col] >= 0;
  }
  float at(int col, int row) const {
    return depth[static_cast<std::size_t>(row) * grid.width + col];
  }
};

// Orthographic depth render of the faces for which keep(face) is true (all when empty).
DepthImage renderDepth(const Mesh& mesh, const View& view, const Grid2& grid,
                       const std::function<bool(int)>& keep = {});

}  // namespace exofit::landmarks::detail
