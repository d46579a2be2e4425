// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/mesh.h"

#include <gtest/gtest.h>

#include "test_meshes.h"

namespace exofit {
namespace {

TEST(Mesh, BoxAreaVolumeAndNormals) {
  const Mesh m = test::box(2, 3, 4);
  EXPECT_DOUBLE_EQ(surfaceArea(m), 52.0);
  EXPECT_NEAR(signedVolume(m), 24.0, 1e-12);
  const Vertices fn = faceNormals(m);
  EXPECT_NEAR(fn(0, 2), -1.0, 1e-12);  // bottom faces down
  EXPECT_NEAR(fn(2, 2), 1.0, 1e-12);
  const Vertices vn = vertexNormals(m);
  for (Eigen::Index i = 0; i < vn.rows(); ++i) EXPECT_NEAR(vn.row(i).norm(), 1.0, 1e-12);
  // Corner 6 is (2,3,4): its normal points out along the diagonal octant.
  EXPECT_GT(vn(6, 0), 0);
  EXPECT_GT(vn(6, 1), 0);
  EXPECT_GT(vn(6, 2), 0);
}

TEST(Mesh, VolumeIsTranslationInvariantFarFromOrigin) {
  Mesh m = test::box(1, 1, 1);
  m.vertices.rowwise() += Eigen::RowVector3d(1e6, -2e6, 3e6);
  EXPECT_NEAR(signedVolume(m), 1.0, 1e-6);
}

TEST(Mesh, BoundingBoxOfEmptySetIsEmpty) {
  EXPECT_TRUE(boundingBox(Vertices(0, 3)).isEmpty());
  const auto box = boundingBox(test::box(2, 3, 4).vertices);
  EXPECT_EQ(box.sizes(), Eigen::Vector3d(2, 3, 4));
}

TEST(Mesh, RemoveUnreferencedVerticesReindexes) {
  Mesh m = test::tetrahedron();
  m.vertices.conservativeResize(6, 3);
  m.vertices.row(4) << 9, 9, 9;
  m.vertices.row(5) << 8, 8, 8;
  const Mesh out = removeUnreferencedVertices(m);
  EXPECT_EQ(out.vertexCount(), 4);
  EXPECT_NEAR(signedVolume(out), signedVolume(m), 1e-15);
}

}  // namespace
}  // namespace exofit
