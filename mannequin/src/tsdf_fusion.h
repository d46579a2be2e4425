// SPDX-License-Identifier: GPL-3.0-or-later
// Volumetric fusion of range images into a truncated signed distance field (Curless & Levoy
// 1996; Newcombe et al., KinectFusion, 2011) on a sparse OpenVDB grid, and extraction of its zero
// level set only where the range images observed every corner of a cell. Lengths in mm.
#pragma once

#include <memory>
#include <vector>

#include "exofit/core/mesh.h"

namespace exofit::mannequin::detail {

// One range image: a pinhole camera and the depth it measured through each pixel.
struct RangeImage {
  Eigen::Vector3d centreMm = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns: image right, image up, forward
  int width = 0;
  int height = 0;
  double pitch = 0.0;          // pixel pitch on the image plane at unit focal distance
  double x0 = 0.0;             // image-plane coordinate of column 0
  double y0 = 0.0;             // image-plane coordinate of row 0
  std::vector<float> rangeMm;  // width·height distances along the pixel rays; NaN: no return
  std::vector<float> weight;   // width·height fusion weights (cosine of incidence)

  // Unit direction of the ray through pixel (column i, row j).
  Eigen::Vector3d rayDirection(int i, int j) const {
    return (axes.col(2) + (x0 + i * pitch) * axes.col(0) + (y0 + j * pitch) * axes.col(1))
        .normalized();
  }
};

// The fused field. Integrate range images one after the other, then extract.
class TsdfFusion {
 public:
  // A grid of `voxelMm` voxels; signed distances are truncated to ±`truncationMm`.
  TsdfFusion(double voxelMm, double truncationMm);
  ~TsdfFusion();
  TsdfFusion(const TsdfFusion&) = delete;
  TsdfFusion& operator=(const TsdfFusion&) = delete;

  // Adds one range image: every voxel within the truncation band of its samples takes the
  // weighted running mean of its projective signed distance (positive in front of the surface).
  void integrate(const RangeImage& image);

  // Voxels updated so far.
  long long voxelCount() const;

  // The zero level set as triangles, outward-facing, restricted to cells whose eight corners
  // all carry weight ≥ `minWeight` (what the scanner never observed stays a hole).
  Mesh extractObservedSurface(double minWeight) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace exofit::mannequin::detail
