// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/fit_check.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace exofit::cadgen {

namespace {

struct FaceGap {
  double area = 0.0;
  double gap = 0.0;  // signed skin distance of the centroid
  double target = 0.0;
  bool inner = false;
};

std::vector<FaceGap> classify(const Mesh& part, const SkinSurface& skin, const GapTarget& target,
                              double thickness, const FitOptions& o,
                              const SkinDistanceField* known) {
  std::vector<FaceGap> out(static_cast<std::size_t>(part.faceCount()));
  tbb::parallel_for(std::size_t(0), out.size(), [&](std::size_t f) {
    const Eigen::Index i = static_cast<Eigen::Index>(f);
    const Eigen::Vector3d a = part.vertices.row(part.faces(i, 0));
    const Eigen::Vector3d b = part.vertices.row(part.faces(i, 1));
    const Eigen::Vector3d c = part.vertices.row(part.faces(i, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    FaceGap& g = out[f];
    g.area = 0.5 * n.norm();
    if (g.area <= 0.0) return;
    const Eigen::Vector3d centroid = (a + b + c) / 3.0;
    g.target = target(centroid);
    // A NaN target: the face belongs to no skin-fitted surface (a boss, a ring bore, a cut).
    if (!std::isfinite(g.target)) return;
    // A face farther from the skin than an inner one can be (the outer surface) needs no exact
    // query to say so: 0.9 of a re-run's 12 CPU-s went to these queries.
    if (known)
      if (const std::optional<double> below = known->knownLowerBoundMm(centroid);
          below && *below >= g.target + 0.5 * thickness) {
        g.gap = *below;
        return;
      }
    const auto [gap, q] = skin.signedDistanceAndClosestMm(centroid);
    const Eigen::Vector3d toward = q - centroid;
    g.gap = gap;
    const double len = toward.norm();
    const bool facing = len > 1e-9 && n.normalized().dot(toward / len) >= o.facingCos;
    g.inner = facing && g.gap < g.target + 0.5 * thickness;
  });
  return out;
}

// Area-weighted quantile of (value, weight) pairs sorted by value.
double quantile(const std::vector<std::pair<double, double>>& sorted, double total, double q) {
  double acc = 0.0;
  for (const auto& [value, weight] : sorted) {
    acc += weight;
    if (acc >= q * total) return value;
  }
  return sorted.empty() ? 0.0 : sorted.back().first;
}

}  // namespace

FitStatistics measureFit(const Mesh& part, const SkinSurface& skin, const GapTarget& target,
                         double thicknessMm, const FitOptions& o, const SkinDistanceField* known) {
  FitStatistics s;
  s.toleranceMm = o.toleranceMm;
  s.requiredFraction = o.requiredFraction;
  const std::vector<FaceGap> faces = classify(part, skin, target, thicknessMm, o, known);
  std::vector<std::pair<double, double>> gaps;  // (gap, area)
  double sum = 0.0, within = 0.0, targetSum = 0.0;
  for (const FaceGap& g : faces) {
    if (!g.inner) continue;
    gaps.emplace_back(g.gap, g.area);
    s.innerAreaMm2 += g.area;
    sum += g.gap * g.area;
    targetSum += g.target * g.area;
    if (std::abs(g.gap - g.target) <= o.toleranceMm) within += g.area;
  }
  if (s.innerAreaMm2 <= 0.0) return s;
  std::sort(gaps.begin(), gaps.end());
  s.targetGapMm = targetSum / s.innerAreaMm2;
  s.meanMm = sum / s.innerAreaMm2;
  s.p5Mm = quantile(gaps, s.innerAreaMm2, 0.05);
  s.p95Mm = quantile(gaps, s.innerAreaMm2, 0.95);
  s.minMm = gaps.front().first;
  s.maxMm = gaps.back().first;
  s.fractionWithinTolerance = within / s.innerAreaMm2;
  s.passed = s.fractionWithinTolerance >= o.requiredFraction;
  return s;
}

Mesh gapMap(const Mesh& part, const SkinSurface& skin, const GapTarget& target, double thicknessMm,
            const FitOptions& o, const SkinDistanceField* known) {
  const std::vector<FaceGap> faces = classify(part, skin, target, thicknessMm, o, known);
  std::vector<double> deviation(static_cast<std::size_t>(part.vertexCount()), 0.0);
  std::vector<double> weight(deviation.size(), 0.0);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (!faces[f].inner) continue;
    for (int k = 0; k < 3; ++k) {
      const std::size_t v = std::size_t(part.faces(Eigen::Index(f), k));
      deviation[v] += faces[f].area * (faces[f].gap - faces[f].target);
      weight[v] += faces[f].area;
    }
  }
  Mesh out = part;
  out.colors.resize(part.vertexCount(), 3);
  for (std::size_t v = 0; v < deviation.size(); ++v) {
    Eigen::Matrix<unsigned char, 1, 3> rgb(170, 170, 170);
    if (weight[v] > 0.0) {
      // −tolerance → blue, 0 → green, +tolerance → red, saturated beyond.
      const double t = std::clamp(deviation[v] / weight[v] / o.toleranceMm, -1.0, 1.0);
      const double red = std::max(0.0, t), blue = std::max(0.0, -t);
      rgb << static_cast<unsigned char>(255 * red),
          static_cast<unsigned char>(255 * (1.0 - std::abs(t))),
          static_cast<unsigned char>(255 * blue);
    }
    out.colors.row(Eigen::Index(v)) = rgb;
  }
  return out;
}

}  // namespace exofit::cadgen
