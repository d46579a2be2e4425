// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh_probes.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

namespace exofit::test {

namespace {

using Vec3 = Eigen::Vector3d;

// Möller–Trumbore: the ray parameter of the hit, if any.
std::optional<double> rayTriangle(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b,
                                  const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 pv = d.cross(e2);
  const double det = e1.dot(pv);
  if (std::abs(det) < 1e-14) return std::nullopt;
  const double inv = 1.0 / det;
  const Vec3 tv = o - a;
  const double u = tv.dot(pv) * inv;
  if (u < 0.0 || u > 1.0) return std::nullopt;
  const Vec3 qv = tv.cross(e1);
  const double v = d.dot(qv) * inv;
  if (v < 0.0 || u + v > 1.0) return std::nullopt;
  const double t = e2.dot(qv) * inv;
  if (t <= 0.0) return std::nullopt;
  return t;
}

Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

bool insideByRayParity(const Mesh& mesh, const Vec3& p) {
  const Vec3 dirs[] = {Vec3(0.5377, 0.1833, 0.8229).normalized(),
                       Vec3(-0.6618, 0.7118, -0.2351).normalized(),
                       Vec3(0.1402, -0.9104, 0.3891).normalized()};
  int votes = 0;
  for (const Vec3& d : dirs) {
    int hits = 0;
    for (Eigen::Index f = 0; f < mesh.faceCount(); ++f)
      if (rayTriangle(p, d, mesh.vertices.row(mesh.faces(f, 0)),
                      mesh.vertices.row(mesh.faces(f, 1)), mesh.vertices.row(mesh.faces(f, 2))))
        ++hits;
    if (hits % 2 == 1) ++votes;
  }
  return votes >= 2;
}

double distanceToMesh(const Mesh& mesh, const Vec3& p) {
  double best = INFINITY;
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    const Vec3 a = mesh.vertices.row(mesh.faces(f, 0)), b = mesh.vertices.row(mesh.faces(f, 1)),
               c = mesh.vertices.row(mesh.faces(f, 2));
    const double lower = (p - a).norm() - std::max((b - a).norm(), (c - a).norm());
    if (lower > best) continue;
    best = std::min(best, (closestOnTriangle(p, a, b, c) - p).norm());
  }
  return best;
}

bool SectionLoop::contains(const Vec3& p, const Vec3& normal) const {
  const Vec3 n = normal.normalized();
  const Vec3 e1 = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
  const Vec3 e2 = n.cross(e1);
  bool in = false;
  for (size_t i = 0, j = points.size() - 1; i < points.size(); j = i++) {
    const double xi = (points[i] - p).dot(e1), yi = (points[i] - p).dot(e2);
    const double xj = (points[j] - p).dot(e1), yj = (points[j] - p).dot(e2);
    if ((yi > 0) != (yj > 0) && 0 < (xj - xi) * (0 - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

std::vector<SectionLoop> planeSection(const Mesh& mesh, const Vec3& point, const Vec3& normal) {
  const Vec3 n = normal.normalized();
  std::vector<double> side(static_cast<size_t>(mesh.vertexCount()));
  for (Eigen::Index v = 0; v < mesh.vertexCount(); ++v) {
    const double d = (Vec3(mesh.vertices.row(v)) - point).dot(n);
    side[static_cast<size_t>(v)] = d == 0.0 ? 1e-12 : d;  // no vertex exactly on the plane
  }
  // Each crossing point is keyed by its edge; each face crossed contributes one segment.
  using Edge = std::pair<int, int>;
  const auto key = [](int a, int b) { return a < b ? Edge{a, b} : Edge{b, a}; };
  std::map<Edge, std::vector<Edge>> links;
  std::map<Edge, Vec3> where;
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    std::vector<Edge> crossed;
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces(f, k), b = mesh.faces(f, (k + 1) % 3);
      const double sa = side[static_cast<size_t>(a)], sb = side[static_cast<size_t>(b)];
      if ((sa > 0) == (sb > 0)) continue;
      const Edge e = key(a, b);
      const double t = sa / (sa - sb);
      where[e] = Vec3(mesh.vertices.row(a)) +
                 t * (Vec3(mesh.vertices.row(b)) - Vec3(mesh.vertices.row(a)));
      crossed.push_back(e);
    }
    if (crossed.size() == 2) {
      links[crossed[0]].push_back(crossed[1]);
      links[crossed[1]].push_back(crossed[0]);
    }
  }
  std::vector<SectionLoop> loops;
  std::map<Edge, bool> used;
  for (const auto& [start, next] : links) {
    if (used[start]) continue;
    SectionLoop loop;
    Edge prev{-1, -1}, cur = start;
    for (;;) {
      used[cur] = true;
      loop.points.push_back(where[cur]);
      const auto& nb = links[cur];
      Edge to{-1, -1};
      for (const Edge& c : nb)
        if (c != prev && !used[c]) {
          to = c;
          break;
        }
      if (to.first < 0) break;
      prev = cur;
      cur = to;
    }
    if (loop.points.size() < 3) continue;
    const Vec3 e1 = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
    const Vec3 e2 = n.cross(e1);
    double area = 0.0;
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (size_t i = 0; i < loop.points.size(); ++i) {
      const Vec3& p = loop.points[i];
      const Vec3& q = loop.points[(i + 1) % loop.points.size()];
      loop.perimeterMm += (q - p).norm();
      const Eigen::Vector2d a2((p - point).dot(e1), (p - point).dot(e2));
      const Eigen::Vector2d b2((q - point).dot(e1), (q - point).dot(e2));
      const double cross = a2.x() * b2.y() - b2.x() * a2.y();
      area += cross;
      c += (a2 + b2) * cross;
    }
    c /= 3.0 * area;
    loop.centroid = point + c.x() * e1 + c.y() * e2;
    loops.push_back(std::move(loop));
  }
  return loops;
}

std::optional<SectionLoop> sectionAround(const Mesh& mesh, const Vec3& point, const Vec3& normal) {
  for (SectionLoop& loop : planeSection(mesh, point, normal))
    if (loop.contains(point, normal)) return loop;
  return std::nullopt;
}

}  // namespace exofit::test
