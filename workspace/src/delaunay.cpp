// SPDX-License-Identifier: GPL-3.0-or-later
#include "delaunay.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Fixed_alpha_shape_3.h>
#include <CGAL/Fixed_alpha_shape_cell_base_3.h>
#include <CGAL/Fixed_alpha_shape_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <variant>
#include <vector>

namespace exofit::workspace::detail {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
#ifdef CGAL_LINKED_WITH_TBB
using Concurrency = CGAL::Parallel_tag;
#else
using Concurrency = CGAL::Sequential_tag;
#endif

using VbInfo = CGAL::Triangulation_vertex_base_with_info_3<int, K>;
using CbInfo =
    CGAL::Triangulation_cell_base_with_info_3<int, K, CGAL::Delaunay_triangulation_cell_base_3<K>>;
// The paper's filter needs only the triangulation.
using LeanTds = CGAL::Triangulation_data_structure_3<VbInfo, CbInfo, Concurrency>;
using LeanDt = CGAL::Delaunay_triangulation_3<K, LeanTds>;
// The fixed alpha shape stores a classification in every vertex and cell.
using AlphaVb = CGAL::Fixed_alpha_shape_vertex_base_3<K, VbInfo>;
using AlphaCb = CGAL::Fixed_alpha_shape_cell_base_3<K, CbInfo>;
using AlphaTds = CGAL::Triangulation_data_structure_3<AlphaVb, AlphaCb, Concurrency>;
using AlphaDt = CGAL::Delaunay_triangulation_3<K, AlphaTds>;
using AlphaShape = CGAL::Fixed_alpha_shape_3<AlphaDt>;

// Points with their index, duplicates removed first so the numbering does not depend on
// which duplicate a parallel insertion keeps.
std::vector<std::pair<K::Point_3, int>> distinctPoints(const Vertices& points) {
  std::vector<std::array<double, 3>> p(static_cast<size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    p[static_cast<size_t>(i)] = {points(i, 0), points(i, 1), points(i, 2)};
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  std::vector<std::pair<K::Point_3, int>> out;
  out.reserve(p.size());
  for (size_t i = 0; i < p.size(); ++i)
    out.push_back({K::Point_3(p[i][0], p[i][1], p[i][2]), static_cast<int>(i)});
  return out;
}

template <class Dt>
struct Built {
  std::unique_ptr<typename Dt::Lock_data_structure> lock;
  std::unique_ptr<Dt> dt;
};

template <class Dt>
Built<Dt> triangulate(const std::vector<std::pair<K::Point_3, int>>& pts, bool parallel) {
  Built<Dt> b;
#ifdef CGAL_LINKED_WITH_TBB
  if (parallel) {
    // Without a lock structure the concurrent triangulation inserts sequentially.
    CGAL::Bbox_3 box;
    for (const auto& [p, i] : pts) box += p.bbox();
    b.lock = std::make_unique<typename Dt::Lock_data_structure>(box, 50);
    b.dt = std::make_unique<Dt>(pts.begin(), pts.end(), b.lock.get());
    return b;
  }
#endif
  (void)parallel;
  b.dt = std::make_unique<Dt>(pts.begin(), pts.end());
  return b;
}

// Squared circumradius of the tetrahedron p0..p3. A cell of a Delaunay triangulation is never
// flat in exact arithmetic, but a sliver of a grid-sampled cloud can have a determinant that
// rounds to zero in doubles (CGAL::squared_radius asserts on it in Debug, and returns inf or NaN
// in Release). Its circumsphere is then unbounded: +inf, which no finite R keeps.
double squaredCircumradius(const K::Point_3& p0, const K::Point_3& p1, const K::Point_3& p2,
                           const K::Point_3& p3) {
  const K::Vector_3 q = p1 - p0, r = p2 - p0, s = p3 - p0;
  const double den = CGAL::determinant(q, r, s);
  if (den == 0.0) return std::numeric_limits<double>::infinity();
  const K::Vector_3 num = q.squared_length() * CGAL::cross_product(r, s) +
                          r.squared_length() * CGAL::cross_product(s, q) +
                          s.squared_length() * CGAL::cross_product(q, r);
  const double r2 = num.squared_length() / (4.0 * den * den);
  return std::isfinite(r2) ? r2 : std::numeric_limits<double>::infinity();
}

template <class Dt>
CellComplex exportCells(Dt& dt, Eigen::Index vertexCount) {
  CellComplex c;
  c.points.resize(vertexCount, 3);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    const auto& p = v->point();
    c.points.row(v->info()) << p.x(), p.y(), p.z();
  }
  int index = 0;
  for (auto cell = dt.finite_cells_begin(); cell != dt.finite_cells_end(); ++cell)
    cell->info() = index++;
  const size_t n = static_cast<size_t>(index);
  c.vertices.resize(n);
  c.neighbours.resize(n);
  c.squaredRadius.resize(n);
  c.volume.resize(n);
  for (auto cell = dt.finite_cells_begin(); cell != dt.finite_cells_end(); ++cell) {
    const size_t i = static_cast<size_t>(cell->info());
    for (int k = 0; k < 4; ++k) {
      c.vertices[i][static_cast<size_t>(k)] = cell->vertex(k)->info();
      const auto other = cell->neighbor(k);
      c.neighbours[i][static_cast<size_t>(k)] = dt.is_infinite(other) ? -1 : other->info();
    }
    const K::Point_3 &p0 = cell->vertex(0)->point(), &p1 = cell->vertex(1)->point(),
                     &p2 = cell->vertex(2)->point(), &p3 = cell->vertex(3)->point();
    // [PM18] §5: the circumsphere radius of each tetrahedron decides whether it is kept.
    c.squaredRadius[i] = squaredCircumradius(p0, p1, p2, p3);
    c.volume[i] = std::abs(CGAL::volume(p0, p1, p2, p3));
  }
  return c;
}

}  // namespace

struct Delaunay3::Impl {
  Eigen::Index vertexCount = 0;
  std::variant<Built<LeanDt>, Built<AlphaDt>> built;
};

Delaunay3::Delaunay3(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Delaunay3::Delaunay3(Delaunay3&&) noexcept = default;
Delaunay3& Delaunay3::operator=(Delaunay3&&) noexcept = default;
Delaunay3::~Delaunay3() = default;

Result<Delaunay3> Delaunay3::build(const Vertices& points, Purpose purpose, Insertion insertion) {
  const std::vector<std::pair<K::Point_3, int>> pts = distinctPoints(points);
  if (pts.size() < 4)
    return fail(ErrorCode::TooFewElements,
                fmt::format("{} distinct points; a volume needs at least 4", pts.size()));
  auto impl = std::make_unique<Impl>();
  impl->vertexCount = static_cast<Eigen::Index>(pts.size());
  int dimension = 0;
  if (purpose == Purpose::AlphaShape) {
    impl->built = triangulate<AlphaDt>(pts, insertion == Insertion::Parallel);
    dimension = std::get<Built<AlphaDt>>(impl->built).dt->dimension();
  } else {
    impl->built = triangulate<LeanDt>(pts, insertion == Insertion::Parallel);
    dimension = std::get<Built<LeanDt>>(impl->built).dt->dimension();
  }
  if (dimension < 3)
    return fail(ErrorCode::TooFewElements,
                fmt::format("the {} points lie on a {}: they enclose no volume", pts.size(),
                            dimension == 2   ? "plane"
                            : dimension == 1 ? "line"
                                             : "point"));
  return Delaunay3(std::move(impl));
}

CellComplex Delaunay3::cells() const {
  return std::visit([&](auto& b) { return exportCells(*b.dt, impl_->vertexCount); }, impl_->built);
}

AlphaCells Delaunay3::alphaShape(double alphaRadiusMm) {
  Built<AlphaDt>& b = std::get<Built<AlphaDt>>(impl_->built);
  // CGAL's alpha is the squared radius of the carving ball.
  AlphaShape shape(*b.dt, alphaRadiusMm * alphaRadiusMm);
  AlphaCells out;
  std::vector<std::array<int, 3>> facets;
  for (auto cell = shape.finite_cells_begin(); cell != shape.finite_cells_end(); ++cell) {
    if (shape.classify(cell) != AlphaShape::INTERIOR) continue;
    ++out.interiorCells;
    const K::Point_3 &p0 = cell->vertex(0)->point(), &p1 = cell->vertex(1)->point(),
                     &p2 = cell->vertex(2)->point(), &p3 = cell->vertex(3)->point();
    out.volumeMm3 += std::abs(CGAL::volume(p0, p1, p2, p3));
    for (int k = 0; k < 4; ++k) {
      if (shape.classify(AlphaShape::Facet(cell, k)) != AlphaShape::REGULAR) continue;
      std::array<K::Point_3, 3> p;
      std::array<int, 3> v;
      for (int j = 0; j < 3; ++j) {
        const auto vertex = cell->vertex((k + 1 + j) & 3);
        p[static_cast<size_t>(j)] = vertex->point();
        v[static_cast<size_t>(j)] = vertex->info();
      }
      // Outward: the interior cell's fourth vertex on the negative side.
      if (CGAL::orientation(p[0], p[1], p[2], cell->vertex(k)->point()) == CGAL::POSITIVE)
        std::swap(v[1], v[2]);
      facets.push_back(v);
    }
  }
  out.regularFacets.resize(static_cast<Eigen::Index>(facets.size()), 3);
  for (size_t i = 0; i < facets.size(); ++i)
    out.regularFacets.row(static_cast<Eigen::Index>(i)) << facets[i][0], facets[i][1], facets[i][2];
  return out;
}

}  // namespace exofit::workspace::detail
