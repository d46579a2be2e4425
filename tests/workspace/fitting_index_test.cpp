// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/workspace/fitting_index.h"

#include <gtest/gtest.h>

#include "test_clouds.h"

namespace exofit::workspace {
namespace {

using test::Boundary;

TEST(FittingIndex, EndpointsAndLinearity) {
  const FittingIndex f = *makeFittingIndex(2756.0, 4123.0, 2267.0);
  EXPECT_DOUBLE_EQ(f.at(0.0), 2267.0 / 2756.0);
  EXPECT_DOUBLE_EQ(f.at(1.0), 2267.0 / 4123.0);
  EXPECT_DOUBLE_EQ(f.p0(), f.at(0.0));
  EXPECT_DOUBLE_EQ(f.p1(), f.at(1.0));
  // A straight line: equal steps in k give equal steps in P.
  for (double k = 0.0; k <= 0.9; k += 0.1) {
    EXPECT_NEAR(f.at(k + 0.1) - f.at(k), (f.p1() - f.p0()) * 0.1, 1e-14);
    EXPECT_NEAR(f.at(k), f.p0() + k * (f.p1() - f.p0()), 1e-14);
  }
  // The paper's Table 7 (coronal clavicle): P(0) = 0.82, P(1) = 0.55 to two decimals.
  EXPECT_NEAR(f.p0(), 0.82, 0.005);
  EXPECT_NEAR(f.p1(), 0.55, 0.005);
}

TEST(FittingIndex, RejectsImpossibleVolumes) {
  EXPECT_EQ(makeFittingIndex(0.0, 1.0, 0.0).error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(makeFittingIndex(1.0, -1.0, 0.0).error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(makeFittingIndex(1.0, 2.0, 1.5).error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(makeFittingIndex(1.0, 2.0, -0.1).error().code, ErrorCode::InvalidArgument);
  EXPECT_TRUE(makeFittingIndex(1.0, 2.0, 1.0 + 1e-9));
}

// [PM18] Fig. 3: a device that engulfs the user covers all of R (P(0) = 1) and wastes the
// rest; a user engulfing the device uses all of M (P(1) = 1).
TEST(FittingIndex, EngulfingWorkspaces) {
  FitOptions o;
  Result<WorkspaceSolid> small =
      prepareWorkspace(test::sampleBall(8000, 80.0, Boundary::Sampled), o);
  Result<WorkspaceSolid> large = prepareWorkspace(
      test::sampleBall(8000, 100.0, Boundary::Sampled, Eigen::Vector3d::Zero(), 7), o);
  ASSERT_TRUE(small) << small.error().message;
  ASSERT_TRUE(large) << large.error().message;
  EXPECT_FALSE(small->wrapped);
  Result<WorkspaceFit> deviceEngulfs = fitWorkspaces(*small, *large, o);
  ASSERT_TRUE(deviceEngulfs) << deviceEngulfs.error().message;
  EXPECT_NEAR(deviceEngulfs->index.p0(), 1.0, 1e-9);
  EXPECT_NEAR(deviceEngulfs->index.p1(), small->volumeMm3() / large->volumeMm3(), 1e-9);
  EXPECT_NEAR(deviceEngulfs->index.p1(), 0.512, 0.02);
  Result<WorkspaceFit> userEngulfs = fitWorkspaces(*large, *small, o);
  ASSERT_TRUE(userEngulfs);
  EXPECT_NEAR(userEngulfs->index.p1(), 1.0, 1e-9);
  EXPECT_NEAR(userEngulfs->columnIntersectionMm3 / userEngulfs->index.intersectionMm3, 1.0, 1e-3);
}

}  // namespace
}  // namespace exofit::workspace
