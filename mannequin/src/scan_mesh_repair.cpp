// SPDX-License-Identifier: GPL-3.0-or-later
// The only translation unit of the scan simulator that includes CGAL's mesh processing.
#include "scan_mesh_repair.h"

#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <map>

namespace exofit::mannequin::detail {

namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;
}  // namespace

Mesh repairScanMesh(const Mesh& soup, double minPieceAreaFraction, double maxFilledPerimeterMm,
                    ScanRepairReport& report) {
  std::vector<Point> points;
  points.reserve(static_cast<size_t>(soup.vertexCount()));
  for (Eigen::Index v = 0; v < soup.vertexCount(); ++v)
    points.emplace_back(soup.vertices(v, 0), soup.vertices(v, 1), soup.vertices(v, 2));
  std::vector<std::array<size_t, 3>> polygons;
  polygons.reserve(static_cast<size_t>(soup.faceCount()));
  for (Eigen::Index f = 0; f < soup.faceCount(); ++f) {
    const auto a = static_cast<size_t>(soup.faces(f, 0));
    const auto b = static_cast<size_t>(soup.faces(f, 1));
    const auto c = static_cast<size_t>(soup.faces(f, 2));
    if (a == b || b == c || a == c || CGAL::collinear(points[a], points[b], points[c])) {
      ++report.droppedDegenerateFaces;
      continue;
    }
    polygons.push_back({a, b, c});
  }
  const size_t pointsBefore = points.size();
  // The soup comes consistently oriented from the level set, so orient_polygon_soup only has to
  // split non-manifold edges and vertices; it keeps the orientation of every manifold patch.
  PMP::orient_polygon_soup(points, polygons);
  report.duplicatedVertices = static_cast<long long>(points.size() - pointsBefore);
  SurfaceMesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);

  auto component = mesh.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:piece", 0).first;
  const std::size_t pieceCount = PMP::connected_components(mesh, component);
  std::vector<double> area(pieceCount, 0.0);
  for (const auto f : mesh.faces()) area[component[f]] += PMP::face_area(f, mesh);
  const double largest = area.empty() ? 0.0 : *std::max_element(area.begin(), area.end());
  std::vector<std::size_t> keep;
  for (std::size_t c = 0; c < pieceCount; ++c)
    if (area[c] >= minPieceAreaFraction * largest) keep.push_back(c);
  const auto facesBefore = static_cast<long long>(mesh.number_of_faces());
  PMP::keep_connected_components(mesh, keep, component);
  mesh.collect_garbage();
  report.debrisFaces = facesBefore - static_cast<long long>(mesh.number_of_faces());
  report.pieces = static_cast<int>(keep.size());

  // Pinholes: a cell here and there whose corners no view observed, where neighbouring views
  // graze the surface. Scanner software closes them; holes where the scanner saw nothing are far
  // larger and stay open.
  std::vector<SurfaceMesh::Halfedge_index> rims;
  PMP::extract_boundary_cycles(mesh, std::back_inserter(rims));
  for (const auto rim : rims) {
    double perimeter = 0.0;
    for (const auto h : CGAL::halfedges_around_face(rim, mesh))
      perimeter +=
          std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(h)), mesh.point(mesh.target(h))));
    if (perimeter >= maxFilledPerimeterMm) continue;
    std::vector<SurfaceMesh::Face_index> patch;
    std::vector<SurfaceMesh::Vertex_index> added;
    PMP::triangulate_and_refine_hole(mesh, rim, std::back_inserter(patch),
                                     std::back_inserter(added));
    if (!patch.empty()) ++report.filledHoles;
  }
  mesh.collect_garbage();

  Mesh out;
  out.vertices.resize(static_cast<Eigen::Index>(mesh.number_of_vertices()), 3);
  for (const auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    out.vertices.row(static_cast<Eigen::Index>(v.idx())) << p.x(), p.y(), p.z();
  }
  out.faces.resize(static_cast<Eigen::Index>(mesh.number_of_faces()), 3);
  for (const auto f : mesh.faces()) {
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      out.faces(static_cast<Eigen::Index>(f.idx()), k++) = static_cast<int>(v.idx());
  }
  return out;
}

}  // namespace exofit::mannequin::detail
