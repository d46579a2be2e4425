// SPDX-License-Identifier: GPL-3.0-or-later
// Least-squares cylinder through mesh vertices near a nominal bore, for coaxiality tests.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "exofit/core/mesh.h"

namespace exofit::test {

struct CylinderFit {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // on the fitted axis, nearest the seed point
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
  double radiusMm = 0.0;
  int samples = 0;
  double rmsMm = 0.0;
};

// The start of the axial window of length `depth` that holds the most vertices within `band`
// of `radius` about the axis through `seed` (where a bore of that depth lies).
inline double densestAxialWindow(const Mesh& mesh, const Eigen::Vector3d& seed,
                                 const Eigen::Vector3d& axis, double radius, double band,
                                 double depth) {
  std::vector<double> zs;
  for (Eigen::Index i = 0; i < mesh.vertexCount(); ++i) {
    const Eigen::Vector3d v = Eigen::Vector3d(mesh.vertices.row(i)) - seed;
    const double z = v.dot(axis);
    if (std::abs((v - z * axis).norm() - radius) < band) zs.push_back(z);
  }
  std::sort(zs.begin(), zs.end());
  double bestStart = zs.empty() ? 0.0 : zs.front();
  std::size_t best = 0;
  for (std::size_t a = 0, b = 0; a < zs.size(); ++a) {
    while (b < zs.size() && zs[b] <= zs[a] + depth) ++b;
    if (b - a > best) best = b - a, bestStart = zs[a];
  }
  return bestStart;
}

// Fits a cylinder to the vertices of `mesh` within `band` mm of the nominal cylinder (axis
// through `seed` along unit `axis`, `radius`) and between axial coordinates z0 and z1 (from
// seed). Gauss–Newton on the axis offset (2), tilt (2) and radius.
inline CylinderFit fitBore(const Mesh& mesh, const Eigen::Vector3d& seed,
                           const Eigen::Vector3d& axis, double radius, double z0, double z1,
                           double band = 0.3) {
  std::vector<Eigen::Vector3d> pts;
  for (Eigen::Index i = 0; i < mesh.vertexCount(); ++i) {
    const Eigen::Vector3d v = Eigen::Vector3d(mesh.vertices.row(i)) - seed;
    const double z = v.dot(axis);
    const double rho = (v - z * axis).norm();
    if (z > z0 && z < z1 && std::abs(rho - radius) < band) pts.push_back(v);
  }
  const Eigen::Vector3d u = axis.unitOrthogonal(), w = axis.cross(u);
  Eigen::Matrix<double, 5, 1> x;  // offset along u, w; tilt along u, w; radius
  x << 0, 0, 0, 0, radius;
  auto residuals = [&](const Eigen::Matrix<double, 5, 1>& p) {
    const Eigen::Vector3d c = p(0) * u + p(1) * w;
    const Eigen::Vector3d d = (axis + p(2) * u + p(3) * w).normalized();
    Eigen::VectorXd r(static_cast<Eigen::Index>(pts.size()));
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const Eigen::Vector3d q = pts[k] - c;
      r(static_cast<Eigen::Index>(k)) = (q - q.dot(d) * d).norm() - p(4);
    }
    return r;
  };
  for (int it = 0; it < 20 && pts.size() >= 5; ++it) {
    const Eigen::VectorXd r0 = residuals(x);
    Eigen::MatrixXd J(r0.size(), 5);
    for (int k = 0; k < 5; ++k) {
      Eigen::Matrix<double, 5, 1> xp = x;
      xp(k) += 1e-6;
      J.col(k) = (residuals(xp) - r0) / 1e-6;
    }
    const Eigen::Matrix<double, 5, 1> step = J.colPivHouseholderQr().solve(-r0);
    x += step;
    if (step.norm() < 1e-10) break;
  }
  CylinderFit f;
  f.direction = (axis + x(2) * u + x(3) * w).normalized();
  f.point = seed + x(0) * u + x(1) * w;
  f.radiusMm = x(4);
  f.samples = static_cast<int>(pts.size());
  const Eigen::VectorXd r = residuals(x);
  f.rmsMm = r.size() ? std::sqrt(r.squaredNorm() / double(r.size())) : 0.0;
  return f;
}

// Distance between the fitted axis and the line through `seed` along `axis`, at the seed.
inline double axisOffsetMm(const CylinderFit& f, const Eigen::Vector3d& seed,
                           const Eigen::Vector3d& axis) {
  const Eigen::Vector3d v = f.point - seed;
  (void)axis;
  return (v - v.dot(f.direction) * f.direction).norm();
}

inline double axisAngleDeg(const CylinderFit& f, const Eigen::Vector3d& axis) {
  return std::acos(std::min(1.0, std::abs(f.direction.dot(axis)))) * 180.0 / std::numbers::pi;
}

}  // namespace exofit::test
