// SPDX-License-Identifier: GPL-3.0-or-later
#include "mannequin_measure.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace exofit::mannequin::detail {

std::optional<double> exitDistance(const Field& f, const Vec3& origin, const Vec3& direction,
                                   double maxMm) {
  double v = f(origin);
  if (!(v < 0.0)) return std::nullopt;
  double t = 0.0;
  // Inside, |f| bounds the distance to the skin up to the Lipschitz factor: steps of |f|/L
  // cannot jump over an exit.
  while (t < maxMm) {
    const double step = std::max(-v / kLipschitzBound, 0.05);
    const double next = t + step;
    const double vn = f(origin + next * direction);
    if (vn >= 0.0) {
      double lo = t, hi = next;
      for (int i = 0; i < 60 && hi - lo > 1e-7; ++i) {
        const double mid = 0.5 * (lo + hi);
        (f(origin + mid * direction) < 0.0 ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    }
    t = next;
    v = vn;
  }
  return std::nullopt;
}

Section traceSection(const Field& f, const Vec3& centre, const Vec3& normal, int rays) {
  const Vec3 n = normal.normalized();
  const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = helper.cross(n).normalized(), e2 = n.cross(e1);
  std::vector<Eigen::Vector2d> pts;
  Section s;
  s.complete = true;
  for (int i = 0; i < rays; ++i) {
    const double a = 2.0 * std::numbers::pi * i / rays;
    const Vec3 d = std::cos(a) * e1 + std::sin(a) * e2;
    const auto r = exitDistance(f, centre, d, 1000.0);
    if (!r) {
      s.complete = false;
      return s;
    }
    s.maxRadiusMm = std::max(s.maxRadiusMm, *r);
    pts.emplace_back(*r * std::cos(a), *r * std::sin(a));
  }
  double area = 0.0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d& p = pts[i];
    const Eigen::Vector2d& q = pts[(i + 1) % pts.size()];
    s.perimeterMm += (q - p).norm();
    const double cross = p.x() * q.y() - q.x() * p.y();
    area += cross;
    c += (p + q) * cross;
  }
  c /= 3.0 * area;
  s.centroid = centre + c.x() * e1 + c.y() * e2;
  return s;
}

bool silhouetteCovers(const Field& f, double x, double z, double yMin, double yMax) {
  double y = yMin;
  while (y <= yMax) {
    const double v = f(Vec3(x, y, z));
    if (v < 0.0) return true;
    y += std::max(v / kLipschitzBound, 0.02);
  }
  return false;
}

double closestAlongY(const Field& f, double x, double z, double yMin, double yMax) {
  double best = yMin, bestValue = f(Vec3(x, yMin, z));
  for (double y = yMin; y <= yMax; y += 0.5) {
    const double v = f(Vec3(x, y, z));
    if (v < bestValue) {
      bestValue = v;
      best = y;
    }
  }
  // Golden-section refinement around the best sample.
  double lo = best - 0.5, hi = best + 0.5;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 50; ++i) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (f(Vec3(x, a, z)) < f(Vec3(x, b, z)))
      hi = b;
    else
      lo = a;
  }
  return 0.5 * (lo + hi);
}

}  // namespace exofit::mannequin::detail
