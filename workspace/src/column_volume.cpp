// SPDX-License-Identifier: GPL-3.0-or-later
// Volumes by vertical columns: an estimate independent of CGAL's corefinement, used to check
// it. Along a vertical line the surface's crossings are exact (plane of each triangle); the
// winding number counts +1 entering (face normal pointing down) and −1 leaving.
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "exofit/workspace/intersection.h"

namespace exofit::workspace {

namespace {

struct Grid {
  double x0 = 0.0, y0 = 0.0, h = 1.0;
  long nx = 0, ny = 0;
  double x(long i) const { return x0 + static_cast<double>(i) * h; }
  double y(long j) const { return y0 + static_cast<double>(j) * h; }
};

struct Crossing {
  double z;
  int8_t delta;  // +1 entering, −1 leaving (going up)
  int8_t solid;  // 0 or 1
};

// Sign of the canonical edge function of (pi → pj), i < j by index, at p; on the edge, the sign
// at p + ε(1, δ) (symbolic perturbation: consistent for every triangle sharing the edge and at
// vertices, so each column crosses a closed surface an even number of times).
int edgeSign(const Eigen::Vector2d& pi, const Eigen::Vector2d& pj, double px, double py) {
  const double ex = pj.x() - pi.x(), ey = pj.y() - pi.y();
  const double e = ex * (py - pi.y()) - ey * (px - pi.x());
  if (e > 0.0) return 1;
  if (e < 0.0) return -1;
  if (ey != 0.0) return ey < 0.0 ? 1 : -1;
  return ex > 0.0 ? 1 : -1;
}

// Crossings of `mesh` with every column, appended per column (CSR built by the caller).
void collectCrossings(const Mesh& mesh, int8_t solid, const Grid& g,
                      std::vector<std::vector<Crossing>>& columns) {
  const auto& V = mesh.vertices;
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    const int ia = mesh.faces(f, 0), ib = mesh.faces(f, 1), ic = mesh.faces(f, 2);
    const Eigen::Vector3d a = V.row(ia), b = V.row(ib), c = V.row(ic);
    const double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (area2 == 0.0) continue;  // vertical face: no column crosses it transversally
    const int orientation = area2 > 0.0 ? 1 : -1;
    const int8_t delta = area2 > 0.0 ? -1 : 1;  // normal up: leaving
    const long i0 =
        std::max(0L, static_cast<long>(std::ceil((std::min({a.x(), b.x(), c.x()}) - g.x0) / g.h)));
    const long i1 = std::min(
        g.nx - 1, static_cast<long>(std::floor((std::max({a.x(), b.x(), c.x()}) - g.x0) / g.h)));
    const long j0 =
        std::max(0L, static_cast<long>(std::ceil((std::min({a.y(), b.y(), c.y()}) - g.y0) / g.h)));
    const long j1 = std::min(
        g.ny - 1, static_cast<long>(std::floor((std::max({a.y(), b.y(), c.y()}) - g.y0) / g.h)));
    const int idx[3] = {ia, ib, ic};
    const Eigen::Vector2d p2[3] = {a.head<2>(), b.head<2>(), c.head<2>()};
    for (long j = j0; j <= j1; ++j) {
      const double py = g.y(j);
      for (long i = i0; i <= i1; ++i) {
        const double px = g.x(i);
        bool inside = true;
        for (int k = 0; k < 3 && inside; ++k) {
          const int s = k, t = (k + 1) % 3;
          const bool canonical = idx[s] < idx[t];
          const int sign =
              canonical ? edgeSign(p2[s], p2[t], px, py) : -edgeSign(p2[t], p2[s], px, py);
          inside = sign * orientation > 0;
        }
        if (!inside) continue;
        // Barycentric weights from the sub-triangle areas give z on the face's plane.
        const double wa = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) / area2;
        const double wb = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) / area2;
        const double z = wa * a.z() + wb * b.z() + (1.0 - wa - wb) * c.z();
        columns[static_cast<size_t>(j * g.nx + i)].push_back({z, delta, solid});
      }
    }
  }
}

Result<ColumnEstimate> integrate(const Mesh* a, const Mesh* b, const ColumnOptions& o) {
  for (const Mesh* m : {a, b})
    if (m && m->faces.rows() == 0)
      return fail(ErrorCode::TooFewElements, "a solid without faces has no volume");
  Eigen::AlignedBox3d box = boundingBox(a->vertices);
  if (b) box = box.intersection(boundingBox(b->vertices));
  ColumnEstimate out;
  if (box.isEmpty()) return out;
  const double wx = box.sizes().x(), wy = box.sizes().y();
  const double h =
      std::sqrt(std::max(wx * wy, 1e-12) / static_cast<double>(std::max(1L, o.columns)));
  Grid g;
  g.h = h;
  // Off-grid offsets (irrational fractions of h) keep columns off lattice-aligned vertices.
  g.x0 = box.min().x() + 0.5 * h * 0.6180339887498949;
  g.y0 = box.min().y() + 0.5 * h * 0.4142135623730951;
  g.nx = std::max(1L, static_cast<long>(std::ceil((box.max().x() - g.x0) / h)));
  g.ny = std::max(1L, static_cast<long>(std::ceil((box.max().y() - g.y0) / h)));
  std::vector<std::vector<Crossing>> columns(static_cast<size_t>(g.nx * g.ny));
  collectCrossings(*a, 0, g, columns);
  if (b) collectCrossings(*b, 1, g, columns);
  const int solids = b ? 2 : 1;
  // One partial length per fixed chunk of columns, added in chunk order: the same sum, to the
  // bit, whatever the thread schedule (a reduction's tree follows the schedule).
  constexpr size_t kChunk = 4096;
  std::vector<double> partial((columns.size() + kChunk - 1) / kChunk, 0.0);
  tbb::parallel_for(size_t(0), partial.size(), [&](size_t chunk) {
    double sum = 0.0;
    for (size_t c = chunk * kChunk; c < std::min(columns.size(), (chunk + 1) * kChunk); ++c) {
      std::vector<Crossing>& x = columns[c];
      std::sort(x.begin(), x.end(), [](const Crossing& p, const Crossing& q) { return p.z < q.z; });
      int w[2] = {0, 0};
      for (size_t k = 0; k < x.size(); ++k) {
        w[x[k].solid] += x[k].delta;
        const bool inside = w[0] > 0 && (solids == 1 || w[1] > 0);
        if (inside && k + 1 < x.size()) sum += x[k + 1].z - x[k].z;
      }
    }
    partial[chunk] = sum;
  });
  double length = 0.0;
  for (const double l : partial) length += l;
  out.volumeMm3 = length * h * h;
  out.nx = g.nx;
  out.ny = g.ny;
  out.spacingMm = h;
  return out;
}

}  // namespace

Result<ColumnEstimate> columnVolume(const Mesh& surface, const ColumnOptions& options) {
  return integrate(&surface, nullptr, options);
}

Result<ColumnEstimate> columnIntersectionVolume(const Mesh& a, const Mesh& b,
                                                const ColumnOptions& options) {
  return integrate(&a, &b, options);
}

}  // namespace exofit::workspace
