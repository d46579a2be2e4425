// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/workspace/intersection.h"

#include <gtest/gtest.h>

#include "exofit/core/transform.h"
#include "exofit/workspace/concave_hull.h"
#include "test_clouds.h"
#include "test_meshes.h"

namespace exofit::workspace {
namespace {

using test::Boundary;

Mesh shifted(Mesh m, const Eigen::Vector3d& by) {
  m.vertices.rowwise() += by.transpose();
  return m;
}

Mesh hullSurface(const Vertices& points) {
  Result<Hull> h = computeConcaveHull(points);
  EXPECT_TRUE(h) << h.error().message;
  return h ? h->surface : Mesh{};
}

// Two sampled balls overlapping: the exact intersection of their hulls and the column
// estimate both match the closed-form lens, and each other much more closely.
TEST(Intersection, TwoBallsGiveTheLensVolume) {
  const double r = 100.0, d = 100.0;
  const Mesh a = hullSurface(test::sampleBall(32000, r, Boundary::Sampled, {0, 0, 0}, 1));
  const Mesh b = hullSurface(test::sampleBall(32000, r, Boundary::Sampled, {d, 0, 0}, 2));
  Result<SolidIntersection> exact = intersectSolids(a, b);
  ASSERT_TRUE(exact) << exact.error().message;
  Result<ColumnEstimate> columns = columnIntersectionVolume(a, b);
  ASSERT_TRUE(columns) << columns.error().message;
  const double lens = test::lensVolume(r, d);
  EXPECT_NEAR(exact->volumeMm3 / lens, 1.0, 0.02);
  EXPECT_NEAR(columns->volumeMm3 / lens, 1.0, 0.02);
  EXPECT_NEAR(columns->volumeMm3 / exact->volumeMm3, 1.0, 1e-3);
  EXPECT_TRUE(checkSolid(exact->surface).closed);
}

TEST(Intersection, BoxesIntersectExactly) {
  const Mesh a = test::box(100, 80, 60);
  const Mesh b = shifted(test::box(100, 80, 60), {30, -20, 10});
  const double want = 70.0 * 60.0 * 50.0;
  Result<SolidIntersection> exact = intersectSolids(a, b);
  ASSERT_TRUE(exact) << exact.error().message;
  EXPECT_NEAR(exact->volumeMm3, want, 1e-6 * want);
  Result<ColumnEstimate> columns = columnIntersectionVolume(a, b);
  ASSERT_TRUE(columns);
  EXPECT_NEAR(columns->volumeMm3, want, 5e-3 * want);
}

TEST(Intersection, DisjointAndNestedSolids) {
  const Mesh big = test::uvSphere(100.0, 24, 48);
  const Mesh small = test::uvSphere(40.0, 24, 48);
  Result<SolidIntersection> nested = intersectSolids(big, small);
  ASSERT_TRUE(nested) << nested.error().message;
  EXPECT_NEAR(nested->volumeMm3, signedVolume(small), 1e-6 * signedVolume(small));
  Result<SolidIntersection> apart = intersectSolids(big, shifted(small, {300, 0, 0}));
  ASSERT_TRUE(apart) << apart.error().message;
  EXPECT_EQ(apart->volumeMm3, 0.0);
  Result<ColumnEstimate> columnsApart = columnIntersectionVolume(big, shifted(small, {300, 0, 0}));
  ASSERT_TRUE(columnsApart);
  EXPECT_EQ(columnsApart->volumeMm3, 0.0);
}

TEST(Intersection, ColumnVolumeOfASphereMesh) {
  const Mesh s = test::uvSphere(100.0, 32, 64);
  Result<ColumnEstimate> c = columnVolume(s);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->volumeMm3 / signedVolume(s), 1.0, 1e-3);
}

TEST(Intersection, RefusesSurfacesThatAreNotSolids) {
  Mesh open = test::box();
  open.faces.conservativeResize(11, 3);
  EXPECT_FALSE(checkSolid(open).closed);
  Result<SolidIntersection> r = intersectSolids(open, test::box());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::NonManifoldInput);
  Mesh inward = test::box();
  inward.faces.col(1).swap(inward.faces.col(2));
  EXPECT_FALSE(checkSolid(inward).outward);
  EXPECT_EQ(intersectSolids(test::box(), inward).error().code, ErrorCode::NonManifoldInput);
  // Two boxes through each other in one mesh: closed and manifold, but self-intersecting.
  const Mesh crossing =
      test::concatenate(test::box(2, 2, 2), shifted(test::box(2, 2, 2), {1, 1, 1}));
  EXPECT_TRUE(checkSolid(crossing).selfIntersecting);
  EXPECT_EQ(intersectSolids(crossing, test::box()).error().code, ErrorCode::NonManifoldInput);
}

TEST(Intersection, WrapGivesAUsableSolidAroundItsInput) {
  const Mesh box = test::box(100, 100, 100);
  Result<Mesh> wrap = wrapSolid(box, {.alphaMm = 10.0, .offsetMm = 1.0});
  ASSERT_TRUE(wrap) << wrap.error().message;
  const SolidCheck c = checkSolid(*wrap);
  EXPECT_TRUE(c.usable()) << c.problem();
  // The wrap lies outside the box, within the offset plus the ball's rounding of the edges.
  EXPECT_GT(c.volumeMm3, 1e6);
  EXPECT_LT(c.volumeMm3, 1e6 + 6e4 * 1.5);
  EXPECT_EQ(wrapSolid(Mesh{}).error().code, ErrorCode::TooFewElements);
}

}  // namespace
}  // namespace exofit::workspace
