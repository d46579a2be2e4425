// SPDX-License-Identifier: GPL-3.0-or-later
#include "makehuman_geometry.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <utility>

namespace exofit::mannequin::detail {

std::optional<std::vector<Eigen::Vector3d>> sectionLoopAround(const Vertices& vertices,
                                                              const Faces& triangles,
                                                              const Eigen::Vector3d& centre,
                                                              const Eigen::Vector3d& normal) {
  using EdgeKey = std::pair<int, int>;
  // Signed distances once, on raw rows (this runs over the whole body, also in Debug builds).
  std::vector<double> distance(static_cast<std::size_t>(vertices.rows()));
  const double* v = vertices.data();
  const double c = centre.dot(normal);
  for (std::size_t i = 0; i < distance.size(); ++i)
    distance[i] = v[3 * i] * normal.x() + v[3 * i + 1] * normal.y() + v[3 * i + 2] * normal.z() - c;
  auto side = [&](int i) { return distance[static_cast<std::size_t>(i)]; };
  // Each cut triangle links the crossing points on two of its edges; a crossing point is
  // named by its edge, so neighbouring triangles share it. A vertex on the plane counts as
  // above, which keeps every cut triangle at exactly two crossing edges.
  std::map<EdgeKey, std::vector<EdgeKey>> links;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    const bool above[3] = {side(triangles(t, 0)) >= 0.0, side(triangles(t, 1)) >= 0.0,
                           side(triangles(t, 2)) >= 0.0};
    if (above[0] == above[1] && above[1] == above[2]) continue;
    std::vector<EdgeKey> crossed;
    for (int k = 0; k < 3; ++k) {
      const int a = triangles(t, k), b = triangles(t, (k + 1) % 3);
      if (above[k] != above[(k + 1) % 3]) crossed.emplace_back(std::min(a, b), std::max(a, b));
    }
    links[crossed[0]].push_back(crossed[1]);
    links[crossed[1]].push_back(crossed[0]);
  }
  auto crossing = [&](const EdgeKey& e) -> Eigen::Vector3d {
    const double da = side(e.first), db = side(e.second);
    const Eigen::Vector3d a = vertices.row(e.first).transpose();
    const Eigen::Vector3d b = vertices.row(e.second).transpose();
    return a + (da / (da - db)) * (b - a);
  };
  // A basis of the plane, for the winding number of the centre.
  const Eigen::Vector3d e1 = normal.unitOrthogonal();
  const Eigen::Vector3d e2 = normal.cross(e1);
  std::map<EdgeKey, bool> visited;
  std::optional<std::vector<Eigen::Vector3d>> best;
  double bestLength = std::numeric_limits<double>::infinity();
  for (const auto& [start, neighbours] : links) {
    if (visited[start] || neighbours.size() != 2) continue;
    std::vector<Eigen::Vector3d> loop{crossing(start)};
    visited[start] = true;
    EdgeKey previous = start, current = neighbours[0];
    bool open = false;
    while (current != start && !open) {
      const auto& next = links[current];
      open = visited[current] || next.size() != 2;  // a mesh boundary or a non-manifold edge
      visited[current] = true;
      loop.push_back(crossing(current));
      const EdgeKey following = next[0] == previous ? next.back() : next[0];
      previous = current;
      current = following;
    }
    const bool closed = !open;
    if (!closed || loop.size() < 3) continue;
    double winding = 0.0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Eigen::Vector3d p = loop[i] - centre, q = loop[(i + 1) % loop.size()] - centre;
      const Eigen::Vector2d p2(p.dot(e1), p.dot(e2)), q2(q.dot(e1), q.dot(e2));
      winding += std::atan2(p2.x() * q2.y() - p2.y() * q2.x(), p2.dot(q2));
    }
    if (std::abs(winding) < std::numbers::pi) continue;  // does not go round the centre
    const double length = closedPerimeter(loop);
    if (length < bestLength) {
      bestLength = length;
      best = std::move(loop);
    }
  }
  return best;
}

double closedPerimeter(const std::vector<Eigen::Vector3d>& points) {
  double length = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i)
    length += (points[(i + 1) % points.size()] - points[i]).norm();
  return length;
}

}  // namespace exofit::mannequin::detail
