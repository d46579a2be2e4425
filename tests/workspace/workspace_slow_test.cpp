// SPDX-License-Identifier: GPL-3.0-or-later
// The heavy versions of the hull and intersection checks (LABELS slow): denser clouds, tighter
// bounds, both methods at 10⁵ points.
#include <gtest/gtest.h>

#include "exofit/workspace/concave_hull.h"
#include "exofit/workspace/intersection.h"
#include "test_clouds.h"

namespace exofit::workspace {
namespace {

using test::Boundary;

TEST(WorkspaceSlow, DenseBallAndTorusConverge) {
  double previous = 1.0;
  for (long n : {25000L, 100000L, 400000L}) {
    Result<Hull> h = computeConcaveHull(test::sampleBall(n, 100.0, Boundary::Sampled),
                                        {.surface = HullSurface::Skip});
    ASSERT_TRUE(h) << h.error().message;
    const double error = std::abs(h->volumeMm3 / test::ballVolume(100.0) - 1.0);
    EXPECT_LT(error, previous);
    previous = error;
  }
  EXPECT_LT(previous, 0.0025);
  Result<Hull> torus =
      computeConcaveHull(test::sampleTorus(300000, 100.0, 40.0, Boundary::Sampled));
  ASSERT_TRUE(torus);
  EXPECT_NEAR(torus->volumeMm3 / test::torusVolume(100.0, 40.0), 1.0, 0.004);
  EXPECT_EQ(torus->topology.eulerCharacteristic, 0);
}

TEST(WorkspaceSlow, MethodsAgreeAndLensAtOneHundredThousandPoints) {
  const Vertices a = test::sampleBall(100000, 100.0, Boundary::Sampled, {0, 0, 0}, 11);
  const Vertices b = test::sampleBall(100000, 100.0, Boundary::Sampled, {60, 30, 0}, 12);
  Result<Hull> pa = computeConcaveHull(a, {.method = HullMethod::Paper});
  Result<Hull> aa = computeConcaveHull(a, {.method = HullMethod::AlphaShape});
  Result<Hull> pb = computeConcaveHull(b);
  ASSERT_TRUE(pa && aa && pb);
  EXPECT_NEAR(pa->volumeMm3, aa->volumeMm3, 1e-9 * pa->volumeMm3);
  Result<SolidIntersection> x = intersectSolids(pa->surface, pb->surface);
  ASSERT_TRUE(x) << x.error().message;
  const double lens = test::lensVolume(100.0, std::hypot(60.0, 30.0));
  EXPECT_NEAR(x->volumeMm3 / lens, 1.0, 0.006);
  Result<ColumnEstimate> c =
      columnIntersectionVolume(pa->surface, pb->surface, {.columns = 1L << 21});
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->volumeMm3 / x->volumeMm3, 1.0, 2e-4);
}

}  // namespace
}  // namespace exofit::workspace
