// SPDX-License-Identifier: GPL-3.0-or-later
// Internal: the 2D image steps (OpenCV inside image_analysis.cpp only): blobs of a plane
// section, the silhouette contour of a projection, smoothing of height maps. Eigen-only types.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "mesh_queries.h"

namespace exofit::landmarks::detail {

using Segment2 = std::array<Eigen::Vector2d, 2>;

// One closed region of a section, filled by its convex hull (scan holes open the rings).
struct Blob {
  double areaMm2 = 0.0;
  Eigen::Vector2d centroidMm = Eigen::Vector2d::Zero();
  Eigen::AlignedBox2d box;
  std::vector<Eigen::Vector2d> hullMm;
};

// Label raster: label[i] is the blob index covering pixel i, or -1.
struct LabelImage {
  Grid2 grid;
  std::vector<int> label;
  int at(const Eigen::Vector2d& uvMm) const;
};

struct SectionBlobs {
  LabelImage labels;
  std::vector<Blob> blobs;
};

// The regions a section's segments enclose: drawn at pixelMm, closed over closeMm (bridging
// holes and noise), each region filled by its convex hull.
SectionBlobs sectionBlobs(const std::vector<Segment2>& segments, double pixelMm, double closeMm);

// Filled silhouette of a projection and its outer contour.
struct Silhouette {
  Grid2 grid;
  std::vector<std::uint8_t> mask;          // 1 inside
  std::vector<Eigen::Vector2d> contourMm;  // outer contour of the largest region, in order
  bool inside(const Eigen::Vector2d& uvMm) const;
};

// The covered pixels of `image`, closed over closeMm, inner holes filled, largest region kept.
Silhouette silhouetteOf(const DepthImage& image, double closeMm);

// Gaussian smoothing of a raster with missing values (NaN): normalised convolution.
std::vector<float> smoothMissing(const std::vector<float>& values, int width, int height,
                                 double sigmaPixels);

}  // namespace exofit::landmarks::detail
