// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh_queries.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace exofit::landmarks::detail {

namespace {

Eigen::Vector3d vertex(const Mesh& m, Eigen::Index f, int k) {
  return m.vertices.row(m.faces(f, k)).transpose();
}

// Section of one triangle by the plane d(x) = 0 given the signed distances of its corners.
bool sectionOfFace(const std::array<Eigen::Vector3d, 3>& p, const std::array<double, 3>& d,
                   Segment3& out) {
  int found = 0;
  for (int i = 0; i < 3 && found < 2; ++i) {
    const int j = (i + 1) % 3;
    const bool si = d[i] > 0.0, sj = d[j] > 0.0;
    if (si == sj) continue;
    const double t = d[i] / (d[i] - d[j]);
    out[found++] = p[i] + t * (p[j] - p[i]);
  }
  return found == 2;
}

}  // namespace

MeshSlicer::MeshSlicer(const Mesh& mesh, const Eigen::Vector3d& normal, double bucketMm)
    : mesh_(mesh), normal_(normal.normalized()), bucketMm_(bucketMm) {
  if (mesh.vertexCount() == 0) return;
  const Eigen::VectorXd proj = mesh.vertices * normal_;
  minOffset_ = proj.minCoeff();
  const int count = static_cast<int>((proj.maxCoeff() - minOffset_) / bucketMm_) + 1;
  buckets_.resize(static_cast<std::size_t>(count));
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int k = 0; k < 3; ++k) {
      lo = std::min(lo, proj(mesh.faces(f, k)));
      hi = std::max(hi, proj(mesh.faces(f, k)));
    }
    const int b0 = static_cast<int>((lo - minOffset_) / bucketMm_);
    const int b1 = static_cast<int>((hi - minOffset_) / bucketMm_);
    for (int b = b0; b <= b1; ++b)
      buckets_[static_cast<std::size_t>(b)].push_back(static_cast<int>(f));
  }
}

std::vector<Segment3> MeshSlicer::slice(double offsetMm) const {
  std::vector<Segment3> out;
  const int b = static_cast<int>(std::floor((offsetMm - minOffset_) / bucketMm_));
  if (b < 0 || b >= static_cast<int>(buckets_.size())) return out;
  for (int f : buckets_[static_cast<std::size_t>(b)]) {
    std::array<Eigen::Vector3d, 3> p;
    std::array<double, 3> d;
    for (int k = 0; k < 3; ++k) {
      p[static_cast<std::size_t>(k)] = vertex(mesh_, f, k);
      d[static_cast<std::size_t>(k)] = normal_.dot(p[static_cast<std::size_t>(k)]) - offsetMm;
    }
    Segment3 s;
    if (sectionOfFace(p, d, s)) out.push_back(s);
  }
  return out;
}

std::vector<Segment3> slicePlane(const Mesh& mesh, const Eigen::Vector3d& pointMm,
                                 const Eigen::Vector3d& normal) {
  std::vector<Segment3> out;
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::VectorXd d = (mesh.vertices.rowwise() - pointMm.transpose()) * n;
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    std::array<double, 3> df{d(mesh.faces(f, 0)), d(mesh.faces(f, 1)), d(mesh.faces(f, 2))};
    if ((df[0] > 0) == (df[1] > 0) && (df[1] > 0) == (df[2] > 0)) continue;
    std::array<Eigen::Vector3d, 3> p{vertex(mesh, f, 0), vertex(mesh, f, 1), vertex(mesh, f, 2)};
    Segment3 s;
    if (sectionOfFace(p, df, s)) out.push_back(s);
  }
  return out;
}

std::vector<double> lineHits(const Mesh& mesh, const Eigen::Vector3d& originMm,
                             const Eigen::Vector3d& direction) {
  // [Möller & Trumbore 1997] ray–triangle test, applied to the whole line.
  std::vector<double> hits;
  const Eigen::Vector3d dir = direction.normalized();
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    const Eigen::Vector3d a = vertex(mesh, f, 0), b = vertex(mesh, f, 1), c = vertex(mesh, f, 2);
    const Eigen::Vector3d e1 = b - a, e2 = c - a;
    const Eigen::Vector3d h = dir.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-12) continue;
    const double inv = 1.0 / det;
    const Eigen::Vector3d s = originMm - a;
    const double u = inv * s.dot(h);
    if (u < 0.0 || u > 1.0) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = inv * dir.dot(q);
    if (v < 0.0 || u + v > 1.0) continue;
    hits.push_back(inv * e2.dot(q));
  }
  std::ranges::sort(hits);
  return hits;
}

Grid2 Grid2::covering(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double pixelMm,
                      double marginMm, int maxPixels) {
  Grid2 g;
  const Eigen::Vector2d size = (hi - lo).array() + 2.0 * marginMm;
  g.pixelMm = std::max(pixelMm, std::max(size.x(), size.y()) / maxPixels);
  g.uMin = lo.x() - marginMm;
  g.vMax = hi.y() + marginMm;
  g.width = std::max(1, static_cast<int>(std::ceil(size.x() / g.pixelMm)));
  g.height = std::max(1, static_cast<int>(std::ceil(size.y() / g.pixelMm)));
  return g;
}

DepthImage renderDepth(const Mesh& mesh, const View& view, const Grid2& grid,
                       const std::function<bool(int)>& keep) {
  DepthImage img;
  img.grid = grid;
  const std::size_t n = static_cast<std::size_t>(grid.width) * grid.height;
  img.depth.assign(n, std::numeric_limits<float>::quiet_NaN());
  img.face.assign(n, -1);
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    if (keep && !keep(static_cast<int>(f))) continue;
    Eigen::Vector2d px[3];
    double dz[3];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = vertex(mesh, f, k);
      px[k] = grid.toPixel({view.u.dot(p), view.v.dot(p)});
      dz[k] = view.depth.dot(p);
    }
    const double area =
        (px[1] - px[0]).x() * (px[2] - px[0]).y() - (px[1] - px[0]).y() * (px[2] - px[0]).x();
    const int c0 =
        std::max(0, static_cast<int>(std::floor(std::min({px[0].x(), px[1].x(), px[2].x()}))));
    const int c1 = std::min(
        grid.width - 1, static_cast<int>(std::ceil(std::max({px[0].x(), px[1].x(), px[2].x()}))));
    const int r0 =
        std::max(0, static_cast<int>(std::floor(std::min({px[0].y(), px[1].y(), px[2].y()}))));
    const int r1 = std::min(
        grid.height - 1, static_cast<int>(std::ceil(std::max({px[0].y(), px[1].y(), px[2].y()}))));
    if (c0 > c1 || r0 > r1) continue;
    if (std::abs(area) < 1e-12) {
      // Edge-on triangle: mark its corners so thin walls still cover their pixels.
      for (int k = 0; k < 3; ++k) {
        const int c = static_cast<int>(std::lround(px[k].x())),
                  r = static_cast<int>(std::lround(px[k].y()));
        if (c < 0 || r < 0 || c >= grid.width || r >= grid.height) continue;
        const std::size_t i = static_cast<std::size_t>(r) * grid.width + c;
        if (img.face[i] < 0 || dz[k] > img.depth[i]) {
          img.depth[i] = static_cast<float>(dz[k]);
          img.face[i] = static_cast<int>(f);
        }
      }
      continue;
    }
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        const Eigen::Vector2d q(c + 0.5, r + 0.5);
        const auto edge = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
          return ((b - a).x() * (q - a).y() - (b - a).y() * (q - a).x()) / area;
        };
        const double w0 = edge(px[1], px[2]), w1 = edge(px[2], px[0]), w2 = edge(px[0], px[1]);
        constexpr double tol = -1e-9;
        if (w0 < tol || w1 < tol || w2 < tol) continue;
        const double z = w0 * dz[0] + w1 * dz[1] + w2 * dz[2];
        const std::size_t i = static_cast<std::size_t>(r) * grid.width + c;
        if (img.face[i] < 0 || z > img.depth[i]) {
          img.depth[i] = static_cast<float>(z);
          img.face[i] = static_cast<int>(f);
        }
      }
  }
  return img;
}

}  // namespace exofit::landmarks::detail
