// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/mesh.h"

#include <vector>

namespace exofit {

Eigen::AlignedBox3d boundingBox(const Vertices& points) {
  Eigen::AlignedBox3d box;
  for (Eigen::Index i = 0; i < points.rows(); ++i) box.extend(points.row(i).transpose());
  return box;
}

namespace {
template <class F>
void forEachTriangle(const Mesh& mesh, F&& f) {
  for (Eigen::Index i = 0; i < mesh.faces.rows(); ++i) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(i, 0));
    const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(i, 1));
    const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(i, 2));
    f(i, a, b, c);
  }
}
}  // namespace

double surfaceArea(const Mesh& mesh) {
  double area = 0.0;
  forEachTriangle(mesh,
                  [&](Eigen::Index, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      const Eigen::Vector3d& c) { area += 0.5 * (b - a).cross(c - a).norm(); });
  return area;
}

double signedVolume(const Mesh& mesh) {
  // Sum of signed tetrahedra (origin, a, b, c); shifting the origin to a vertex keeps the
  // terms small and the sum accurate for meshes far from the origin.
  if (mesh.vertices.rows() == 0) return 0.0;
  const Eigen::Vector3d o = mesh.vertices.row(0);
  double six = 0.0;
  forEachTriangle(mesh,
                  [&](Eigen::Index, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      const Eigen::Vector3d& c) { six += (a - o).dot((b - o).cross(c - o)); });
  return six / 6.0;
}

Vertices faceNormals(const Mesh& mesh) {
  Vertices normals = Vertices::Zero(mesh.faces.rows(), 3);
  forEachTriangle(mesh, [&](Eigen::Index i, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c) {
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    if (len > 0.0) normals.row(i) = (n / len).transpose();
  });
  return normals;
}

Vertices vertexNormals(const Mesh& mesh) {
  Vertices normals = Vertices::Zero(mesh.vertices.rows(), 3);
  forEachTriangle(mesh, [&](Eigen::Index i, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c) {
    const Eigen::RowVector3d n = (b - a).cross(c - a).transpose();  // |n| = 2·area
    for (int k = 0; k < 3; ++k) normals.row(mesh.faces(i, k)) += n;
  });
  for (Eigen::Index v = 0; v < normals.rows(); ++v) {
    const double len = normals.row(v).norm();
    if (len > 0.0) normals.row(v) /= len;
  }
  return normals;
}

Mesh removeUnreferencedVertices(const Mesh& mesh) {
  std::vector<int> remap(static_cast<size_t>(mesh.vertices.rows()), -1);
  int next = 0;
  for (Eigen::Index i = 0; i < mesh.faces.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      int& slot = remap[static_cast<size_t>(mesh.faces(i, k))];
      if (slot < 0) slot = next++;
    }
  Mesh out;
  out.vertices.resize(next, 3);
  const bool hasColors = mesh.colors.rows() == mesh.vertices.rows() && mesh.colors.rows() > 0;
  if (hasColors) out.colors.resize(next, 3);
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
    const int target = remap[static_cast<size_t>(v)];
    if (target < 0) continue;
    out.vertices.row(target) = mesh.vertices.row(v);
    if (hasColors) out.colors.row(target) = mesh.colors.row(v);
  }
  out.faces.resize(mesh.faces.rows(), 3);
  for (Eigen::Index i = 0; i < mesh.faces.rows(); ++i)
    for (int k = 0; k < 3; ++k) out.faces(i, k) = remap[static_cast<size_t>(mesh.faces(i, k))];
  return out;
}

PointCloud toPointCloud(const Mesh& mesh) {
  return PointCloud{.points = mesh.vertices, .normals = vertexNormals(mesh)};
}

}  // namespace exofit
