// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/skin_surface.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/alpha_wrap_3.h>
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <thread>
#include <unordered_map>

#include "cgal_mesh.h"

namespace exofit::cadgen {

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using namespace detail;
using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
using Halfedge = SurfaceMesh::Halfedge_index;

std::uint64_t edgeKey(int a, int b) {
  return (std::uint64_t(std::min(a, b)) << 32) | std::uint32_t(std::max(a, b));
}

double angleAt(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
  const Eigen::Vector3d u = (q - p).normalized(), v = (r - p).normalized();
  return std::acos(std::clamp(u.dot(v), -1.0, 1.0));
}

double rimLength(const SurfaceMesh& sm, Halfedge h) {
  double length = 0.0;
  for (Halfedge e : CGAL::halfedges_around_face(h, sm))
    length += std::sqrt(CGAL::squared_distance(sm.point(sm.source(e)), sm.point(sm.target(e))));
  return length;
}

// Drops pieces with less area than `fraction` × the largest piece's area.
int dropSmallPieces(SurfaceMesh& sm, double fraction) {
  auto piece = sm.add_property_map<FaceIndex, std::size_t>("f:piece", 0).first;
  const std::size_t count = PMP::connected_components(sm, piece);
  int dropped = 0;
  if (count > 1) {
    std::vector<double> area(count, 0.0);
    for (FaceIndex f : sm.faces()) area[piece[f]] += PMP::face_area(f, sm);
    const double largest = *std::max_element(area.begin(), area.end());
    std::vector<std::size_t> drop;
    for (std::size_t c = 0; c < count; ++c)
      if (area[c] < fraction * largest) drop.push_back(c);
    if (!drop.empty()) PMP::remove_connected_components(sm, drop, piece);
    dropped = static_cast<int>(drop.size());
  }
  sm.remove_property_map(piece);
  sm.collect_garbage();
  return dropped;
}

bool isValidSolid(const SurfaceMesh& sm) {
  return CGAL::is_closed(sm) && !sm.is_empty() &&
         !PMP::does_self_intersect<CGAL::Parallel_if_available_tag>(sm);
}

// Fills every hole: faired (tangent-continuous) when the rim is short enough, refined only when
// longer (crop edges of the torso and the other shoulder, far from any part).
void fillHoles(SurfaceMesh& sm, const SkinSurfaceOptions& o, SkinReport& r) {
  std::vector<Halfedge> rims;
  PMP::extract_boundary_cycles(sm, std::back_inserter(rims));
  for (Halfedge h : rims) {
    const double length = rimLength(sm, h);
    std::vector<FaceIndex> faces;
    std::vector<VertexIndex> vertices;
    bool ok = false;
    if (length <= o.fairRimMaxMm)
      ok = std::get<0>(PMP::triangulate_refine_and_fair_hole(
          sm, h, std::back_inserter(faces), std::back_inserter(vertices),
          CGAL::parameters::fairing_continuity(1)));
    if (!ok) {
      faces.clear();
      vertices.clear();
      PMP::triangulate_and_refine_hole(sm, h, std::back_inserter(faces),
                                       std::back_inserter(vertices));
      ok = !faces.empty();
    }
    if (ok) {
      ++r.holesFilled;
      r.filledRimMm += length;
    }
  }
}

SurfaceMesh wrap(const SurfaceMesh& sm, const SkinSurfaceOptions& o) {
  std::vector<Point> points(sm.points().begin(), sm.points().end());
  std::vector<std::array<std::size_t, 3>> faces;
  for (FaceIndex f : sm.faces()) {
    std::array<std::size_t, 3> t{};
    int k = 0;
    for (VertexIndex v : CGAL::vertices_around_face(sm.halfedge(f), sm))
      if (k < 3) t[k++] = v.idx();
    faces.push_back(t);
  }
  SurfaceMesh out;
  CGAL::alpha_wrap_3(points, faces, o.alphaRadiusMm, o.wrapOffsetMm, out);
  return out;
}

}  // namespace

struct SkinSurface::Impl {
  Mesh mesh;
  std::vector<Triangle> triangles;
  Tree tree;
  std::vector<Eigen::Vector3d> faceNormal, vertexNormal;
  std::unordered_map<std::uint64_t, Eigen::Vector3d> edgeNormal;
  SkinReport report;
  std::unique_ptr<SkinNodeStore> nodes = std::make_unique<SkinNodeStore>();

  void build() {
    const std::size_t nf = static_cast<std::size_t>(mesh.faceCount());
    triangles.clear();
    triangles.reserve(nf);
    for (std::size_t f = 0; f < nf; ++f) {
      const Eigen::Index i = static_cast<Eigen::Index>(f);
      triangles.emplace_back(toPoint(mesh.vertices.row(mesh.faces(i, 0))),
                             toPoint(mesh.vertices.row(mesh.faces(i, 1))),
                             toPoint(mesh.vertices.row(mesh.faces(i, 2))));
    }
    // The tree (about half a second for a wrapped body) is built on a second thread while the
    // pseudo-normals are summed here, in the same order as ever, so both come out as before.
    std::exception_ptr treeFailure;
    std::jthread treeBuild([this, &treeFailure] {
      try {
        tree.insert(triangles.begin(), triangles.end());
        tree.build();
        tree.accelerate_distance_queries();
      } catch (...) {
        treeFailure = std::current_exception();
      }
    });
    faceNormal.assign(nf, Eigen::Vector3d::Zero());
    vertexNormal.assign(static_cast<std::size_t>(mesh.vertexCount()), Eigen::Vector3d::Zero());
    edgeNormal.reserve(3 * nf / 2);
    for (std::size_t f = 0; f < nf; ++f) {
      const Eigen::Index i = static_cast<Eigen::Index>(f);
      const int ia = mesh.faces(i, 0), ib = mesh.faces(i, 1), ic = mesh.faces(i, 2);
      const Eigen::Vector3d a = mesh.vertices.row(ia), b = mesh.vertices.row(ib),
                            c = mesh.vertices.row(ic);
      const Eigen::Vector3d n = (b - a).cross(c - a);
      const double len = n.norm();
      if (len <= 0.0) continue;
      faceNormal[f] = n / len;
      // Angle-weighted pseudo-normals (Bærentzen & Aanæs 2005) make the sign of the distance
      // exact whichever feature (face, edge, vertex) holds the closest point.
      vertexNormal[std::size_t(ia)] += angleAt(a, b, c) * faceNormal[f];
      vertexNormal[std::size_t(ib)] += angleAt(b, c, a) * faceNormal[f];
      vertexNormal[std::size_t(ic)] += angleAt(c, a, b) * faceNormal[f];
      // try_emplace with an explicit zero: a default-constructed Eigen vector is uninitialised.
      for (auto [p, q] : {std::pair{ia, ib}, std::pair{ib, ic}, std::pair{ic, ia}})
        edgeNormal.try_emplace(edgeKey(p, q), Eigen::Vector3d::Zero()).first->second +=
            faceNormal[f];
    }
    treeBuild.join();
    if (treeFailure) std::rethrow_exception(treeFailure);
    report.faces = mesh.faceCount();
  }

  std::pair<Eigen::Vector3d, Eigen::Vector3d> closestWithNormal(const Eigen::Vector3d& p) const {
    const auto [point, id] = tree.closest_point_and_primitive(toPoint(p));
    const std::size_t f = static_cast<std::size_t>(id - triangles.begin());
    const Eigen::Vector3d q = toEigen(point);
    const Eigen::Index i = static_cast<Eigen::Index>(f);
    const int ia = mesh.faces(i, 0), ib = mesh.faces(i, 1), ic = mesh.faces(i, 2);
    const Eigen::Vector3d a = mesh.vertices.row(ia), b = mesh.vertices.row(ib),
                          c = mesh.vertices.row(ic);
    const Eigen::Vector3d v0 = b - a, v1 = c - a, v2 = q - a;
    const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1);
    const double d20 = v2.dot(v0), d21 = v2.dot(v1);
    const double denom = d00 * d11 - d01 * d01;
    if (denom <= 0.0) return {q, faceNormal[f]};
    const double wb = (d11 * d20 - d01 * d21) / denom, wc = (d00 * d21 - d01 * d20) / denom;
    const double wa = 1.0 - wb - wc;
    constexpr double eps = 1e-7;
    const bool za = wa < eps, zb = wb < eps, zc = wc < eps;
    const int zeros = za + zb + zc;
    if (zeros == 0) return {q, faceNormal[f]};
    if (zeros >= 2) {
      const int v = !za ? ia : (!zb ? ib : ic);
      return {q, vertexNormal[std::size_t(v)]};
    }
    const std::uint64_t key = za ? edgeKey(ib, ic) : (zb ? edgeKey(ic, ia) : edgeKey(ia, ib));
    const auto it = edgeNormal.find(key);
    return {q, it == edgeNormal.end() ? faceNormal[f] : it->second};
  }
};

SkinSurface::SkinSurface(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SkinSurface::~SkinSurface() = default;
SkinSurface::SkinSurface(SkinSurface&&) noexcept = default;
SkinSurface& SkinSurface::operator=(SkinSurface&&) noexcept = default;

double SkinSurface::signedDistanceMm(const Eigen::Vector3d& p) const {
  const auto [q, n] = impl_->closestWithNormal(p);
  const Eigen::Vector3d d = p - q;
  const double dist = d.norm();
  return d.dot(n) < 0.0 ? -dist : dist;
}

std::pair<double, Eigen::Vector3d> SkinSurface::signedDistanceAndClosestMm(
    const Eigen::Vector3d& p) const {
  const auto [q, n] = impl_->closestWithNormal(p);
  const Eigen::Vector3d d = p - q;
  const double dist = d.norm();
  return {d.dot(n) < 0.0 ? -dist : dist, q};
}

Eigen::Vector3d SkinSurface::closestPointMm(const Eigen::Vector3d& p) const {
  return toEigen(impl_->tree.closest_point(toPoint(p)));
}

std::optional<double> SkinSurface::rayHitMm(const Eigen::Vector3d& origin,
                                            const Eigen::Vector3d& direction) const {
  const Kernel::Ray_3 ray(toPoint(origin), Vector(direction.x(), direction.y(), direction.z()));
  const auto hit = impl_->tree.first_intersection(ray);
  if (!hit) return std::nullopt;
  if (const Point* p = boost::get<Point>(&hit->first)) return (toEigen(*p) - origin).norm();
  if (const Kernel::Segment_3* s = boost::get<Kernel::Segment_3>(&hit->first))
    return (toEigen(s->source()) - origin).norm();
  return std::nullopt;
}

const Mesh& SkinSurface::mesh() const { return impl_->mesh; }
const SkinReport& SkinSurface::report() const { return impl_->report; }
SkinNodeStore& SkinSurface::nodes() const { return *impl_->nodes; }

Result<SkinSurface> buildSkinSurface(const Mesh& scan, const SkinSurfaceOptions& o) {
  if (scan.faceCount() < 4)
    return fail(ErrorCode::TooFewElements,
                fmt::format("the scan has {} faces; a skin needs a surface", scan.faceCount()));
  auto impl = std::make_unique<SkinSurface::Impl>();
  SkinReport& r = impl->report;
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  toSoup(scan, points, polygons);
  PMP::repair_polygon_soup(points, polygons);
  PMP::orient_polygon_soup(points, polygons);
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
  PMP::duplicate_non_manifold_vertices(sm);
  r.piecesDropped = dropSmallPieces(sm, o.minPieceAreaFraction);
  if (sm.number_of_faces() < 4)
    return fail(ErrorCode::TooFewElements, "nothing of the scan is left after clean-up");

  // The holes are filled whatever the closure: the wrap needs a closed input too, or its ball
  // goes through a hole and wraps both sides of the open scan into a sheet (found 2026-12-24:
  // `--skin wrap` on subject_c gave a skin on which 7 of 9 parts failed, in 395 s).
  if (CGAL::is_closed(sm)) {
    r.method = "closed scan";
  } else {
    fillHoles(sm, o, r);
    r.method = "holes filled";
  }
  bool valid = false;
  if (o.closure != SkinClosure::AlphaWrap) {
    valid = isValidSolid(sm);
    const bool repair = o.closure == SkinClosure::FillFirst || o.closure == SkinClosure::FillHoles;
    if (!valid && CGAL::is_closed(sm) && repair) {
      // A scan crosses itself in a few places (overlapping views), and a filled crop edge can
      // pass through the skin beside it; both are local. CGAL removes the crossing faces and
      // refills them by patches, so everywhere else the skin stays the scan itself.
      SurfaceMesh repaired = sm;
      std::vector<std::pair<FaceIndex, FaceIndex>> crossings;
      PMP::self_intersections<CGAL::Parallel_if_available_tag>(repaired,
                                                               std::back_inserter(crossings));
      PMP::experimental::remove_self_intersections(repaired,
                                                   CGAL::parameters::preserve_genus(false));
      if (isValidSolid(repaired)) {
        valid = true;
        sm = std::move(repaired);
        r.crossingsRepaired = static_cast<int>(crossings.size());
        r.method += fmt::format(", {} crossing face pair{} repaired", r.crossingsRepaired,
                                r.crossingsRepaired == 1 ? "" : "s");
      }
    }
    if (!valid && o.closure == SkinClosure::FillHoles)
      return fail(
          ErrorCode::ProcessingFailed,
          fmt::format("filling {} holes left {}: use the alpha wrap (--skin wrap)", r.holesFilled,
                      CGAL::is_closed(sm) ? "a self-intersecting surface" : "the surface open"));
  }
  if (!valid) {
    SurfaceMesh wrapped = wrap(sm, o);
    if (wrapped.is_empty() || !CGAL::is_closed(wrapped))
      return fail(ErrorCode::ProcessingFailed,
                  fmt::format("the alpha wrap (radius {} mm, offset {} mm) gave no closed surface",
                              o.alphaRadiusMm, o.wrapOffsetMm));
    sm = std::move(wrapped);
    r.method =
        fmt::format("alpha wrap (radius {} mm, offset {} mm)", o.alphaRadiusMm, o.wrapOffsetMm);
  }
  if (!PMP::is_outward_oriented(sm)) PMP::reverse_face_orientations(sm);
  impl->mesh = fromSurfaceMesh(sm);
  impl->build();

  // How far the closed skin lies from the scan where the scan had skin.
  const long long nv = scan.vertexCount();
  const long long step = std::max<long long>(1, nv / std::max<long long>(1, o.deviationSamples));
  std::vector<double> deviation(static_cast<std::size_t>((nv + step - 1) / step), 0.0);
  const SkinSurface::Impl& skin = *impl;
  tbb::parallel_for(std::size_t(0), deviation.size(), [&](std::size_t k) {
    const Eigen::Vector3d p = scan.vertices.row(static_cast<Eigen::Index>(k) * step);
    deviation[k] = (toEigen(skin.tree.closest_point(toPoint(p))) - p).norm();
  });
  if (!deviation.empty()) {
    std::sort(deviation.begin(), deviation.end());
    r.deviationP95Mm = deviation[std::size_t(0.95 * double(deviation.size() - 1))];
    r.deviationMaxMm = deviation.back();
  }
  return SkinSurface(std::move(impl));
}

Result<SkinSurface> skinSurfaceFromClosedMesh(Mesh closed, SkinReport report) {
  if (closed.faceCount() < 4)
    return fail(
        ErrorCode::InvalidArgument,
        fmt::format("a closed skin needs at least 4 faces; this one has {}", closed.faceCount()));
  if (closed.faces.minCoeff() < 0 || closed.faces.maxCoeff() >= closed.vertexCount())
    return fail(
        ErrorCode::InvalidArgument,
        fmt::format("a face of the skin names a vertex outside 0…{}", closed.vertexCount() - 1));
  auto impl = std::make_unique<SkinSurface::Impl>();
  impl->mesh = std::move(closed);
  impl->report = std::move(report);
  impl->build();
  return SkinSurface(std::move(impl));
}

}  // namespace exofit::cadgen
