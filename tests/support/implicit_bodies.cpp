// SPDX-License-Identifier: GPL-3.0-or-later
#include "implicit_bodies.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <vector>

namespace exofit::test {

SignedDistance sphereDistance(const Eigen::Vector3d& centreMm, double radiusMm) {
  return [=](const Eigen::Vector3d& p) { return (p - centreMm).norm() - radiusMm; };
}

SignedDistance capsuleDistance(const Eigen::Vector3d& aMm, const Eigen::Vector3d& bMm,
                               double radiusMm) {
  return [=](const Eigen::Vector3d& p) {
    const Eigen::Vector3d ab = bMm - aMm;
    const double t = std::clamp((p - aMm).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (p - (aMm + t * ab)).norm() - radiusMm;
  };
}

SignedDistance boxDistance(const Eigen::Vector3d& lowMm, const Eigen::Vector3d& highMm) {
  return [=](const Eigen::Vector3d& p) {
    const Eigen::Vector3d centre = 0.5 * (lowMm + highMm);
    const Eigen::Vector3d half = 0.5 * (highMm - lowMm);
    const Eigen::Vector3d q = (p - centre).cwiseAbs() - half;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  };
}

SignedDistance unionOf(std::vector<SignedDistance> parts) {
  return [parts = std::move(parts)](const Eigen::Vector3d& p) {
    double d = std::numeric_limits<double>::infinity();
    for (const SignedDistance& part : parts) d = std::min(d, part(p));
    return d;
  };
}

Mesh meshSignedDistance(const SignedDistance& distance, const Eigen::Vector3d& lowMm,
                        const Eigen::Vector3d& highMm, double cellMm) {
  const Eigen::Vector3i n = ((highMm - lowMm) / cellMm).array().ceil().cast<int>();
  const long long nx = n.x() + 1, ny = n.y() + 1, nz = n.z() + 1;
  auto index = [&](long long i, long long j, long long k) { return (k * ny + j) * nx + i; };
  auto position = [&](long long i, long long j, long long k) {
    return Eigen::Vector3d(lowMm + cellMm * Eigen::Vector3d(double(i), double(j), double(k)));
  };
  std::vector<double> value(static_cast<size_t>(nx * ny * nz));
  for (long long k = 0; k < nz; ++k)
    for (long long j = 0; j < ny; ++j)
      for (long long i = 0; i < nx; ++i) {
        double v = distance(position(i, j, k));
        // Grid points exactly on the surface would give degenerate triangles.
        if (std::abs(v) < 1e-9) v = 1e-9;
        value[static_cast<size_t>(index(i, j, k))] = v;
      }

  std::vector<Eigen::RowVector3d> vertices;
  std::unordered_map<long long, int> edgeVertex;  // key: the two grid indices of the edge
  const long long total = nx * ny * nz;
  auto vertexOn = [&](long long a, long long b) {
    if (a > b) std::swap(a, b);
    const long long key = a * total + b;
    if (auto it = edgeVertex.find(key); it != edgeVertex.end()) return it->second;
    auto at = [&](long long g) { return position(g % nx, (g / nx) % ny, g / (nx * ny)); };
    const double va = value[static_cast<size_t>(a)], vb = value[static_cast<size_t>(b)];
    const double t = va / (va - vb);
    vertices.push_back(((1 - t) * at(a) + t * at(b)).transpose());
    const int id = static_cast<int>(vertices.size()) - 1;
    edgeVertex.emplace(key, id);
    return id;
  };
  std::vector<Eigen::RowVector3i> faces;
  auto addTriangle = [&](int a, int b, int c) {
    const Eigen::Vector3d pa = vertices[a], pb = vertices[b], pc = vertices[c];
    const Eigen::Vector3d centroid = (pa + pb + pc) / 3.0;
    const double h = 1e-3 * cellMm;
    const Eigen::Vector3d gradient(distance(centroid + h * Eigen::Vector3d::UnitX()) -
                                       distance(centroid - h * Eigen::Vector3d::UnitX()),
                                   distance(centroid + h * Eigen::Vector3d::UnitY()) -
                                       distance(centroid - h * Eigen::Vector3d::UnitY()),
                                   distance(centroid + h * Eigen::Vector3d::UnitZ()) -
                                       distance(centroid - h * Eigen::Vector3d::UnitZ()));
    if ((pb - pa).cross(pc - pa).dot(gradient) < 0) std::swap(b, c);
    faces.emplace_back(a, b, c);
  };
  const std::array<std::array<int, 3>, 6> orders{
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (long long k = 0; k + 1 < nz; ++k)
    for (long long j = 0; j + 1 < ny; ++j)
      for (long long i = 0; i + 1 < nx; ++i) {
        bool anyInside = false, anyOutside = false;
        for (int c = 0; c < 8; ++c) {
          const double v =
              value[static_cast<size_t>(index(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2)))];
          (v < 0 ? anyInside : anyOutside) = true;
        }
        if (!anyInside || !anyOutside) continue;
        for (const auto& order : orders) {
          std::array<long long, 4> tet;
          Eigen::Vector3i c(0, 0, 0);
          tet[0] = index(i, j, k);
          for (int s = 0; s < 3; ++s) {
            c[order[s]] = 1;
            tet[s + 1] = index(i + c.x(), j + c.y(), k + c.z());
          }
          std::vector<long long> in, out;
          for (long long g : tet) (value[static_cast<size_t>(g)] < 0 ? in : out).push_back(g);
          if (in.size() == 1 || in.size() == 3) {
            const long long lone = in.size() == 1 ? in[0] : out[0];
            const std::vector<long long>& others = in.size() == 1 ? out : in;
            addTriangle(vertexOn(lone, others[0]), vertexOn(lone, others[1]),
                        vertexOn(lone, others[2]));
          } else if (in.size() == 2) {
            const int a = vertexOn(in[0], out[0]), b = vertexOn(in[0], out[1]);
            const int c2 = vertexOn(in[1], out[1]), d = vertexOn(in[1], out[0]);
            addTriangle(a, b, c2);
            addTriangle(a, c2, d);
          }
        }
      }
  Mesh mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  for (size_t v = 0; v < vertices.size(); ++v)
    mesh.vertices.row(static_cast<Eigen::Index>(v)) = vertices[v];
  mesh.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) mesh.faces.row(static_cast<Eigen::Index>(f)) = faces[f];
  return mesh;
}

}  // namespace exofit::test
