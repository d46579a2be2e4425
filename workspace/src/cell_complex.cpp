// SPDX-License-Identifier: GPL-3.0-or-later
#include "cell_complex.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace exofit::workspace::detail {

namespace {

// Union–find with path halving.
struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace

Filtered filterCells(const CellComplex& c, double radiusMm) {
  const double r2 = radiusMm * radiusMm;
  const size_t n = c.vertices.size();
  // One partial volume per fixed chunk of cells, added in chunk order: the same sum, to the bit,
  // whatever the thread schedule.
  constexpr size_t kChunk = size_t(1) << 14;
  struct Local {
    double volume = 0.0;
    Eigen::Index kept = 0;
    std::vector<std::array<int, 2>> faces;
  };
  std::vector<Local> chunks((n + kChunk - 1) / kChunk);
  // [PM18] §5: keep the tetrahedra whose circumsphere radius r_i ≤ R; a face is on the
  // surface when the tetrahedron across it is not kept (or does not exist).
  tbb::parallel_for(size_t(0), chunks.size(), [&](size_t chunk) {
    Local& local = chunks[chunk];
    for (size_t i = chunk * kChunk; i < std::min(n, (chunk + 1) * kChunk); ++i) {
      if (!(c.squaredRadius[i] <= r2)) continue;
      local.volume += c.volume[i];
      ++local.kept;
      for (int k = 0; k < 4; ++k) {
        const int other = c.neighbours[i][static_cast<size_t>(k)];
        if (other < 0 || !(c.squaredRadius[static_cast<size_t>(other)] <= r2))
          local.faces.push_back({static_cast<int>(i), k});
      }
    }
  });
  Filtered out;
  for (const Local& l : chunks) {
    out.volumeMm3 += l.volume;
    out.keptCells += l.kept;
    out.boundary.insert(out.boundary.end(), l.faces.begin(), l.faces.end());
  }
  // Deterministic order whatever the thread schedule.
  std::sort(out.boundary.begin(), out.boundary.end());
  return out;
}

Faces orientedFaces(const CellComplex& c, const std::vector<std::array<int, 2>>& boundary) {
  Faces faces(static_cast<Eigen::Index>(boundary.size()), 3);
  for (size_t f = 0; f < boundary.size(); ++f) {
    const auto [cell, k] = boundary[f];
    const std::array<int, 4>& v = c.vertices[static_cast<size_t>(cell)];
    std::array<int, 3> t{v[static_cast<size_t>((k + 1) & 3)], v[static_cast<size_t>((k + 2) & 3)],
                         v[static_cast<size_t>((k + 3) & 3)]};
    const Eigen::Vector3d a = c.points.row(t[0]), b = c.points.row(t[1]), d = c.points.row(t[2]);
    const Eigen::Vector3d opposite = c.points.row(v[static_cast<size_t>(k)]);
    // Outward: the cell's own fourth vertex lies behind the face.
    if ((b - a).cross(d - a).dot(opposite - a) > 0.0) std::swap(t[1], t[2]);
    faces.row(static_cast<Eigen::Index>(f)) << t[0], t[1], t[2];
  }
  return faces;
}

Eigen::Index verticesOutside(const CellComplex& c, double radiusMm) {
  const double r2 = radiusMm * radiusMm;
  std::vector<char> inside(static_cast<size_t>(c.points.rows()), 0);
  for (size_t i = 0; i < c.vertices.size(); ++i)
    if (c.squaredRadius[i] <= r2)
      for (int v : c.vertices[i]) inside[static_cast<size_t>(v)] = 1;
  return static_cast<Eigen::Index>(std::count(inside.begin(), inside.end(), 0));
}

double totalVolume(const CellComplex& c) {
  return std::accumulate(c.volume.begin(), c.volume.end(), 0.0);
}

}  // namespace exofit::workspace::detail

namespace exofit::workspace {

HullTopology analyzeSurface(const Faces& faces) {
  using detail::DisjointSets;
  HullTopology t;
  const int nf = static_cast<int>(faces.rows());
  t.faces = nf;
  if (nf == 0) return t;
  // Half-edges keyed by their undirected edge, sorted so that each edge's faces are adjacent.
  std::vector<std::pair<uint64_t, int>> half(static_cast<size_t>(3 * nf));
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const uint64_t a = static_cast<uint32_t>(faces(f, k)),
                     b = static_cast<uint32_t>(faces(f, (k + 1) % 3));
      half[static_cast<size_t>(3 * f + k)] = {std::min(a, b) << 32 | std::max(a, b), 3 * f + k};
    }
  std::sort(half.begin(), half.end());
  DisjointSets faceSets(static_cast<size_t>(nf)), corners(static_cast<size_t>(3 * nf));
  auto corner = [&](int f, uint32_t vertex) {
    for (int k = 0; k < 3; ++k)
      if (static_cast<uint32_t>(faces(f, k)) == vertex) return 3 * f + k;
    return 3 * f;
  };
  for (size_t i = 0; i < half.size();) {
    size_t j = i;
    while (j < half.size() && half[j].first == half[i].first) ++j;
    const size_t count = j - i;
    ++t.edges;
    if (count == 1) ++t.openEdges;
    if (count > 2) ++t.nonManifoldEdges;
    for (size_t k = i + 1; k < j; ++k) faceSets.unite(half[i].second / 3, half[k].second / 3);
    if (count == 2) {
      // Across a manifold edge the two faces' corners at each end belong to the same fan.
      const int f1 = half[i].second / 3, f2 = half[i + 1].second / 3;
      const uint32_t u = static_cast<uint32_t>(half[i].first >> 32),
                     v = static_cast<uint32_t>(half[i].first & 0xFFFFFFFFu);
      corners.unite(corner(f1, u), corner(f2, u));
      corners.unite(corner(f1, v), corner(f2, v));
    }
    i = j;
  }
  // A vertex is manifold when all its corners form one fan.
  std::vector<std::pair<int, int>> vertexFans;
  vertexFans.reserve(static_cast<size_t>(3 * nf));
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) vertexFans.push_back({faces(f, k), corners.find(3 * f + k)});
  std::sort(vertexFans.begin(), vertexFans.end());
  vertexFans.erase(std::unique(vertexFans.begin(), vertexFans.end()), vertexFans.end());
  for (size_t i = 0; i < vertexFans.size();) {
    size_t j = i;
    while (j < vertexFans.size() && vertexFans[j].first == vertexFans[i].first) ++j;
    ++t.vertices;
    if (j - i > 1) ++t.nonManifoldVertices;
    i = j;
  }
  for (int f = 0; f < nf; ++f) t.components += faceSets.find(f) == f ? 1 : 0;
  t.eulerCharacteristic = static_cast<int>(t.vertices - t.edges + t.faces);
  return t;
}

}  // namespace exofit::workspace
