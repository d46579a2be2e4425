// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/mesh_validation.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "test_meshes.h"

namespace exofit {
namespace {

TEST(ValidateMesh, ClosedBoxIsCleanWithExactAreaAndVolume) {
  const ValidationReport r = validateMesh(test::box(2, 3, 4));
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.orientationConsistent);
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.eulerCharacteristic, 2);
  EXPECT_EQ(r.boundaryEdges, 0);
  EXPECT_EQ(r.nonManifoldEdges, 0);
  EXPECT_EQ(r.nonManifoldVertices, 0);
  EXPECT_NEAR(r.surfaceAreaMm2, 2 * (6 + 8 + 12), 1e-12);
  ASSERT_TRUE(r.volumeMm3.has_value());
  EXPECT_NEAR(*r.volumeMm3, 24.0, 1e-12);
  EXPECT_FALSE(fatalDefect(r).has_value());
}

TEST(ValidateMesh, SphereEulerCharacteristicAndVolumeConverge) {
  const Mesh sphere = test::uvSphere(10.0, 64, 128);
  const ValidationReport r = validateMesh(sphere);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.eulerCharacteristic, 2);
  ASSERT_TRUE(r.volumeMm3);
  EXPECT_NEAR(*r.volumeMm3, 4.0 / 3.0 * M_PI * 1000.0, 0.01 * 4188.79);
}

TEST(ValidateMesh, MissingFaceIsOneHoleWithItsPerimeter) {
  Mesh m = test::box(1, 1, 1);
  m.faces.conservativeResize(11, 3);  // drop one triangle of the −x side
  const ValidationReport r = validateMesh(m);
  EXPECT_FALSE(r.closed);
  ASSERT_EQ(r.boundaryLoops.size(), 1u);
  EXPECT_EQ(r.boundaryLoops[0].edgeCount, 3);
  EXPECT_NEAR(r.boundaryLoops[0].lengthMm, 2.0 + std::sqrt(2.0), 1e-12);
  EXPECT_FALSE(r.volumeMm3.has_value());
}

TEST(ValidateMesh, FlippedFaceBreaksOrientation) {
  Mesh m = test::box();
  std::swap(m.faces(3, 1), m.faces(3, 2));
  const ValidationReport r = validateMesh(m);
  EXPECT_FALSE(r.orientationConsistent);
  EXPECT_EQ(r.inconsistentEdges, 3);
  EXPECT_TRUE(r.closed);
  EXPECT_FALSE(r.volumeMm3.has_value());
}

TEST(ValidateMesh, ThreeFacesOnOneEdgeAreNonManifold) {
  Mesh m;
  m.vertices.resize(5, 3);
  m.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
  m.faces.resize(3, 3);
  m.faces << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  const ValidationReport r = validateMesh(m);
  EXPECT_EQ(r.nonManifoldEdges, 1);
  ASSERT_TRUE(fatalDefect(r).has_value());
  EXPECT_EQ(fatalDefect(r)->code, ErrorCode::NonManifoldInput);
  EXPECT_FALSE(fatalDefect(r, /*requireManifold=*/false).has_value());
}

TEST(ValidateMesh, TwoTetrahedraTouchingAtVertexArePinched) {
  Mesh a = test::tetrahedron();
  Mesh b = test::tetrahedron();
  b.vertices = (-b.vertices).eval();  // shares vertex 0 at the origin after welding below
  Mesh m = test::concatenate(a, b);
  for (Eigen::Index i = 0; i < m.faces.rows(); ++i)
    for (int k = 0; k < 3; ++k)
      if (m.faces(i, k) == 4) m.faces(i, k) = 0;
  std::swap(m.faces(4, 1), m.faces(4, 2));  // mirrored copy: restore outward orientation
  for (Eigen::Index i = 5; i < 8; ++i) std::swap(m.faces(i, 1), m.faces(i, 2));
  const ValidationReport r = validateMesh(m);
  EXPECT_EQ(r.nonManifoldVertices, 1);
  EXPECT_EQ(r.nonManifoldEdges, 0);
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.unreferencedVertices, 1);
}

TEST(ValidateMesh, SeparateShellsAreCountedAsComponents) {
  Mesh b = test::box();
  b.vertices.col(0).array() += 5.0;
  const ValidationReport r = validateMesh(test::concatenate(test::box(), b));
  EXPECT_EQ(r.components, 2);
  EXPECT_EQ(r.eulerCharacteristic, 4);
  ASSERT_TRUE(r.volumeMm3);
  EXPECT_NEAR(*r.volumeMm3, 2.0, 1e-12);
}

TEST(ValidateMesh, DegenerateAndDuplicateFacesAreCounted) {
  Mesh m = test::box();
  m.faces.conservativeResize(14, 3);
  m.faces.row(12) << 0, 0, 1;  // repeated index
  m.faces.row(13) << 2, 1, 0;  // same vertex set as face 0
  const ValidationReport r = validateMesh(m);
  EXPECT_EQ(r.degenerateFaces, 1);
  EXPECT_EQ(r.duplicateFaces, 1);
}

TEST(ValidateMesh, OutOfRangeAndNonFiniteAreFatal) {
  Mesh m = test::box();
  m.faces(0, 0) = 99;
  ValidationReport r = validateMesh(m);
  EXPECT_EQ(r.outOfRangeFaces, 1);
  ASSERT_TRUE(fatalDefect(r));
  EXPECT_EQ(fatalDefect(r)->code, ErrorCode::IndexOutOfRange);

  Mesh n = test::box();
  n.vertices(3, 1) = std::numeric_limits<double>::quiet_NaN();
  r = validateMesh(n);
  EXPECT_EQ(r.nonFiniteVertices, 1);
  EXPECT_EQ(fatalDefect(r)->code, ErrorCode::NonFiniteValue);
}

// The edge classification against a plain std::map reference, on random soups over few vertices
// (so that edges are shared by 1, 2 or more faces, in both directions, with pinched fans).
TEST(ValidateMesh, EdgeCountsMatchAMapReferenceOnRandomSoups) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int nv = 4 + static_cast<int>(rng() % 12);
    const int nf = 1 + static_cast<int>(rng() % 40);
    Mesh m;
    m.vertices = Vertices::Random(nv, 3);
    m.faces.resize(nf, 3);
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) m.faces(f, k) = static_cast<int>(rng() % static_cast<unsigned>(nv));
    std::map<std::pair<int, int>, std::vector<int>> edges;  // (min, max) -> directions (from)
    std::set<int> used;
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = m.faces(f, k), b = m.faces(f, (k + 1) % 3);
        used.insert(a);
        if (a != b) edges[{std::min(a, b), std::max(a, b)}].push_back(a);
      }
    Eigen::Index boundary = 0, nonManifold = 0, inconsistent = 0;
    for (const auto& [key, from] : edges) {
      if (from.size() == 1) ++boundary;
      if (from.size() > 2) ++nonManifold;
      if (from.size() == 2 && from[0] == from[1]) ++inconsistent;
    }
    const ValidationReport r = validateMesh(m);
    ASSERT_EQ(r.edgeCount, static_cast<Eigen::Index>(edges.size())) << trial;
    EXPECT_EQ(r.boundaryEdges, boundary) << trial;
    EXPECT_EQ(r.nonManifoldEdges, nonManifold) << trial;
    EXPECT_EQ(r.inconsistentEdges, inconsistent) << trial;
    EXPECT_EQ(r.unreferencedVertices, nv - static_cast<Eigen::Index>(used.size())) << trial;
    EXPECT_EQ(r.eulerCharacteristic,
              static_cast<int>(static_cast<Eigen::Index>(used.size()) -
                               static_cast<Eigen::Index>(edges.size()) + nf))
        << trial;
  }
}

TEST(ValidateMesh, ThreeVerticesAreTooFew) {
  Mesh m;
  m.vertices.resize(3, 3);
  m.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  m.faces.resize(1, 3);
  m.faces << 0, 1, 2;
  const ValidationReport r = validateMesh(m);
  EXPECT_EQ(r.boundaryLoops.size(), 1u);
  EXPECT_EQ(fatalDefect(r)->code, ErrorCode::TooFewElements);
}

}  // namespace
}  // namespace exofit
