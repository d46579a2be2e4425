// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/mesh_queries.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <tbb/parallel_for.h>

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
  if (n == 0) return out;
  const std::vector<Triangle> triangles = trianglesOf(mesh);
  Tree tree(triangles.begin(), triangles.end());
  tree.build();
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t f) {
    const Eigen::Index i = static_cast<Eigen::Index>(f);
    const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(i, 0));
    const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(i, 1));
    const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(i, 2));
    const Eigen::Vector3d normal = (b - a).cross(c - a);
    if (normal.norm() < 1e-14) return;
    const Eigen::Vector3d nHat = normal.normalized();
    const Eigen::Vector3d centroid = (a + b + c) / 3.0;
    out.wallMm[f] = rayLength(tree, triangles.begin(), f, centroid, -nHat);
    out.gapMm[f] = rayLength(tree, triangles.begin(), f, centroid, nHat);
  });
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
