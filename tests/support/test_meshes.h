// SPDX-License-Identifier: GPL-3.0-or-later
// Small meshes with known geometry and known defects, built in code for the tests.
#pragma once

#include "exofit/core/mesh.h"

namespace exofit::test {

// Axis-aligned box [0,sx]×[0,sy]×[0,sz], 8 vertices, 12 outward triangles.
inline Mesh box(double sx = 1.0, double sy = 1.0, double sz = 1.0) {
  Mesh m;
  m.vertices.resize(8, 3);
  m.vertices << 0, 0, 0, sx, 0, 0, sx, sy, 0, 0, sy, 0, 0, 0, sz, sx, 0, sz, sx, sy, sz, 0, sy, sz;
  m.faces.resize(12, 3);
  m.faces << 0, 2, 1, 0, 3, 2,  // bottom (−z)
      4, 5, 6, 4, 6, 7,         // top (+z)
      0, 1, 5, 0, 5, 4,         // front (−y)
      2, 3, 7, 2, 7, 6,         // back (+y)
      1, 2, 6, 1, 6, 5,         // +x
      3, 0, 4, 3, 4, 7;         // −x
  return m;
}

// Regular-ish tetrahedron with outward faces.
inline Mesh tetrahedron() {
  Mesh m;
  m.vertices.resize(4, 3);
  m.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.faces.resize(4, 3);
  m.faces << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return m;
}

// Two meshes side by side in one (vertex indices of `b` shifted).
inline Mesh concatenate(const Mesh& a, const Mesh& b) {
  Mesh m;
  m.vertices.resize(a.vertices.rows() + b.vertices.rows(), 3);
  m.vertices << a.vertices, b.vertices;
  m.faces.resize(a.faces.rows() + b.faces.rows(), 3);
  Faces shifted = b.faces.array() + static_cast<int>(a.vertices.rows());
  m.faces << a.faces, shifted;
  return m;
}

// UV sphere of `radius` mm centred at the origin, closed and outward.
Mesh uvSphere(double radius, int rings, int segments);

}  // namespace exofit::test
