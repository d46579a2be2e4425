// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/mesh_repair.h"

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <fmt/format.h>

#include <set>

#include "cgal_mesh.h"

namespace exofit::cadgen {

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using namespace detail;
using FacePairs = std::vector<std::pair<FaceIndex, FaceIndex>>;

FacePairs intersectingPairs(const SurfaceMesh& sm) {
  FacePairs pairs;
  PMP::self_intersections<CGAL::Parallel_if_available_tag>(sm, std::back_inserter(pairs));
  return pairs;
}

// Moves the vertices of the offending faces and their neighbours halfway to the mean of their
// neighbours: a fold of a few voxels unfolds, the rest of the surface stays where it was.
void relaxAround(SurfaceMesh& sm, const std::vector<FaceIndex>& faces) {
  std::set<VertexIndex> involved;
  for (FaceIndex f : faces)
    for (VertexIndex v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      involved.insert(v);
      for (VertexIndex w : CGAL::vertices_around_target(sm.halfedge(v), sm)) involved.insert(w);
    }
  std::vector<std::pair<VertexIndex, Point>> moved;
  for (VertexIndex v : involved) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int n = 0;
    for (VertexIndex w : CGAL::vertices_around_target(sm.halfedge(v), sm)) {
      mean += toEigen(sm.point(w));
      ++n;
    }
    if (n == 0) continue;
    const Eigen::Vector3d p = toEigen(sm.point(v));
    moved.emplace_back(v, toPoint(0.5 * p + 0.5 * mean / n));
  }
  for (const auto& [v, p] : moved) sm.point(v) = p;
}

std::vector<FaceIndex> facesOf(const FacePairs& pairs) {
  std::vector<FaceIndex> faces;
  for (const auto& [a, b] : pairs) faces.insert(faces.end(), {a, b});
  return faces;
}

// Faces turned more than 60° from the area-weighted normal of the faces around them (those
// sharing a vertex): a crumple the mesher leaves where the level set is barely resolved, which
// does not self-intersect but folds over by hundredths of a mm. Its faces' normals are then
// tens of degrees off the surface: a wall measured along one left the wall obliquely (0.45 mm
// in a 9.4 mm boss), a gap ray hit the fold's other side (0.03 mm). A sharp edge of 90° or more
// keeps its faces: across it lies at most half of a face's neighbourhood.
std::vector<FaceIndex> foldedFaces(const SurfaceMesh& sm) {
  auto normalOf = [&](FaceIndex f) {
    const auto h = sm.halfedge(f);
    const Eigen::Vector3d a = toEigen(sm.point(sm.source(h)));
    const Eigen::Vector3d b = toEigen(sm.point(sm.target(h)));
    const Eigen::Vector3d c = toEigen(sm.point(sm.target(sm.next(h))));
    return Eigen::Vector3d((b - a).cross(c - a));  // twice the area
  };
  std::vector<FaceIndex> folded;
  for (FaceIndex f : sm.faces()) {
    const Eigen::Vector3d own = normalOf(f);
    if (own.norm() < 1e-14) continue;
    std::set<FaceIndex> around;
    for (VertexIndex v : CGAL::vertices_around_face(sm.halfedge(f), sm))
      for (FaceIndex g : CGAL::faces_around_target(sm.halfedge(v), sm))
        if (g != f && g != SurfaceMesh::null_face()) around.insert(g);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (FaceIndex g : around) mean += normalOf(g);
    if (mean.norm() < 1e-14) continue;
    if (own.dot(mean) < 0.5 * own.norm() * mean.norm()) folded.push_back(f);
  }
  return folded;
}

long long removeSmallComponents(SurfaceMesh& sm) {
  auto componentOf = sm.add_property_map<FaceIndex, std::size_t>("f:cc", 0).first;
  const std::size_t count = PMP::connected_components(sm, componentOf);
  if (count <= 1) {
    sm.remove_property_map(componentOf);
    return 0;
  }
  std::vector<std::size_t> size(count, 0);
  for (FaceIndex f : sm.faces()) ++size[componentOf[f]];
  const std::size_t largest = *std::max_element(size.begin(), size.end());
  std::vector<std::size_t> drop;
  for (std::size_t c = 0; c < count; ++c)
    if (100 * size[c] < largest) drop.push_back(c);
  if (!drop.empty()) PMP::remove_connected_components(sm, drop, componentOf);
  sm.remove_property_map(componentOf);
  return static_cast<long long>(drop.size());
}

}  // namespace

Result<Mesh> repairSolid(const Mesh& mesh, const RepairOptions& options, RepairReport* out) {
  RepairReport r;
  r.facesIn = mesh.faceCount();
  // Fast path: the mesher's output is usually a clean, consistently oriented manifold already.
  std::optional<SurfaceMesh> direct = toSurfaceMesh(mesh);
  SurfaceMesh sm;
  if (direct && CGAL::is_closed(*direct)) {
    sm = std::move(*direct);
  } else {
    std::vector<Point> points;
    std::vector<std::vector<std::size_t>> polygons;
    toSoup(mesh, points, polygons);
    const std::size_t before = polygons.size();
    PMP::repair_polygon_soup(points, polygons);
    r.degenerateOrDuplicateRemoved = static_cast<long long>(before - polygons.size());
    if (polygons.size() < 4)
      return fail(ErrorCode::TooFewElements,
                  fmt::format("only {} valid triangles remain after clean-up", polygons.size()));
    PMP::orient_polygon_soup(points, polygons);
    PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
    r.nonManifoldVerticesSplit = static_cast<long long>(PMP::duplicate_non_manifold_vertices(sm));
  }
  const std::size_t facesBefore = sm.number_of_faces();
  PMP::remove_degenerate_faces(sm);
  r.degenerateOrDuplicateRemoved += static_cast<long long>(facesBefore - sm.number_of_faces());
  r.smallComponentsRemoved = removeSmallComponents(sm);
  sm.collect_garbage();

  std::vector<FaceIndex> folded = foldedFaces(sm);
  r.foldedFacesFound = static_cast<long long>(folded.size());
  for (int round = 0; round < options.smoothingRounds && !folded.empty(); ++round) {
    relaxAround(sm, folded);
    folded = foldedFaces(sm);
  }
  r.foldedFacesLeft = static_cast<long long>(folded.size());

  FacePairs pairs = intersectingPairs(sm);
  r.selfIntersectionsFound = static_cast<long long>(pairs.size());
  for (int round = 0; round < options.smoothingRounds && !pairs.empty(); ++round) {
    relaxAround(sm, facesOf(pairs));
    pairs = intersectingPairs(sm);
    r.smoothingRoundsUsed = round + 1;
  }
  if (!pairs.empty() && options.allowRemoveAndRefill) {
    PMP::experimental::remove_self_intersections(sm, CGAL::parameters::preserve_genus(false));
    sm.collect_garbage();
    r.removedAndRefilled = true;
    pairs = intersectingPairs(sm);
  }
  r.selfIntersectionsLeft = static_cast<long long>(pairs.size());
  if (out) *out = r;
  if (!pairs.empty()) {
    const Eigen::Vector3d at = toEigen(sm.point(sm.target(sm.halfedge(pairs.front().first))));
    return fail(ErrorCode::ProcessingFailed,
                fmt::format("{} self-intersecting face pairs remain after repair (first near "
                            "{:.1f}, {:.1f}, {:.1f} mm)",
                            pairs.size(), at.x(), at.y(), at.z()));
  }
  if (CGAL::is_closed(sm) && !PMP::is_outward_oriented(sm)) {
    PMP::reverse_face_orientations(sm);
    r.reoriented = true;
  }
  Mesh result = fromSurfaceMesh(sm);
  r.facesOut = result.faceCount();
  if (out) *out = r;
  if (result.faceCount() < 4)
    return fail(ErrorCode::TooFewElements, "nothing is left of the mesh after repair");
  return result;
}

}  // namespace exofit::cadgen
