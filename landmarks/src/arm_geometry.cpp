// SPDX-License-Identifier: GPL-3.0-or-later
#include "arm_geometry.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace exofit::landmarks::detail {

namespace {

// Algebraic circle fit [Kåsa 1976]: robust on partial arcs (scan holes), closed form.
bool fitCircle(const std::vector<Eigen::Vector2d>& pts, Eigen::Vector2d& centre, double& radius) {
  if (pts.size() < 8) return false;
  Eigen::MatrixXd a(static_cast<Eigen::Index>(pts.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    a(r, 0) = pts[i].x();
    a(r, 1) = pts[i].y();
    a(r, 2) = 1.0;
    b(r) = -(pts[i].squaredNorm());
  }
  const Eigen::Vector3d x = a.colPivHouseholderQr().solve(b);
  centre = Eigen::Vector2d(-x(0) / 2.0, -x(1) / 2.0);
  const double r2 = centre.squaredNorm() - x(2);
  if (!(r2 > 0.0)) return false;
  radius = std::sqrt(r2);
  return true;
}

}  // namespace

LimbAxis fitLimbAxis(const Vertices& points, const std::vector<int>& members,
                     const Eigen::Vector3d& from, const Eigen::Vector3d& to, double lo, double hi) {
  LimbAxis axis;
  axis.direction = (to - from).normalized();
  axis.point = 0.5 * (from + to);
  const double length = (to - from).norm();
  Eigen::Vector3d origin = from;
  for (int iter = 0; iter < 3; ++iter) {
    const Eigen::Vector3d d = axis.direction;
    const Eigen::Vector3d e1 = d.unitOrthogonal(), e2 = d.cross(e1);
    std::vector<Eigen::Vector3d> centres;
    std::vector<double> radii;
    for (double t = lo * length; t <= hi * length; t += 8.0) {
      const Eigen::Vector3d c = origin + t * d;
      std::vector<Eigen::Vector2d> ring;
      for (int i : members) {
        const Eigen::Vector3d p = points.row(i).transpose() - c;
        if (std::abs(p.dot(d)) > 5.0) continue;
        const Eigen::Vector2d q(p.dot(e1), p.dot(e2));
        if (q.norm() > 100.0) continue;
        ring.push_back(q);
      }
      Eigen::Vector2d centre;
      double radius = 0.0;
      if (!fitCircle(ring, centre, radius) || radius < 12.0 || radius > 95.0 ||
          centre.norm() > 40.0)
        continue;
      centres.push_back(c + centre.x() * e1 + centre.y() * e2);
      radii.push_back(radius);
    }
    if (centres.size() < 4) break;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& c : centres) mean += c;
    mean /= static_cast<double>(centres.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& c : centres) cov += (c - mean) * (c - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Eigen::Vector3d nd = eig.eigenvectors().col(2);
    if (nd.dot(to - from) < 0) nd = -nd;
    axis.point = mean;
    axis.direction = nd;
    axis.sections = static_cast<int>(centres.size());
    double rms = 0.0;
    for (const auto& c : centres) {
      const Eigen::Vector3d v = c - mean;
      rms += (v - v.dot(nd) * nd).squaredNorm();
    }
    axis.rmsMm = std::sqrt(rms / centres.size());
    std::nth_element(radii.begin(), radii.begin() + static_cast<long>(radii.size() / 2),
                     radii.end());
    axis.radiusMm = radii[radii.size() / 2];
    // Next pass: sections perpendicular to the new axis, starting where `from` projects.
    origin = mean + (from - mean).dot(nd) * nd;
  }
  return axis;
}

std::pair<Eigen::Vector3d, double> closestApproach(const Eigen::Vector3d& p1,
                                                   const Eigen::Vector3d& d1,
                                                   const Eigen::Vector3d& p2,
                                                   const Eigen::Vector3d& d2) {
  const Eigen::Vector3d w = p1 - p2;
  const double b = d1.dot(d2), d = d1.dot(w), e = d2.dot(w);
  const double den = 1.0 - b * b;
  if (den < 1e-9) return {0.5 * (p1 + p2), (w - w.dot(d1) * d1).norm()};
  const double s = (b * e - d) / den, t = (e - b * d) / den;
  const Eigen::Vector3d a = p1 + s * d1, c = p2 + t * d2;
  return {0.5 * (a + c), (a - c).norm()};
}

Mesh subMesh(const Mesh& mesh, const std::function<bool(const Eigen::Vector3d&)>& keep) {
  std::vector<int> faces;
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    const Eigen::Vector3d c =
        (mesh.vertices.row(mesh.faces(f, 0)) + mesh.vertices.row(mesh.faces(f, 1)) +
         mesh.vertices.row(mesh.faces(f, 2)))
            .transpose() /
        3.0;
    if (keep(c)) faces.push_back(static_cast<int>(f));
  }
  std::vector<int> remap(static_cast<std::size_t>(mesh.vertexCount()), -1);
  Mesh out;
  out.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  int next = 0;
  for (std::size_t i = 0; i < faces.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      int& r = remap[static_cast<std::size_t>(mesh.faces(faces[i], k))];
      if (r < 0) r = next++;
      out.faces(static_cast<Eigen::Index>(i), k) = r;
    }
  out.vertices.resize(next, 3);
  for (Eigen::Index v = 0; v < mesh.vertexCount(); ++v)
    if (remap[static_cast<std::size_t>(v)] >= 0)
      out.vertices.row(remap[static_cast<std::size_t>(v)]) = mesh.vertices.row(v);
  return out;
}

}  // namespace exofit::landmarks::detail
