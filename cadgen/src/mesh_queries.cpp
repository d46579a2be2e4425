// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/mesh_queries.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "cgal_mesh.h"

namespace exofit::cadgen {

namespace {

using namespace detail;
using Triangle = Kernel::Triangle_3;
using Ray = Kernel::Ray_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

std::vector<Triangle> trianglesOf(const Mesh& mesh, const Rigid3& placement = Rigid3::Identity()) {
  std::vector<Triangle> out;
  out.reserve(static_cast<std::size_t>(mesh.faceCount()));
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    const Eigen::Vector3d a = placement * Eigen::Vector3d(mesh.vertices.row(mesh.faces(f, 0)));
    const Eigen::Vector3d b = placement * Eigen::Vector3d(mesh.vertices.row(mesh.faces(f, 1)));
    const Eigen::Vector3d c = placement * Eigen::Vector3d(mesh.vertices.row(mesh.faces(f, 2)));
    out.emplace_back(toPoint(a), toPoint(b), toPoint(c));
  }
  return out;
}

// Distance from `from` along `direction` to the first triangle other than `self`, or +inf.
double rayLength(const Tree& tree, const TriangleIterator first, std::size_t self,
                 const Eigen::Vector3d& from, const Eigen::Vector3d& direction) {
  const Ray ray(toPoint(from), Vector(direction.x(), direction.y(), direction.z()));
  const TriangleIterator own = first + static_cast<std::ptrdiff_t>(self);
  const auto hit =
      tree.first_intersection(ray, [&](const TriangleIterator& id) { return id == own; });
  if (!hit) return std::numeric_limits<double>::infinity();
  if (const Point* p = boost::get<Point>(&hit->first)) return (toEigen(*p) - from).norm();
  if (const Kernel::Segment_3* s = boost::get<Kernel::Segment_3>(&hit->first))
    return std::min((toEigen(s->source()) - from).norm(), (toEigen(s->target()) - from).norm());
  return std::numeric_limits<double>::infinity();
}

// The faces at each vertex (compressed rows): faces start[v] … start[v + 1] − 1 of `faces`.
struct VertexFaces {
  std::vector<int> start;
  std::vector<int> faces;
};

VertexFaces vertexFacesOf(const Mesh& mesh) {
  VertexFaces out;
  out.start.assign(static_cast<std::size_t>(mesh.vertexCount()) + 1, 0);
  for (Eigen::Index i = 0; i < mesh.faceCount(); ++i)
    for (int k = 0; k < 3; ++k) ++out.start[static_cast<std::size_t>(mesh.faces(i, k)) + 1];
  for (std::size_t v = 0; v + 1 < out.start.size(); ++v) out.start[v + 1] += out.start[v];
  out.faces.resize(static_cast<std::size_t>(out.start.back()));
  std::vector<int> filled(out.start.begin(), out.start.end() - 1);
  for (Eigen::Index i = 0; i < mesh.faceCount(); ++i)
    for (int k = 0; k < 3; ++k)
      out.faces[static_cast<std::size_t>(filled[static_cast<std::size_t>(mesh.faces(i, k))]++)] =
          static_cast<int>(i);
  return out;
}

// wallsConfirmedByNeighbours with the vertex → faces table already built.
std::vector<double> confirmedWalls(const Mesh& mesh, const VertexFaces& at,
                                   const std::vector<double>& wallMm) {
  const std::size_t n = static_cast<std::size_t>(mesh.faceCount());
  std::vector<double> out(n, std::numeric_limits<double>::infinity());
  // A thin reading confirmed by a neighbour: f's wall, unless every face sharing a vertex with
  // f measures thicker, then the thinnest of them. One face where the surface creases (a boss's
  // foot, a slot's corner: normals turning by 30–120° within half a millimetre) can measure a
  // few hundredths of a mm under the wall around it, a ray along an ill-defined normal
  // (subject_a's inner ring: one face of 0.012 mm² at 2.95 mm among neighbours ≥ 3.24 mm,
  // subject_c's back plate one of 0.17 mm² at 2.96 mm among ≥ 3.36; both modelled at 3.6 mm). A
  // wall that is really thin is thin at its neighbours too, a notch along a line included
  // (subject_a's shoulder link: 9 faces under 3 mm, 8 with a thin neighbour, 2.34 mm; an
  // area-weighted median over the neighbours, tried first, passed it at 3.09 mm).
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t f) {
    if (!std::isfinite(wallMm[f])) return;
    const Eigen::Index i = static_cast<Eigen::Index>(f);
    double neighbour = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const std::size_t v = static_cast<std::size_t>(mesh.faces(i, k));
      for (int j = at.start[v]; j < at.start[v + 1]; ++j) {
        const std::size_t g = static_cast<std::size_t>(at.faces[static_cast<std::size_t>(j)]);
        if (g != f) neighbour = std::min(neighbour, wallMm[g]);
      }
    }
    out[f] = std::isfinite(neighbour) ? std::max(wallMm[f], neighbour) : wallMm[f];
  });
  return out;
}

// Odd number of crossings of a ray in a fixed, generic direction: the point is inside.
bool contains(const Tree& tree, const Eigen::Vector3d& point) {
  const Ray ray(toPoint(point), Vector(0.5773, 0.5774, 0.5775));
  return tree.number_of_intersected_primitives(ray) % 2 == 1;
}

}  // namespace

ThicknessSamples measureThickness(const Mesh& mesh) {
  const std::size_t n = static_cast<std::size_t>(mesh.faceCount());
  ThicknessSamples out;
  out.wallMm.assign(n, std::numeric_limits<double>::infinity());
  out.gapMm.assign(n, std::numeric_limits<double>::infinity());
  out.confirmedWallMm.assign(n, std::numeric_limits<double>::infinity());
  if (n == 0) return out;
  const std::vector<Triangle> triangles = trianglesOf(mesh);
  Tree tree(triangles.begin(), triangles.end());
  tree.build();
  // The surface normal at a face is taken over its neighbourhood (area-weighted, the faces
  // sharing a vertex with it). A level-set mesher leaves sliver faces of a hundredth of a mm²
  // whose own normal is set by rounding, tens of degrees off the surface's, and a ray along it
  // leaves the wall obliquely (1.44 mm measured through a 4.4 mm ring wall, 0.32 mm through a
  // 3.3 mm plate), so a sliver takes all its neighbours' normals. A face of ordinary size keeps
  // the faces across a sharp edge (a box's sides, a knife edge) out of its average: those turn
  // more than 60° from it.
  std::vector<Eigen::Vector3d> areaNormal(n);
  for (Eigen::Index i = 0; i < mesh.faceCount(); ++i) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(i, 0));
    const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(i, 1));
    const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(i, 2));
    areaNormal[static_cast<std::size_t>(i)] = (b - a).cross(c - a);  // twice the area
  }
  const VertexFaces at = vertexFacesOf(mesh);
  const std::vector<int>& start = at.start;
  const std::vector<int>& facesAt = at.faces;
  const double cos60 = 0.5;
  // A sliver: less than a tenth of the median face's area (the mesher's faces are a voxel's
  // size, its slivers a hundredth of it; a CAD mesh's small faces are not noise, and its median
  // face is among them).
  std::vector<double> areas(n);
  for (std::size_t f = 0; f < n; ++f) areas[f] = areaNormal[f].norm();
  std::nth_element(areas.begin(), areas.begin() + static_cast<std::ptrdiff_t>(n / 2), areas.end());
  const double sliverArea = 0.1 * areas[n / 2];
  // A face of a thousandth of the median's area or less covers no surface to speak of; its
  // centroid is in effect a vertex of its neighbours, which are measured at their own centroids
  // (subject_a's bracelet had one such face, under 0.0005 mm², measuring 2.74 mm among
  // neighbours of ≥ 3.35 mm). It is not measured (+inf), like a face of zero area.
  const double negligibleArea = 1e-3 * areas[n / 2];
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t f) {
    const Eigen::Index i = static_cast<Eigen::Index>(f);
    const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(i, 0));
    const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(i, 1));
    const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(i, 2));
    const Eigen::Vector3d own = areaNormal[f];
    if (own.norm() < 1e-14 || own.norm() <= negligibleArea) return;
    const Eigen::Vector3d ownHat = own.normalized();
    // Each neighbour once per shared vertex: the faces sharing an edge weigh double.
    const bool sliver = own.norm() < sliverArea;
    Eigen::Vector3d normal = own;
    for (int k = 0; k < 3; ++k) {
      const std::size_t v = static_cast<std::size_t>(mesh.faces(i, k));
      for (int j = start[v]; j < start[v + 1]; ++j) {
        const std::size_t g = static_cast<std::size_t>(facesAt[static_cast<std::size_t>(j)]);
        const double len = areaNormal[g].norm();
        if (g != f && len > 1e-14 && (sliver || areaNormal[g].dot(ownHat) > cos60 * len))
          normal += areaNormal[g];
      }
    }
    const Eigen::Vector3d nHat = normal.normalized();
    const Eigen::Vector3d centroid = (a + b + c) / 3.0;
    out.wallMm[f] = rayLength(tree, triangles.begin(), f, centroid, -nHat);
    out.gapMm[f] = rayLength(tree, triangles.begin(), f, centroid, nHat);
  });
  out.confirmedWallMm = confirmedWalls(mesh, at, out.wallMm);
  return out;
}

std::vector<double> wallsConfirmedByNeighbours(const Mesh& mesh,
                                               const std::vector<double>& wallMm) {
  if (wallMm.size() != static_cast<std::size_t>(mesh.faceCount()))
    return std::vector<double>(static_cast<std::size_t>(mesh.faceCount()),
                               std::numeric_limits<double>::infinity());
  return confirmedWalls(mesh, vertexFacesOf(mesh), wallMm);
}

Mesh wallMap(const Mesh& mesh, const ThicknessSamples& thickness, double requiredMm) {
  std::vector<double> thinnest(static_cast<std::size_t>(mesh.vertexCount()),
                               std::numeric_limits<double>::infinity());
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    const double w = thickness.wallMm.at(static_cast<std::size_t>(f));
    for (int k = 0; k < 3; ++k) {
      double& t = thinnest[static_cast<std::size_t>(mesh.faces(f, k))];
      t = std::min(t, w);
    }
  }
  Mesh out = mesh;
  out.colors.resize(mesh.vertexCount(), 3);
  for (std::size_t v = 0; v < thinnest.size(); ++v) {
    // 0 at half the requirement or below, 1 at the requirement: red → yellow → green.
    const double s = std::clamp(2.0 * thinnest[v] / requiredMm - 1.0, 0.0, 1.0);
    const double red = s < 0.5 ? 1.0 : 2.0 * (1.0 - s), green = s < 0.5 ? 2.0 * s : 1.0;
    out.colors.row(static_cast<Eigen::Index>(v))
        << static_cast<unsigned char>(std::lround(230 * red)),
        static_cast<unsigned char>(std::lround(200 * green)), static_cast<unsigned char>(40);
  }
  return out;
}

std::optional<long long> countSelfIntersections(const Mesh& mesh) {
  const std::optional<SurfaceMesh> sm = toSurfaceMesh(mesh);
  if (!sm) return std::nullopt;
  std::vector<std::pair<FaceIndex, FaceIndex>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections<CGAL::Parallel_if_available_tag>(
      *sm, std::back_inserter(pairs));
  return static_cast<long long>(pairs.size());
}

struct CollisionMesh::Impl {
  Mesh mesh;
  std::vector<Triangle> triangles;
  Tree tree;
  CGAL::Bbox_3 box;
};

CollisionMesh::CollisionMesh(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  impl_->mesh = mesh;
  impl_->triangles = trianglesOf(mesh);
  impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
  impl_->tree.build();
  impl_->box = impl_->tree.empty() ? CGAL::Bbox_3() : impl_->tree.bbox();
}

CollisionMesh::~CollisionMesh() = default;
CollisionMesh::CollisionMesh(CollisionMesh&&) noexcept = default;
CollisionMesh& CollisionMesh::operator=(CollisionMesh&&) noexcept = default;

bool CollisionMesh::overlaps(const CollisionMesh& other, const Rigid3& thisFromOther) const {
  if (impl_->tree.empty() || other.impl_->tree.empty()) return false;
  const std::vector<Triangle> placed = trianglesOf(other.impl_->mesh, thisFromOther);
  bool any = false;
  for (const Triangle& t : placed) {
    if (!CGAL::do_overlap(t.bbox(), impl_->box)) continue;
    if (impl_->tree.do_intersect(t)) return true;
    any = true;
  }
  if (!any) return false;
  // No surface crossing but the boxes meet: one solid may lie wholly inside the other.
  const Eigen::Vector3d otherPoint =
      thisFromOther * Eigen::Vector3d(other.impl_->mesh.vertices.row(0));
  if (contains(impl_->tree, otherPoint)) return true;
  const Eigen::Vector3d thisPoint =
      thisFromOther.inverse() * Eigen::Vector3d(impl_->mesh.vertices.row(0));
  return contains(other.impl_->tree, thisPoint);
}

}  // namespace exofit::cadgen
