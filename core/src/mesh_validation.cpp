// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/mesh_validation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace exofit {

namespace {

// Disjoint sets with path halving; the root with the smaller index wins a union. Without union
// by size the parent array is the only storage (4 bytes per element: the corners of a
// million-face mesh take 12 MB instead of 24 MB); path halving alone keeps finds short in practice.
class DisjointSets {
 public:
  explicit DisjointSets(size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), uint32_t{0});
  }
  uint32_t find(uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent_[a] = b;
  }

 private:
  std::vector<uint32_t> parent_;
};

bool faceInRange(const Faces& f, Eigen::Index i, Eigen::Index nv) {
  for (int k = 0; k < 3; ++k)
    if (f(i, k) < 0 || f(i, k) >= nv) return false;
  return true;
}

void countDuplicates(const Mesh& mesh, const std::vector<uint32_t>& valid, ValidationReport& r) {
  // Sorted vertex triple as two integers: comparing them is much cheaper than comparing arrays.
  struct Key {
    uint64_t ab;
    uint32_t c;
    bool operator==(const Key&) const = default;
  };
  std::vector<Key> sorted;
  sorted.reserve(valid.size());
  for (uint32_t f : valid) {
    std::array<uint32_t, 3> t{static_cast<uint32_t>(mesh.faces(f, 0)),
                              static_cast<uint32_t>(mesh.faces(f, 1)),
                              static_cast<uint32_t>(mesh.faces(f, 2))};
    std::ranges::sort(t);
    sorted.push_back({(static_cast<uint64_t>(t[0]) << 32) | t[1], t[2]});
  }
  std::ranges::sort(
      sorted, [](const Key& x, const Key& y) { return x.ab != y.ab ? x.ab < y.ab : x.c < y.c; });
  for (size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i] == sorted[i - 1]) ++r.duplicateFaces;
}

// Walks the boundary half-edges into loops (a vertex may start several at a pinch).
void collectBoundaryLoops(const Mesh& mesh, const std::vector<std::pair<int, int>>& boundary,
                          ValidationReport& r) {
  std::unordered_multimap<int, size_t> outgoing;
  outgoing.reserve(boundary.size());
  for (size_t i = 0; i < boundary.size(); ++i) outgoing.emplace(boundary[i].first, i);
  std::vector<bool> used(boundary.size(), false);
  for (size_t start = 0; start < boundary.size(); ++start) {
    if (used[start]) continue;
    BoundaryLoop loop;
    size_t e = start;
    while (true) {
      used[e] = true;
      ++loop.edgeCount;
      const auto [a, b] = boundary[e];
      loop.lengthMm += (mesh.vertices.row(a) - mesh.vertices.row(b)).norm();
      size_t next = boundary.size();
      auto range = outgoing.equal_range(b);
      for (auto it = range.first; it != range.second; ++it)
        if (!used[it->second]) {
          next = it->second;
          break;
        }
      if (next == boundary.size()) break;  // back at the start, or an open chain at a pinch
      e = next;
    }
    r.boundaryLoops.push_back(loop);
  }
  std::ranges::sort(r.boundaryLoops, [](const BoundaryLoop& x, const BoundaryLoop& y) {
    return x.lengthMm > y.lengthMm;
  });
}

}  // namespace

ValidationReport validateMesh(const Mesh& mesh) {
  ValidationReport r;
  const Eigen::Index nv = mesh.vertices.rows();
  const Eigen::Index nf = mesh.faces.rows();
  r.vertexCount = nv;
  r.faceCount = nf;
  for (Eigen::Index v = 0; v < nv; ++v)
    if (!mesh.vertices.row(v).allFinite()) ++r.nonFiniteVertices;

  // Faces usable for topology: indices in range.
  std::vector<uint32_t> valid;
  valid.reserve(static_cast<size_t>(nf));
  const double scale = nv > 0 && r.nonFiniteVertices == 0
                           ? boundingBox(mesh.vertices).diagonal().squaredNorm()
                           : 1.0;
  for (Eigen::Index i = 0; i < nf; ++i) {
    if (!faceInRange(mesh.faces, i, nv)) {
      ++r.outOfRangeFaces;
      continue;
    }
    valid.push_back(static_cast<uint32_t>(i));
    const int a = mesh.faces(i, 0), b = mesh.faces(i, 1), c = mesh.faces(i, 2);
    const double twiceArea = (mesh.vertices.row(b) - mesh.vertices.row(a))
                                 .cross(mesh.vertices.row(c) - mesh.vertices.row(a))
                                 .norm();
    if (a == b || b == c || a == c || !(twiceArea > 1e-14 * scale)) ++r.degenerateFaces;
    r.surfaceAreaMm2 += std::isfinite(twiceArea) ? 0.5 * twiceArea : 0.0;
  }
  countDuplicates(mesh, valid, r);

  // Half-edges h = 3·face + corner (from corner to corner+1) bucketed by their smaller vertex
  // (a counting sort: 4 bytes per half-edge, where sorting (key, face, corner) records took 16),
  // then each bucket by the larger vertex: the same (min, max) order as a sort by edge key.
  const auto from = [&](uint32_t h) { return static_cast<uint32_t>(mesh.faces(h / 3, h % 3)); };
  const auto to = [&](uint32_t h) {
    return static_cast<uint32_t>(mesh.faces(h / 3, (h % 3 + 1) % 3));
  };
  std::vector<uint32_t> start(static_cast<size_t>(nv) + 1, 0);
  std::vector<bool> referenced(static_cast<size_t>(nv), false);
  for (uint32_t f : valid)
    for (uint32_t k = 0; k < 3; ++k) {
      const uint32_t a = from(3 * f + k), b = to(3 * f + k);
      referenced[a] = true;
      if (a != b) ++start[std::min(a, b) + 1];
    }
  r.unreferencedVertices = std::ranges::count(referenced, false);
  std::vector<bool>().swap(referenced);
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<uint32_t> halfEdges(start.back());
  {
    std::vector<uint32_t> cursor(start.begin(), start.end() - 1);
    for (uint32_t f : valid)
      for (uint32_t k = 0; k < 3; ++k) {
        const uint32_t a = from(3 * f + k), b = to(3 * f + k);
        if (a != b) halfEdges[cursor[std::min(a, b)]++] = 3 * f + k;
      }
  }
  const auto larger = [&](uint32_t h) { return std::max(from(h), to(h)); };

  // Corners (3·face + k) around each vertex are joined across manifold edges; a vertex whose
  // corners fall into several groups is a pinch (non-manifold vertex).
  DisjointSets corners(static_cast<size_t>(nf) * 3);
  std::vector<std::pair<int, int>> boundary;
  // Corner of vertex v in face f.
  const auto cornerOf = [&](uint32_t f, uint32_t v) {
    for (uint32_t k = 0; k < 3; ++k)
      if (static_cast<uint32_t>(mesh.faces(f, k)) == v) return 3 * f + k;
    return 3 * f;
  };
  for (size_t u = 0; u < static_cast<size_t>(nv); ++u) {
    const auto first = halfEdges.begin() + start[u], last = halfEdges.begin() + start[u + 1];
    std::sort(first, last, [&](uint32_t x, uint32_t y) { return larger(x) < larger(y); });
    for (auto i = first; i != last;) {
      const uint32_t w = larger(*i);
      auto j = i;
      while (j != last && larger(*j) == w) ++j;
      ++r.edgeCount;
      if (j - i == 1) {
        ++r.boundaryEdges;
        boundary.emplace_back(static_cast<int>(from(*i)), static_cast<int>(to(*i)));
      } else if (j - i == 2) {
        const uint32_t h0 = *i, h1 = *(i + 1);
        if (from(h0) == from(h1)) ++r.inconsistentEdges;
        corners.unite(cornerOf(h0 / 3, static_cast<uint32_t>(u)),
                      cornerOf(h1 / 3, static_cast<uint32_t>(u)));
        corners.unite(cornerOf(h0 / 3, w), cornerOf(h1 / 3, w));
      } else {
        ++r.nonManifoldEdges;
      }
      i = j;
    }
  }
  std::vector<uint32_t>().swap(halfEdges);  // the largest arrays; not needed from here on
  std::vector<uint32_t>().swap(start);

  // Components through shared vertices: join every face to the first face of each vertex.
  DisjointSets faceSets(static_cast<size_t>(nf));
  std::vector<int64_t> firstFace(static_cast<size_t>(nv), -1);
  for (uint32_t f : valid)
    for (int k = 0; k < 3; ++k) {
      int64_t& first = firstFace[static_cast<size_t>(mesh.faces(f, k))];
      if (first < 0)
        first = f;
      else
        faceSets.unite(static_cast<uint32_t>(first), f);
    }
  // Each set has exactly one root, so counting roots counts components without sorting.
  for (uint32_t f : valid)
    if (faceSets.find(f) == f) ++r.components;
  {
    // Fans per vertex: corners are only ever joined with corners of the same vertex, so each
    // fan is one root corner; a vertex with two or more root corners is a pinch.
    std::vector<uint8_t> fans(static_cast<size_t>(nv), 0);
    for (uint32_t f : valid)
      for (uint32_t k = 0; k < 3; ++k) {
        if (corners.find(3 * f + k) != 3 * f + k) continue;
        uint8_t& n = fans[static_cast<size_t>(mesh.faces(f, k))];
        if (n < 2 && ++n == 2) ++r.nonManifoldVertices;
      }
  }
  collectBoundaryLoops(mesh, boundary, r);
  const Eigen::Index referencedCount = nv - r.unreferencedVertices;
  r.eulerCharacteristic =
      static_cast<int>(referencedCount - r.edgeCount + static_cast<Eigen::Index>(valid.size()));
  r.orientationConsistent = r.inconsistentEdges == 0;
  r.closed = r.boundaryEdges == 0 && r.nonManifoldEdges == 0 && !valid.empty();
  if (r.closed && r.orientationConsistent && r.outOfRangeFaces == 0 && r.nonFiniteVertices == 0)
    r.volumeMm3 = signedVolume(mesh);
  return r;
}

std::optional<Error> fatalDefect(const ValidationReport& report, bool requireManifold) {
  if (report.nonFiniteVertices > 0)
    return Error{
        ErrorCode::NonFiniteValue,
        fmt::format("{} vertices have NaN or infinite coordinates", report.nonFiniteVertices)};
  if (report.outOfRangeFaces > 0)
    return Error{ErrorCode::IndexOutOfRange,
                 fmt::format("{} faces reference vertices outside 0..{}", report.outOfRangeFaces,
                             report.vertexCount - 1)};
  if (report.vertexCount < 4 || report.faceCount < 2)
    return Error{ErrorCode::TooFewElements,
                 fmt::format("{} vertices and {} faces are too few to be a body surface",
                             report.vertexCount, report.faceCount)};
  if (requireManifold && report.nonManifoldEdges > 0)
    return Error{ErrorCode::NonManifoldInput,
                 fmt::format("{} edges are shared by three or more faces (non-manifold); "
                             "repair the mesh (e.g. remove duplicate shells) and retry",
                             report.nonManifoldEdges)};
  return std::nullopt;
}

}  // namespace exofit
