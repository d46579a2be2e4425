// SPDX-License-Identifier: GPL-3.0-or-later
// CGAL's side of the module edge: the kernel and mesh types cadgen uses internally and the
// conversions from and to exofit::Mesh. Included only by cadgen's CGAL translation units.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <optional>
#include <vector>

#include "exofit/core/mesh.h"

namespace exofit::cadgen::detail {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using VertexIndex = SurfaceMesh::Vertex_index;
using FaceIndex = SurfaceMesh::Face_index;

inline Point toPoint(const Eigen::Vector3d& p) { return Point(p.x(), p.y(), p.z()); }
inline Eigen::Vector3d toEigen(const Point& p) { return {p.x(), p.y(), p.z()}; }
inline Eigen::Vector3d toEigen(const Vector& v) { return {v.x(), v.y(), v.z()}; }

// The mesh's points and triangles as a polygon soup.
inline void toSoup(const Mesh& mesh, std::vector<Point>& points,
                   std::vector<std::vector<std::size_t>>& polygons) {
  points.resize(static_cast<std::size_t>(mesh.vertexCount()));
  for (Eigen::Index i = 0; i < mesh.vertexCount(); ++i)
    points[static_cast<std::size_t>(i)] = toPoint(mesh.vertices.row(i).transpose());
  polygons.resize(static_cast<std::size_t>(mesh.faceCount()));
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f)
    polygons[static_cast<std::size_t>(f)] = {static_cast<std::size_t>(mesh.faces(f, 0)),
                                             static_cast<std::size_t>(mesh.faces(f, 1)),
                                             static_cast<std::size_t>(mesh.faces(f, 2))};
}

// The mesh as a Surface_mesh with the same vertices and faces, or nullopt when its topology
// does not fit a half-edge structure (non-manifold edges, inconsistent orientation).
inline std::optional<SurfaceMesh> toSurfaceMesh(const Mesh& mesh) {
  SurfaceMesh sm;
  sm.reserve(static_cast<SurfaceMesh::size_type>(mesh.vertexCount()),
             static_cast<SurfaceMesh::size_type>(3 * mesh.faceCount() / 2),
             static_cast<SurfaceMesh::size_type>(mesh.faceCount()));
  for (Eigen::Index i = 0; i < mesh.vertexCount(); ++i)
    sm.add_vertex(toPoint(mesh.vertices.row(i).transpose()));
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    const FaceIndex added = sm.add_face(VertexIndex(static_cast<std::uint32_t>(mesh.faces(f, 0))),
                                        VertexIndex(static_cast<std::uint32_t>(mesh.faces(f, 1))),
                                        VertexIndex(static_cast<std::uint32_t>(mesh.faces(f, 2))));
    if (added == SurfaceMesh::null_face()) return std::nullopt;
  }
  return sm;
}

// A Surface_mesh (triangles only, possibly with removed elements) as an exofit::Mesh.
inline Mesh fromSurfaceMesh(const SurfaceMesh& sm) {
  Mesh mesh = {};
  std::vector<std::uint32_t> index(sm.num_vertices(), 0);
  mesh.vertices.resize(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
  Eigen::Index next = 0;
  for (VertexIndex v : sm.vertices()) {
    index[v.idx()] = static_cast<std::uint32_t>(next);
    mesh.vertices.row(next++) = toEigen(sm.point(v)).transpose();
  }
  mesh.faces.resize(static_cast<Eigen::Index>(sm.number_of_faces()), 3);
  Eigen::Index row = 0;
  for (FaceIndex f : sm.faces()) {
    int k = 0;
    for (VertexIndex v : CGAL::vertices_around_face(sm.halfedge(f), sm))
      if (k < 3) mesh.faces(row, k++) = static_cast<int>(index[v.idx()]);
    ++row;
  }
  return mesh;
}

}  // namespace exofit::cadgen::detail
