// SPDX-License-Identifier: GPL-3.0-or-later
// Signed distance bounds of simple solids and the operators that combine them: negative inside,
// positive outside, in mm, and never steeper than 1 (so a value bounds the distance to the
// surface, which the mesher's sparse evaluation relies on). Eigen only; every part of exofit is
// built from these and the skin's signed distance.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

namespace exofit::cadgen {

// A solid as a signed distance bound, evaluated at a point in mm. Must be thread-safe.
using DistanceFunction = std::function<double(const Eigen::Vector3d& pointMm)>;

// Ball of `radiusMm` around `centreMm`.
inline double sphereDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& centreMm,
                             double radiusMm) {
  return (p - centreMm).norm() - radiusMm;
}

// Box with half extents `halfMm` along the columns of `axes` (orthonormal), centred at
// `centreMm`. Exact Euclidean distance.
inline double boxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& centreMm,
                          const Eigen::Matrix3d& axes, const Eigen::Vector3d& halfMm) {
  const Eigen::Vector3d q = (axes.transpose() * (p - centreMm)).cwiseAbs() - halfMm;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Exact distance from a 2-D box combination: `radial` and `axial` are the signed distances to
// two perpendicular bounding slabs (cylinder side and caps).
inline double combine2d(double a, double b) {
  const double ma = std::max(a, 0.0), mb = std::max(b, 0.0);
  return std::sqrt(ma * ma + mb * mb) + std::min(std::max(a, b), 0.0);
}

// Cylinder of `radiusMm` around the line through `axisPointMm` along unit `direction`, between
// the axial coordinates `fromMm` and `toMm` (measured from axisPointMm along direction).
inline double cappedCylinderDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& axisPointMm,
                                     const Eigen::Vector3d& direction, double radiusMm,
                                     double fromMm, double toMm) {
  const Eigen::Vector3d v = p - axisPointMm;
  const double z = v.dot(direction);
  const double rho = (v - z * direction).norm();
  const double mid = 0.5 * (fromMm + toMm), half = 0.5 * (toMm - fromMm);
  return combine2d(rho - radiusMm, std::abs(z - mid) - half);
}

// Half-space {x : normal·(x − pointMm) ≤ 0}, unit normal.
inline double halfSpaceDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& pointMm,
                                const Eigen::Vector3d& normal) {
  return normal.dot(p - pointMm);
}

// Slab of thickness `thicknessMm` whose inner face lies at `innerMm` of the field `d`
// (e.g. the skin distance): {innerMm ≤ d ≤ innerMm + thicknessMm}.
inline double layerDistance(double d, double innerMm, double thicknessMm) {
  return std::abs(d - (innerMm + 0.5 * thicknessMm)) - 0.5 * thicknessMm;
}

// Union, intersection, difference (exact where the operands are exact away from their seams).
inline double unite(double a, double b) { return std::min(a, b); }
inline double intersect(double a, double b) { return std::max(a, b); }
inline double subtract(double a, double b) { return std::max(a, -b); }

// Intersection whose convex edges are rounded with radius `r` (mm): the edge becomes a circular
// arc tangent to both faces where they meet at right angles.
inline double intersectRound(double a, double b, double r) {
  if (r <= 0.0) return std::max(a, b);
  const double ua = std::max(r + a, 0.0), ub = std::max(r + b, 0.0);
  return std::min(-r, std::max(a, b)) + std::sqrt(ua * ua + ub * ub);
}

// Union whose concave edges get a fillet of radius `r` (mm).
inline double uniteRound(double a, double b, double r) {
  if (r <= 0.0) return std::min(a, b);
  const double ua = std::max(r - a, 0.0), ub = std::max(r - b, 0.0);
  return std::max(r, std::min(a, b)) - std::sqrt(ua * ua + ub * ub);
}

// Difference with the edges of the cut rounded by `r` (mm).
inline double subtractRound(double a, double b, double r) { return intersectRound(a, -b, r); }

// Solid cone with apex `apexMm`, unit axis `axis` and half-angle `halfAngleRad` (< π/2).
inline double coneDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& apexMm,
                           const Eigen::Vector3d& axis, double halfAngleRad) {
  const Eigen::Vector3d v = p - apexMm;
  const double rho = v.norm();
  if (rho < 1e-12) return 0.0;
  const double angle = std::acos(std::clamp(v.dot(axis) / rho, -1.0, 1.0));
  const double over = angle - halfAngleRad;
  return over >= 0.5 * std::numbers::pi ? rho : rho * std::sin(over);
}

// Spherical shell around `centreMm` between radii innerMm and innerMm + thicknessMm.
inline double sphericalShellDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& centreMm,
                                     double innerMm, double thicknessMm) {
  return layerDistance((p - centreMm).norm(), innerMm, thicknessMm);
}

}  // namespace exofit::cadgen
