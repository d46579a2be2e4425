// SPDX-License-Identifier: GPL-3.0-or-later
// CGAL Polygon Mesh Processing (corefinement, self-intersection test) and the 3D alpha wrap:
// the second and last translation unit of workspace that includes CGAL headers.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>
#include <fmt/format.h>

#include <array>
#include <vector>

#include "exofit/core/mesh_validation.h"
#include "exofit/workspace/intersection.h"

namespace exofit::workspace {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

// Our mesh as a CGAL halfedge mesh; nullopt when a face cannot be added (non-manifold).
std::optional<SurfaceMesh> toSurfaceMesh(const Mesh& m) {
  SurfaceMesh s;
  std::vector<SurfaceMesh::Vertex_index> v;
  v.reserve(static_cast<size_t>(m.vertices.rows()));
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
    v.push_back(s.add_vertex(K::Point_3(m.vertices(i, 0), m.vertices(i, 1), m.vertices(i, 2))));
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
    const auto face =
        s.add_face(v[static_cast<size_t>(m.faces(f, 0))], v[static_cast<size_t>(m.faces(f, 1))],
                   v[static_cast<size_t>(m.faces(f, 2))]);
    if (face == SurfaceMesh::null_face()) return std::nullopt;
  }
  return s;
}

Mesh fromSurfaceMesh(const SurfaceMesh& s) {
  Mesh m;
  m.vertices.resize(static_cast<Eigen::Index>(s.number_of_vertices()), 3);
  std::vector<int> index(s.num_vertices(), -1);
  int next = 0;
  for (const auto v : s.vertices()) {
    const K::Point_3& p = s.point(v);
    index[v.idx()] = next;
    m.vertices.row(next++) << p.x(), p.y(), p.z();
  }
  m.faces.resize(static_cast<Eigen::Index>(s.number_of_faces()), 3);
  Eigen::Index f = 0;
  for (const auto face : s.faces()) {
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(s.halfedge(face), s))
      if (k < 3) m.faces(f, k++) = index[v.idx()];
    ++f;
  }
  return m;
}

}  // namespace

std::string SolidCheck::problem() const {
  if (!closed) return "the surface is open (it has boundary edges)";
  if (!manifold) return "the surface is not manifold";
  if (selfIntersecting) return "the surface intersects itself";
  if (!outward) return "the surface is oriented inward or encloses no volume";
  return "";
}

SolidCheck checkSolid(const Mesh& surface) {
  SolidCheck c;
  const ValidationReport r = validateMesh(surface);
  c.closed = r.boundaryEdges == 0 && r.faceCount > 0;
  c.manifold = r.nonManifoldEdges == 0 && r.nonManifoldVertices == 0;
  c.volumeMm3 = c.closed ? signedVolume(surface) : 0.0;
  c.outward = r.orientationConsistent && c.volumeMm3 > 0.0;
  if (c.closed && c.manifold) {
    const std::optional<SurfaceMesh> s = toSurfaceMesh(surface);
    c.selfIntersecting = !s || PMP::does_self_intersect(*s);
  }
  return c;
}

Result<SolidIntersection> intersectSolids(const Mesh& a, const Mesh& b) {
  for (const auto& [mesh, name] : {std::pair{&a, "first"}, std::pair{&b, "second"}}) {
    const SolidCheck c = checkSolid(*mesh);
    if (!c.usable())
      return fail(ErrorCode::NonManifoldInput,
                  fmt::format("the {} solid cannot be intersected exactly: {}; wrap it first "
                              "(a watertight alpha wrap)",
                              name, c.problem()));
  }
  std::optional<SurfaceMesh> sa = toSurfaceMesh(a), sb = toSurfaceMesh(b);
  if (!sa || !sb) return fail(ErrorCode::NonManifoldInput, "a solid is not a manifold mesh");
  SurfaceMesh out;
  bool ok = false;
  try {
    ok = PMP::corefine_and_compute_intersection(*sa, *sb, out);
  } catch (const std::exception& e) {
    return fail(ErrorCode::ProcessingFailed, fmt::format("corefinement failed: {}", e.what()));
  }
  if (!ok)
    return fail(ErrorCode::ProcessingFailed,
                "corefinement could not build a manifold intersection (the solids touch along "
                "an edge or a vertex); compare with the column estimate");
  SolidIntersection result;
  if (out.number_of_faces() == 0) return result;
  result.volumeMm3 = CGAL::to_double(PMP::volume(out));
  result.surface = fromSurfaceMesh(out);
  return result;
}

Result<Mesh> wrapSolid(const Mesh& surface, const WrapOptions& o) {
  if (surface.faces.rows() == 0) return fail(ErrorCode::TooFewElements, "nothing to wrap");
  const double diagonal = boundingBox(surface.vertices).diagonal().norm();
  const double alpha = o.alphaMm > 0.0 ? o.alphaMm : diagonal / 100.0;
  const double offset = o.offsetMm > 0.0 ? o.offsetMm : alpha / 30.0;
  std::vector<K::Point_3> points;
  points.reserve(static_cast<size_t>(surface.vertices.rows()));
  for (Eigen::Index i = 0; i < surface.vertices.rows(); ++i)
    points.emplace_back(surface.vertices(i, 0), surface.vertices(i, 1), surface.vertices(i, 2));
  std::vector<std::array<size_t, 3>> faces;
  faces.reserve(static_cast<size_t>(surface.faces.rows()));
  for (Eigen::Index f = 0; f < surface.faces.rows(); ++f)
    faces.push_back({static_cast<size_t>(surface.faces(f, 0)),
                     static_cast<size_t>(surface.faces(f, 1)),
                     static_cast<size_t>(surface.faces(f, 2))});
  SurfaceMesh wrap;
  try {
    CGAL::alpha_wrap_3(points, faces, alpha, offset, wrap);
  } catch (const std::exception& e) {
    return fail(ErrorCode::ProcessingFailed, fmt::format("alpha wrap failed: {}", e.what()));
  }
  if (wrap.number_of_faces() == 0)
    return fail(ErrorCode::ProcessingFailed, "alpha wrap produced no surface");
  return fromSurfaceMesh(wrap);
}

}  // namespace exofit::workspace
