// SPDX-License-Identifier: GPL-3.0-or-later
// The only translation unit of landmarks that includes PCL (its headers are heavy).
#include "surface_sample.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <cmath>
#include <unordered_map>

namespace exofit::landmarks::detail {

namespace {

struct VoxelAccumulator {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double area = 0.0;
};

std::int64_t voxelKey(const Eigen::Vector3d& p, double spacing) {
  const auto q = [&](double v) {
    return static_cast<std::int64_t>(std::floor(v / spacing)) + (1 << 20);
  };
  return (q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z());
}

}  // namespace

SurfaceSample sampleSurface(const Mesh& mesh, double spacingMm) {
  std::unordered_map<std::int64_t, VoxelAccumulator> voxels;
  voxels.reserve(static_cast<std::size_t>(mesh.faceCount()));
  std::vector<std::int64_t> order;  // first-seen order keeps the output deterministic
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(f, 0));
    const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(f, 1));
    const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(f, 2));
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const double area = 0.5 * cross.norm();
    if (!(area > 1e-12)) continue;
    const Eigen::Vector3d n = cross.normalized();
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    // k×k sub-triangles, each sampled at its centroid: samples lie at most ~spacing/2 apart.
    const int k = std::clamp(static_cast<int>(std::ceil(longest / spacingMm)), 1, 64);
    const double subArea = area / (k * k);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k - i; ++j)
        for (int up = 0; up < (j < k - i - 1 ? 2 : 1); ++up) {
          // Barycentric centroid of the sub-triangle (i, j, up).
          const double u = up == 0 ? (i + 1.0 / 3.0) / k : (i + 2.0 / 3.0) / k;
          const double v = up == 0 ? (j + 1.0 / 3.0) / k : (j + 2.0 / 3.0) / k;
          const Eigen::Vector3d p = a + u * (b - a) + v * (c - a);
          const std::int64_t key = voxelKey(p, spacingMm);
          auto [it, inserted] = voxels.try_emplace(key);
          if (inserted) order.push_back(key);
          VoxelAccumulator& acc = it->second;
          acc.position += subArea * p;
          // Normals of one voxel are averaged with a common sign so they do not cancel.
          acc.normal += (acc.normal.dot(n) < 0.0 ? -subArea : subArea) * n;
          acc.area += subArea;
        }
  }
  SurfaceSample s;
  s.spacingMm = spacingMm;
  s.points.resize(static_cast<Eigen::Index>(order.size()), 3);
  s.normals.resize(static_cast<Eigen::Index>(order.size()), 3);
  s.area.resize(order.size());
  Eigen::Index row = 0;
  for (std::int64_t key : order) {
    const VoxelAccumulator& acc = voxels[key];
    s.points.row(row) = acc.position / acc.area;
    const double nn = acc.normal.norm();
    s.normals.row(row) = nn > 0 ? Eigen::Vector3d(acc.normal / nn) : Eigen::Vector3d::UnitZ();
    s.area[static_cast<std::size_t>(row)] = acc.area;
    ++row;
  }
  return s;
}

struct PointIndex::Impl {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
};

PointIndex::PointIndex(const Vertices& points) : impl_(std::make_unique<Impl>()) {
  impl_->cloud->resize(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    (*impl_->cloud)[static_cast<std::size_t>(i)] =
        pcl::PointXYZ(static_cast<float>(points(i, 0)), static_cast<float>(points(i, 1)),
                      static_cast<float>(points(i, 2)));
  if (points.rows() > 0) impl_->tree.setInputCloud(impl_->cloud);
}

PointIndex::~PointIndex() = default;

std::pair<int, double> PointIndex::nearest(const Eigen::Vector3d& q) const {
  if (impl_->cloud->empty()) return {-1, 0.0};
  std::vector<int> idx(1);
  std::vector<float> d2(1);
  const pcl::PointXYZ p(static_cast<float>(q.x()), static_cast<float>(q.y()),
                        static_cast<float>(q.z()));
  if (impl_->tree.nearestKSearch(p, 1, idx, d2) < 1) return {-1, 0.0};
  return {idx[0], static_cast<double>(d2[0])};
}

std::vector<int> PointIndex::within(const Eigen::Vector3d& q, double radiusMm) const {
  std::vector<int> idx;
  std::vector<float> d2;
  if (impl_->cloud->empty()) return idx;
  const pcl::PointXYZ p(static_cast<float>(q.x()), static_cast<float>(q.y()),
                        static_cast<float>(q.z()));
  impl_->tree.radiusSearch(p, radiusMm, idx, d2);
  return idx;
}

std::vector<int> PointIndex::knn(const Eigen::Vector3d& q, int k) const {
  std::vector<int> idx;
  std::vector<float> d2;
  if (impl_->cloud->empty()) return idx;
  const pcl::PointXYZ p(static_cast<float>(q.x()), static_cast<float>(q.y()),
                        static_cast<float>(q.z()));
  impl_->tree.nearestKSearch(p, k, idx, d2);
  return idx;
}

}  // namespace exofit::landmarks::detail
