// SPDX-License-Identifier: GPL-3.0-or-later
#include "mannequin_measure.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace exofit::mannequin::detail {

LocalField::LocalField(const ImplicitBody& body, const Vec3& centre, double radiusMm, double bandMm)
    : body_(&body), centre_(centre), radius_(radiusMm), band_(bandMm) {
  std::vector<int> all(body.nodes().size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  body.relevantNodes(centre, radiusMm, bandMm, all, nodes_);
}

double LocalField::operator()(const Vec3& p) const {
  if ((p - centre_).squaredNorm() > radius_ * radius_) return body_->evaluate(p);
  return std::clamp(body_->evaluate(p, nodes_), -band_, band_);
}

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
      while (hi - lo > 1e-6) {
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

LineMinimum minimumAlongY(const Field& f, double x, double z, double yMin, double yMax,
                          double stopBelow) {
  LineMinimum best{f(Vec3(x, yMin, z)), yMin};
  const auto at = [&](double y) { return f(Vec3(x, y, z)); };
  // Golden-section minimisation of f on [lo, hi] (f is smooth: one minimum per short bracket).
  const auto refine = [&](double lo, double hi) {
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double a = hi - g * (hi - lo), b = lo + g * (hi - lo), fa = at(a), fb = at(b);
    for (int i = 0; i < 40 && hi - lo > 1e-7; ++i) {
      if (fa < fb) {
        hi = b, b = a, fb = fa, a = hi - g * (hi - lo), fa = at(a);
      } else {
        lo = a, a = b, fa = fb, b = lo + g * (hi - lo), fb = at(b);
      }
    }
    const double y = 0.5 * (lo + hi), v = at(y);
    if (v < best.value) best = {v, y};
  };
  // March with safe steps; where the field dips to a local minimum near the skin (it may dip
  // below zero between samples) find that minimum exactly.
  double y = yMin, v = best.value, yPrev = y, vPrev = INFINITY, vPrev2 = INFINITY;
  while (y <= yMax && best.value >= stopBelow) {
    if (v < best.value) best = {v, y};
    if (v < 0.0) break;
    if (vPrev < 2.0 && vPrev <= vPrev2 && vPrev <= v)
      refine(std::max(yMin, yPrev - 1.0), std::min(yMax, yPrev + 1.0));
    vPrev2 = vPrev;
    vPrev = v;
    yPrev = y;
    y += std::max(v / kLipschitzBound, 0.5);
    v = at(y);
  }
  return best;
}

bool silhouetteCovers(const Field& f, double x, double z, double yMin, double yMax) {
  return minimumAlongY(f, x, z, yMin, yMax, 0.0).value < 0.0;
}

double closestAlongY(const Field& f, double x, double z, double yMin, double yMax) {
  return minimumAlongY(f, x, z, yMin, yMax, -1e300).y;
}

}  // namespace exofit::mannequin::detail
