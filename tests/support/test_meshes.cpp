// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_meshes.h"

#include <cmath>
#include <numbers>
#include <vector>

namespace exofit::test {

Mesh uvSphere(double radius, int rings, int segments) {
  std::vector<Eigen::RowVector3d> v;
  v.emplace_back(0, 0, radius);
  for (int i = 1; i < rings; ++i) {
    const double theta = std::numbers::pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * std::numbers::pi * j / segments;
      v.emplace_back(radius * std::sin(theta) * std::cos(phi),
                     radius * std::sin(theta) * std::sin(phi), radius * std::cos(theta));
    }
  }
  v.emplace_back(0, 0, -radius);
  const int south = static_cast<int>(v.size()) - 1;
  std::vector<Eigen::RowVector3i> f;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) f.emplace_back(0, ring(1, j), ring(1, j + 1));
  for (int i = 1; i < rings - 1; ++i)
    for (int j = 0; j < segments; ++j) {
      f.emplace_back(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      f.emplace_back(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  for (int j = 0; j < segments; ++j)
    f.emplace_back(south, ring(rings - 1, j + 1), ring(rings - 1, j));
  Mesh m;
  m.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.vertices.row(static_cast<Eigen::Index>(i)) = v[i];
  m.faces.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) m.faces.row(static_cast<Eigen::Index>(i)) = f[i];
  return m;
}

}  // namespace exofit::test
