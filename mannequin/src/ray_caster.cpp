// SPDX-License-Identifier: GPL-3.0-or-later
// The only translation unit that includes CGAL's AABB tree.
#include "exofit/mannequin/ray_caster.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cassert>
#include <variant>

namespace exofit::mannequin {

namespace {
// A floating-point kernel is enough: a ray that grazes an edge and is reported on either
// neighbouring triangle lands on the same point to rounding error.
using Kernel = CGAL::Simple_cartesian<double>;
using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Kernel::Point_3 toPoint(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d toEigen(const Kernel::Point_3& p) { return {p.x(), p.y(), p.z()}; }
}  // namespace

struct RayCaster::Impl {
  std::vector<Triangle> triangles;
  std::vector<int> faceOfTriangle;  // triangles skip degenerate faces
  std::vector<Eigen::Vector3d> normals;
  Tree tree;
};

RayCaster::RayCaster(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.normals.resize(static_cast<size_t>(mesh.faceCount()), Eigen::Vector3d::Zero());
  m.triangles.reserve(static_cast<size_t>(mesh.faceCount()));
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    const Eigen::Vector3i idx = mesh.faces.row(f);
    assert((idx.array() >= 0).all() && (idx.array() < mesh.vertexCount()).all());
    const Eigen::Vector3d a = mesh.vertices.row(idx[0]);
    const Eigen::Vector3d b = mesh.vertices.row(idx[1]);
    const Eigen::Vector3d c = mesh.vertices.row(idx[2]);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (!(n.norm() > 0.0)) continue;
    m.normals[static_cast<size_t>(f)] = n.normalized();
    m.triangles.emplace_back(toPoint(a), toPoint(b), toPoint(c));
    m.faceOfTriangle.push_back(static_cast<int>(f));
  }
  m.tree.insert(m.triangles.cbegin(), m.triangles.cend());
  m.tree.build();
}

RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

std::optional<RayHit> RayCaster::firstHit(const Eigen::Vector3d& originMm,
                                          const Eigen::Vector3d& direction) const {
  const Impl& m = *impl_;
  if (m.triangles.empty()) return std::nullopt;
  const Kernel::Ray_3 ray(toPoint(originMm),
                          Kernel::Vector_3(direction.x(), direction.y(), direction.z()));
  const auto hit = m.tree.first_intersection(ray);
  if (!hit) return std::nullopt;
  Eigen::Vector3d point;
  if (const auto* p = boost::get<Kernel::Point_3>(&hit->first)) {
    point = toEigen(*p);
  } else if (const auto* s = boost::get<Kernel::Segment_3>(&hit->first)) {
    // The ray lies in the triangle's plane: the nearer end of the overlap is the hit.
    const Eigen::Vector3d a = toEigen(s->source());
    const Eigen::Vector3d b = toEigen(s->target());
    point = (a - originMm).squaredNorm() <= (b - originMm).squaredNorm() ? a : b;
  } else {
    return std::nullopt;
  }
  const auto triangle = static_cast<size_t>(hit->second - m.triangles.cbegin());
  return RayHit{.distanceMm = (point - originMm).dot(direction),
                .pointMm = point,
                .face = m.faceOfTriangle[triangle]};
}

std::vector<std::optional<RayHit>> RayCaster::firstHits(const Eigen::Vector3d& originMm,
                                                        const Vertices& directions) const {
  std::vector<std::optional<RayHit>> hits(static_cast<size_t>(directions.rows()));
  // Each ray writes only its own slot, so the result does not depend on the scheduling.
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, directions.rows(), 256),
                    [&](const tbb::blocked_range<Eigen::Index>& range) {
                      for (Eigen::Index i = range.begin(); i != range.end(); ++i)
                        hits[static_cast<size_t>(i)] =
                            firstHit(originMm, directions.row(i).transpose());
                    });
  return hits;
}

Eigen::Vector3d RayCaster::faceNormal(int face) const {
  assert(face >= 0 && static_cast<size_t>(face) < impl_->normals.size());
  return impl_->normals[static_cast<size_t>(face)];
}

}  // namespace exofit::mannequin
