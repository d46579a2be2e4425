// SPDX-License-Identifier: GPL-3.0-or-later
// The only translation unit of landmarks that includes PCL (its headers are heavy).
#include "surface_sample.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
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

// A uniform grid over the points (cells of about twice their spacing, points sorted by cell)
// answers nearest-point queries near the surface exactly and without a tree walk; a query
// whose nearest point is not certain within two rings of cells (far from every point) goes to
// the k-d tree. Distances are computed in float like FLANN's, so both give the same point.
struct CellGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double cellMm = 0.0;
  std::array<long, 3> dims{0, 0, 0};
  std::vector<int> cellStart;             // per cell, into `order`; one more at the end
  std::vector<int> order;                 // point indices sorted by cell
  std::vector<std::array<float, 3>> xyz;  // the points as the tree holds them, in `order`
};

struct PointIndex::Impl {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  CellGrid grid;
};

namespace {

constexpr int kMaxRing = 4;             // rings of cells searched before the tree is asked
constexpr long kMaxCells = 16'000'000;  // the grid's cell count is kept below this

// Cell size from the points' own spacing: the median distance to the nearest other point of a
// few hundred of them, doubled (so that a cell holds a few points of a surface sample).
CellGrid buildGrid(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                   const pcl::KdTreeFLANN<pcl::PointXYZ>& tree, const Vertices& points) {
  CellGrid g;
  const Eigen::Index n = points.rows();
  if (n < 2) return g;
  std::vector<float> spacing;
  std::vector<int> idx(2);
  std::vector<float> d2(2);
  const Eigen::Index step = std::max<Eigen::Index>(1, n / 400);
  for (Eigen::Index i = 0; i < n; i += step)
    if (tree.nearestKSearch(cloud[static_cast<std::size_t>(i)], 2, idx, d2) == 2 && d2[1] > 0)
      spacing.push_back(std::sqrt(d2[1]));
  if (spacing.empty()) return g;
  std::nth_element(spacing.begin(), spacing.begin() + static_cast<long>(spacing.size() / 2),
                   spacing.end());
  const Eigen::Vector3d lo = points.colwise().minCoeff().transpose();
  const Eigen::Vector3d hi = points.colwise().maxCoeff().transpose();
  double cell = 2.0 * spacing[spacing.size() / 2];
  const auto cellsFor = [&](double c) {
    long total = 1;
    for (int k = 0; k < 3; ++k) total *= static_cast<long>((hi[k] - lo[k]) / c) + 1;
    return total;
  };
  while (cellsFor(cell) > kMaxCells) cell *= 1.5;
  g.origin = lo;
  g.cellMm = cell;
  for (int k = 0; k < 3; ++k)
    g.dims[static_cast<std::size_t>(k)] = static_cast<long>((hi[k] - lo[k]) / cell) + 1;
  const auto cellOf = [&](Eigen::Index i) {
    long c[3];
    for (int k = 0; k < 3; ++k)
      c[k] = std::clamp(static_cast<long>((points(i, k) - lo[k]) / cell), 0L,
                        g.dims[static_cast<std::size_t>(k)] - 1);
    return (c[2] * g.dims[1] + c[1]) * g.dims[0] + c[0];
  };
  const long cells = g.dims[0] * g.dims[1] * g.dims[2];
  g.cellStart.assign(static_cast<std::size_t>(cells) + 1, 0);
  for (Eigen::Index i = 0; i < n; ++i) ++g.cellStart[static_cast<std::size_t>(cellOf(i)) + 1];
  for (long c = 0; c < cells; ++c)
    g.cellStart[static_cast<std::size_t>(c) + 1] += g.cellStart[static_cast<std::size_t>(c)];
  std::vector<int> fill(g.cellStart.begin(), g.cellStart.end() - 1);
  g.order.resize(static_cast<std::size_t>(n));
  g.xyz.resize(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const int slot = fill[static_cast<std::size_t>(cellOf(i))]++;
    g.order[static_cast<std::size_t>(slot)] = static_cast<int>(i);
    const pcl::PointXYZ& p = cloud[static_cast<std::size_t>(i)];
    g.xyz[static_cast<std::size_t>(slot)] = {p.x, p.y, p.z};
  }
  return g;
}

// The nearest point within kMaxRing rings of q's cell when it is certain to be the nearest of
// all (nothing outside the searched block can be nearer); nullopt otherwise.
std::optional<std::pair<int, float>> gridNearest(const CellGrid& g, const pcl::PointXYZ& q) {
  if (g.cellMm <= 0.0) return std::nullopt;
  const double qd[3] = {q.x, q.y, q.z};
  long c[3];
  for (int k = 0; k < 3; ++k) {
    const double u = (qd[k] - g.origin[k]) / g.cellMm;
    if (!(std::abs(u) < 1e9)) return std::nullopt;
    c[k] = static_cast<long>(std::floor(u));
  }
  int best = -1;
  float bestD2 = std::numeric_limits<float>::infinity();
  for (int r = 0; r <= kMaxRing; ++r) {
    // Visit the cells of ring r (the shell of the block of side 2r + 1 round q's cell).
    for (long z = c[2] - r; z <= c[2] + r; ++z) {
      if (z < 0 || z >= g.dims[2]) continue;
      for (long y = c[1] - r; y <= c[1] + r; ++y) {
        if (y < 0 || y >= g.dims[1]) continue;
        const bool shellZY = std::abs(z - c[2]) == r || std::abs(y - c[1]) == r;
        for (long x = c[0] - r; x <= c[0] + r; x += (shellZY || r == 0) ? 1 : 2 * r) {
          if (x < 0 || x >= g.dims[0]) continue;
          const long cell = (z * g.dims[1] + y) * g.dims[0] + x;
          const int end = g.cellStart[static_cast<std::size_t>(cell) + 1];
          for (int s = g.cellStart[static_cast<std::size_t>(cell)]; s < end; ++s) {
            const auto& p = g.xyz[static_cast<std::size_t>(s)];
            // FLANN's L2_Simple: the float sum of the squared float differences, in this order.
            float d2 = 0.0f;
            const float dx = p[0] - q.x, dy = p[1] - q.y, dz = p[2] - q.z;
            d2 += dx * dx;
            d2 += dy * dy;
            d2 += dz * dz;
            if (d2 < bestD2) {
              bestD2 = d2;
              best = g.order[static_cast<std::size_t>(s)];
            }
          }
        }
      }
    }
    // Every point outside the block is at least this far from q.
    double bound = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const double low = g.origin[k] + static_cast<double>(c[k] - r) * g.cellMm;
      const double high = g.origin[k] + static_cast<double>(c[k] + r + 1) * g.cellMm;
      bound = std::min({bound, qd[k] - low, high - qd[k]});
    }
    if (best >= 0 && static_cast<double>(bestD2) < bound * bound) return std::pair{best, bestD2};
  }
  return std::nullopt;
}

}  // namespace

PointIndex::PointIndex(const Vertices& points) : impl_(std::make_unique<Impl>()) {
  impl_->cloud->resize(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    (*impl_->cloud)[static_cast<std::size_t>(i)] =
        pcl::PointXYZ(static_cast<float>(points(i, 0)), static_cast<float>(points(i, 1)),
                      static_cast<float>(points(i, 2)));
  if (points.rows() > 0) {
    impl_->tree.setInputCloud(impl_->cloud);
    impl_->grid = buildGrid(*impl_->cloud, impl_->tree, points);
  }
}

PointIndex::~PointIndex() = default;

double PointIndex::certainRadiusMm() const { return kMaxRing * impl_->grid.cellMm; }

std::optional<std::pair<int, double>> PointIndex::nearestIfNear(const Eigen::Vector3d& q) const {
  const pcl::PointXYZ p(static_cast<float>(q.x()), static_cast<float>(q.y()),
                        static_cast<float>(q.z()));
  if (const auto hit = gridNearest(impl_->grid, p))
    return std::pair{hit->first, static_cast<double>(hit->second)};
  return std::nullopt;
}

std::pair<int, double> PointIndex::nearest(const Eigen::Vector3d& q) const {
  if (impl_->cloud->empty()) return {-1, 0.0};
  if (const auto hit = nearestIfNear(q)) return *hit;
  const pcl::PointXYZ p(static_cast<float>(q.x()), static_cast<float>(q.y()),
                        static_cast<float>(q.z()));
  // Called from several threads: the result buffers are the thread's own.
  thread_local std::vector<int> idx(1);
  thread_local std::vector<float> d2(1);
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
