// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/mesh_validation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace exofit {

namespace {

// Disjoint sets with path halving and union by size.
class DisjointSets {
 public:
  explicit DisjointSets(size_t n) : parent_(n), size_(n, 1) {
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
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }

 private:
  std::vector<uint32_t> parent_;
  std::vector<uint32_t> size_;
};

// A directed half-edge of face `face`, from its corner `corner` to corner (corner+1)%3.
struct HalfEdge {
  uint64_t key;  // (min vertex << 32) | max vertex
  uint32_t face;
  uint8_t corner;
};

uint64_t edgeKey(uint32_t a, uint32_t b) {
  return (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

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

  std::vector<HalfEdge> halfEdges;
  halfEdges.reserve(valid.size() * 3);
  std::vector<bool> referenced(static_cast<size_t>(nv), false);
  for (uint32_t f : valid)
    for (uint8_t k = 0; k < 3; ++k) {
      const auto a = static_cast<uint32_t>(mesh.faces(f, k));
      const auto b = static_cast<uint32_t>(mesh.faces(f, (k + 1) % 3));
      referenced[a] = true;
      if (a != b) halfEdges.push_back({edgeKey(a, b), f, k});
    }
  r.unreferencedVertices = std::ranges::count(referenced, false);
  std::ranges::sort(halfEdges, [](const HalfEdge& x, const HalfEdge& y) { return x.key < y.key; });

  // Corners (3·face + k) around each vertex are joined across manifold edges; a vertex whose
  // corners fall into several groups is a pinch (non-manifold vertex).
  DisjointSets corners(static_cast<size_t>(nf) * 3);
  std::vector<std::pair<int, int>> boundary;
  for (size_t i = 0; i < halfEdges.size();) {
    size_t j = i;
    while (j < halfEdges.size() && halfEdges[j].key == halfEdges[i].key) ++j;
    const size_t n = j - i;
    ++r.edgeCount;
    if (n == 1) {
      ++r.boundaryEdges;
      const HalfEdge& h = halfEdges[i];
      boundary.emplace_back(mesh.faces(h.face, h.corner), mesh.faces(h.face, (h.corner + 1) % 3));
    } else if (n == 2) {
      const HalfEdge& h0 = halfEdges[i];
      const HalfEdge& h1 = halfEdges[i + 1];
      const int from0 = mesh.faces(h0.face, h0.corner);
      const int from1 = mesh.faces(h1.face, h1.corner);
      if (from0 == from1) ++r.inconsistentEdges;
      // Corner of vertex v in face f.
      auto cornerOf = [&](uint32_t f, int v) {
        for (int k = 0; k < 3; ++k)
          if (mesh.faces(f, k) == v) return 3 * f + static_cast<uint32_t>(k);
        return 3 * f;
      };
      const int u = static_cast<int>(h0.key >> 32), w = static_cast<int>(h0.key & 0xffffffffu);
      corners.unite(cornerOf(h0.face, u), cornerOf(h1.face, u));
      corners.unite(cornerOf(h0.face, w), cornerOf(h1.face, w));
    } else {
      ++r.nonManifoldEdges;
    }
    i = j;
  }
  std::vector<HalfEdge>().swap(halfEdges);  // the largest array; not needed from here on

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
