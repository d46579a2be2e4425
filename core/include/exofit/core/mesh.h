// SPDX-License-Identifier: GPL-3.0-or-later
// Triangle meshes and point clouds: plain data, lengths in millimetres unless a name says
// otherwise.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace exofit {

// #V×3 vertex positions (row per vertex, contiguous rows).
using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
// #F×3 vertex indices (row per triangle, counter-clockwise seen from outside).
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
// #V×3 per-vertex RGB colours, 0–255.
using Colors = Eigen::Matrix<unsigned char, Eigen::Dynamic, 3, Eigen::RowMajor>;

// An indexed triangle mesh.
struct Mesh {
  Vertices vertices;  // #V×3, mm
  Faces faces;        // #F×3, indices into vertices
  Colors colors;      // #V×3 or empty (0 rows) when the mesh carries no colour

  Eigen::Index vertexCount() const { return vertices.rows(); }
  Eigen::Index faceCount() const { return faces.rows(); }
  bool empty() const { return vertices.rows() == 0 || faces.rows() == 0; }
};

// A point set with optional normals.
struct PointCloud {
  Vertices points;   // #P×3, mm
  Vertices normals;  // #P×3 unit vectors, or empty (0 rows) when absent

  Eigen::Index size() const { return points.rows(); }
  bool hasNormals() const { return normals.rows() == points.rows() && points.rows() > 0; }
};

// Axis-aligned bounds of a point set; an empty set gives an empty box (isEmpty() true).
Eigen::AlignedBox3d boundingBox(const Vertices& points);

// Total area of the triangles, mm² (degenerate triangles add 0).
double surfaceArea(const Mesh& mesh);

// Signed enclosed volume by the divergence theorem, mm³; meaningful only for closed meshes and
// positive when faces are oriented outward.
double signedVolume(const Mesh& mesh);

// Unit normal of every face (#F×3); degenerate faces get a zero row.
Vertices faceNormals(const Mesh& mesh);

// Area-weighted unit normal of every vertex (#V×3); isolated vertices get a zero row.
Vertices vertexNormals(const Mesh& mesh);

// Vertices and faces of `mesh` with unreferenced vertices dropped and faces re-indexed.
Mesh removeUnreferencedVertices(const Mesh& mesh);

// The vertices of a mesh as a cloud, with area-weighted vertex normals.
PointCloud toPointCloud(const Mesh& mesh);

}  // namespace exofit
