// SPDX-License-Identifier: GPL-3.0-or-later
// Least-squares cylinder through mesh vertices near a nominal bore, for coaxiality tests.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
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

// Whether the surface at a vertex with unit normal `normal` faces the axis `axis` the way a
// cylinder's wall does: its normal within `tiltDeg` of perpendicular to the axis. The rounded
// mouth of a bore and the corner where its wall meets its floor turn away from that.
inline bool facesLikeAWall(const Eigen::Vector3d& normal, const Eigen::Vector3d& axis,
                           double tiltDeg) {
  return std::abs(normal.dot(axis)) <= std::sin(tiltDeg * std::numbers::pi / 180.0);
}

// The start of the axial window of length `depth` that holds the most vertices within `band`
// of `radius` about the axis through `seed` (where a bore of that depth lies).
inline double densestAxialWindow(const Mesh& mesh, const Eigen::Vector3d& seed,
                                 const Eigen::Vector3d& axis, double radius, double band,
                                 double depth, double tiltDeg = 90.0) {
  const Vertices normals = vertexNormals(mesh);
  std::vector<double> zs;
  for (Eigen::Index i = 0; i < mesh.vertexCount(); ++i) {
    const Eigen::Vector3d v = Eigen::Vector3d(mesh.vertices.row(i)) - seed;
    const double z = v.dot(axis);
    if (std::abs((v - z * axis).norm() - radius) < band &&
        facesLikeAWall(normals.row(i).transpose(), axis, tiltDeg))
      zs.push_back(z);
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
// seed), whose normals lie within `tiltDeg` of perpendicular to the axis (the wall, not the
// rounding of its mouth). Gauss–Newton on the axis offset (2), tilt (2) and radius.
inline CylinderFit fitBore(const Mesh& mesh, const Eigen::Vector3d& seed,
                           const Eigen::Vector3d& axis, double radius, double z0, double z1,
                           double band = 0.3, double tiltDeg = 90.0) {
  const Vertices normals = vertexNormals(mesh);
  std::vector<Eigen::Vector3d> pts;
  for (Eigen::Index i = 0; i < mesh.vertexCount(); ++i) {
    const Eigen::Vector3d v = Eigen::Vector3d(mesh.vertices.row(i)) - seed;
    const double z = v.dot(axis);
    const double rho = (v - z * axis).norm();
    if (z > z0 && z < z1 && std::abs(rho - radius) < band &&
        facesLikeAWall(normals.row(i).transpose(), axis, tiltDeg))
      pts.push_back(v);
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

// The distance from the axis (through `seed` along unit `axis`) to the nearest face of `mesh`
// that a ray from the axis point at axial coordinate z, in direction `radial`, meets within
// `reach` mm; infinity when none (Möller–Trumbore over every face: for tests only).
inline double radiusAlongRay(const Mesh& mesh, const Eigen::Vector3d& seed,
                             const Eigen::Vector3d& axis, double z, const Eigen::Vector3d& radial,
                             double reach) {
  const Eigen::Vector3d o = seed + z * axis;
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(f, 0)).transpose();
    const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(f, 1)).transpose();
    const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(f, 2)).transpose();
    if ((a - o).norm() > reach + 5.0) continue;  // faces are small; cheap rejection
    const Eigen::Vector3d e1 = b - a, e2 = c - a, pv = radial.cross(e2);
    const double det = e1.dot(pv);
    if (std::abs(det) < 1e-12) continue;
    const Eigen::Vector3d tv = o - a;
    const double u = tv.dot(pv) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Eigen::Vector3d qv = tv.cross(e1);
    const double v = radial.dot(qv) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    const double t = e2.dot(qv) / det;
    if (t > 0.0 && t < std::min(best, reach)) best = t;
  }
  return best;
}

// The land of a bore: the longest run of axial stations (every `stepMm` over [z0, z1]) at
// which the mesh lies within `toleranceMm` of the nominal radius all round (24 rays from the
// axis), in mm. This is where a pressed-in bearing's outer ring or a pin bears.
inline double landLengthMm(const Mesh& mesh, const Eigen::Vector3d& seed,
                           const Eigen::Vector3d& axis, double radius, double z0, double z1,
                           double toleranceMm, double stepMm = 0.1) {
  const Eigen::Vector3d u = axis.unitOrthogonal(), w = axis.cross(u);
  double run = 0.0, longest = 0.0;
  for (double z = z0; z <= z1 + 1e-9; z += stepMm) {
    bool onRadius = true;
    for (int k = 0; k < 24 && onRadius; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / 24.0;
      const Eigen::Vector3d radial = std::cos(phi) * u + std::sin(phi) * w;
      const double rho = radiusAlongRay(mesh, seed, axis, z, radial, radius + 2.0);
      onRadius = std::abs(rho - radius) <= toleranceMm;
    }
    run = onRadius ? run + stepMm : 0.0;
    longest = std::max(longest, run);
  }
  return longest;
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
