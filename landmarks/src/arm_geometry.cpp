// SPDX-License-Identifier: GPL-3.0-or-later
#include "arm_geometry.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace exofit::landmarks::detail {

namespace {

// A section centre within this of a candidate line agrees with it (mm): σ = 1-3 mm scan noise
// moves a centre by about 1 mm, a skin asymmetry along the limb by a few.
constexpr double kConsensusMm = 4.0;

// Least-squares line through the centres flagged in `use`: its mean and unit direction, and every
// centre's distance from it. Returns how many were used.
int fitLine(const std::vector<Eigen::Vector3d>& centres, const std::vector<char>& use,
            Eigen::Vector3d& mean, Eigen::Vector3d& direction, std::vector<double>& residual) {
  mean.setZero();
  int n = 0;
  for (std::size_t k = 0; k < centres.size(); ++k)
    if (use[k]) mean += centres[k], ++n;
  mean /= std::max(n, 1);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < centres.size(); ++k)
    if (use[k]) cov += (centres[k] - mean) * (centres[k] - mean).transpose();
  direction = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
  residual.resize(centres.size());
  for (std::size_t k = 0; k < centres.size(); ++k) {
    const Eigen::Vector3d v = centres[k] - mean;
    residual[k] = (v - v.dot(direction) * direction).norm();
  }
  return n;
}

// The centres within kConsensusMm of the best line through two of them that are at least a third of
// the run apart (the most such centres; on a tie, the smaller sum of their distances).
std::vector<char> consensus(const std::vector<Eigen::Vector3d>& centres) {
  const std::size_t n = centres.size();
  std::vector<char> best(n, 1);
  int bestCount = -1;
  double bestSum = 0.0;
  const std::size_t gap = std::max<std::size_t>(2, n / 3);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + gap; j < n; ++j) {
      const Eigen::Vector3d d = (centres[j] - centres[i]).normalized();
      std::vector<char> in(n, 0);
      int count = 0;
      double sum = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        const Eigen::Vector3d v = centres[k] - centres[i];
        const double r = (v - v.dot(d) * d).norm();
        if (r <= kConsensusMm) in[k] = 1, ++count, sum += r;
      }
      if (count > bestCount || (count == bestCount && sum < bestSum)) {
        best = std::move(in);
        bestCount = count;
        bestSum = sum;
      }
    }
  if (bestCount < 4) return std::vector<char>(n, 1);  // no consensus: keep them all
  return best;
}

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
    // The line with the most centres within kConsensusMm of it, among the lines through two centres
    // (an exhaustive RANSAC: a few dozen centres), refitted by least squares to those. A section
    // that also cuts a neighbour (the forearm's start in the crook of a bent elbow, the axilla's
    // folds and the torso at the arm's root) lies centimetres off the limb's line; a
    // least-squares fit over all sections would tilt toward them by degrees.
    const std::vector<char> kept = consensus(centres);
    Eigen::Vector3d mean, nd;
    std::vector<double> residual(centres.size());
    const int left = fitLine(centres, kept, mean, nd, residual);
    if (nd.dot(to - from) < 0) nd = -nd;
    axis.point = mean;
    axis.direction = nd;
    double rms = 0.0;
    std::vector<double> keptRadii;
    for (std::size_t k = 0; k < centres.size(); ++k)
      if (kept[k]) rms += residual[k] * residual[k], keptRadii.push_back(radii[k]);
    axis.sections = left;
    axis.rmsMm = std::sqrt(rms / left);
    radii = keptRadii;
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
