// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <limits>

#include "exofit/cadgen/skin_surface.h"

namespace exofit::cadgen {

SkinDistanceField::SkinDistanceField(const SkinSurface& skin, const Eigen::AlignedBox3d& boxMm,
                                     double spacingMm, double smoothingMm)
    : skin_(skin), spacing_(spacingMm), smoothing_(smoothingMm) {
  // The lattice is aligned to multiples of the spacing so that fields of neighbouring parts
  // agree node for node.
  // A box too large for the lattice at this spacing gets a coarser one (memory ≤ 256 MB).
  while ((boxMm.sizes() / spacing_).array().ceil().prod() > 64e6) spacing_ *= 1.25;
  spacingMm = spacing_;
  const Eigen::Vector3d lo = (boxMm.min() / spacingMm).array().floor() * spacingMm;
  const Eigen::Vector3d hi = (boxMm.max() / spacingMm).array().ceil() * spacingMm;
  origin_ = lo;
  nx_ = std::llround((hi.x() - lo.x()) / spacingMm) + 1;
  ny_ = std::llround((hi.y() - lo.y()) / spacingMm) + 1;
  nz_ = std::llround((hi.z() - lo.z()) / spacingMm) + 1;
  const long long n = nx_ * ny_ * nz_;
  values_ = std::make_unique<std::atomic<float>[]>(static_cast<std::size_t>(n));
  for (long long i = 0; i < n; ++i)
    values_[std::size_t(i)].store(std::numeric_limits<float>::quiet_NaN(),
                                  std::memory_order_relaxed);
  if (smoothing_ > 0.0) {
    // Half the averaging scale is fine enough for a normal averaged over it, and an eighth of
    // the nodes of a 1 mm lattice for an averaging scale of 4 mm.
    const double coarseSpacing = std::max(spacing_, 0.5 * smoothing_);
    Eigen::AlignedBox3d grown = boxMm;
    grown.min().array() -= smoothing_ + coarseSpacing;
    grown.max().array() += smoothing_ + coarseSpacing;
    coarse_ = std::make_unique<SkinDistanceField>(skin, grown, coarseSpacing, 0.0);
  }
}

SkinDistanceField::~SkinDistanceField() = default;

double SkinDistanceField::node(long long i, long long j, long long k) const {
  std::atomic<float>& slot = values_[std::size_t((i * ny_ + j) * nz_ + k)];
  float v = slot.load(std::memory_order_relaxed);
  if (std::isnan(v)) {
    queries_.fetch_add(1, std::memory_order_relaxed);
    v = float(skin_.signedDistanceMm(origin_ +
                                     spacing_ * Eigen::Vector3d(double(i), double(j), double(k))));
    slot.store(v, std::memory_order_relaxed);
  }
  return v;
}

std::optional<SkinDistanceField::Cell> SkinDistanceField::cellOf(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d u = (p - origin_) / spacing_;
  const long long i = static_cast<long long>(std::floor(u.x()));
  const long long j = static_cast<long long>(std::floor(u.y()));
  const long long k = static_cast<long long>(std::floor(u.z()));
  if (i < 0 || j < 0 || k < 0 || i + 1 >= nx_ || j + 1 >= ny_ || k + 1 >= nz_) return std::nullopt;
  return Cell{i, j, k, u - Eigen::Vector3d(double(i), double(j), double(k))};
}

double SkinDistanceField::signedDistanceMm(const Eigen::Vector3d& p) const {
  const std::optional<Cell> cell = cellOf(p);
  if (!cell) {
    queries_.fetch_add(1, std::memory_order_relaxed);
    return skin_.signedDistanceMm(p);
  }
  const auto [i, j, k, t] = *cell;
  // Trilinear, reading only the nodes of non-zero weight: a point on a node (the corners the
  // mesher classifies its blocks and leaves by, 8 voxels apart) costs one node, not eight.
  double value = 0.0;
  for (int a = 0; a < 2; ++a) {
    const double wa = a ? t[0] : 1.0 - t[0];
    if (wa == 0.0) continue;
    for (int b = 0; b < 2; ++b) {
      const double wb = b ? t[1] : 1.0 - t[1];
      if (wb == 0.0) continue;
      for (int e = 0; e < 2; ++e) {
        const double we = e ? t[2] : 1.0 - t[2];
        if (we == 0.0) continue;
        value += wa * wb * we * node(i + a, j + b, k + e);
      }
    }
  }
  return value;
}

std::pair<double, Eigen::Vector3d> SkinDistanceField::distanceAndGradient(
    const Eigen::Vector3d& p) const {
  const std::optional<Cell> cell = cellOf(p);
  if (!cell) {
    queries_.fetch_add(1, std::memory_order_relaxed);
    const double d = skin_.signedDistanceMm(p);
    const Eigen::Vector3d q = skin_.closestPointMm(p);
    const Eigen::Vector3d g = (p - q).norm() > 1e-12
                                  ? Eigen::Vector3d((p - q).normalized() * (d < 0 ? -1.0 : 1.0))
                                  : Eigen::Vector3d::UnitZ();
    return {d, g};
  }
  const long long i = cell->i, j = cell->j, k = cell->k;
  const double x = cell->t.x(), y = cell->t.y(), z = cell->t.z();
  double c[2][2][2];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int e = 0; e < 2; ++e) c[a][b][e] = node(i + a, j + b, k + e);
  auto lerp = [](double lo, double hi, double t) { return lo + (hi - lo) * t; };
  // Trilinear value and its exact derivative inside the cell.
  const double c00 = lerp(c[0][0][0], c[1][0][0], x), c10 = lerp(c[0][1][0], c[1][1][0], x);
  const double c01 = lerp(c[0][0][1], c[1][0][1], x), c11 = lerp(c[0][1][1], c[1][1][1], x);
  const double c0 = lerp(c00, c10, y), c1 = lerp(c01, c11, y);
  const double value = lerp(c0, c1, z);
  const double dx = lerp(lerp(c[1][0][0] - c[0][0][0], c[1][1][0] - c[0][1][0], y),
                         lerp(c[1][0][1] - c[0][0][1], c[1][1][1] - c[0][1][1], y), z);
  const double dy = lerp(c10 - c00, c11 - c01, z);
  const double dz = c1 - c0;
  return {value, Eigen::Vector3d(dx, dy, dz) / spacing_};
}

Eigen::Vector3d SkinDistanceField::footprintMm(const Eigen::Vector3d& p) const {
  const auto [d, g] = distanceAndGradient(p);
  const double len = g.norm();
  return len > 1e-9 ? Eigen::Vector3d(p - d * g / len) : p;
}

Eigen::Vector3d SkinDistanceField::smoothFootprintMm(const Eigen::Vector3d& p, double d) const {
  if (!coarse_) return footprintMm(p);
  Eigen::Vector3d n;
  for (int k = 0; k < 3; ++k)
    n[k] = coarse_->signedDistanceMm(p + smoothing_ * Eigen::Vector3d::Unit(k)) -
           coarse_->signedDistanceMm(p - smoothing_ * Eigen::Vector3d::Unit(k));
  const double len = n.norm();
  return len > 1e-9 ? Eigen::Vector3d(p - d * n / len) : footprintMm(p);
}

}  // namespace exofit::cadgen
