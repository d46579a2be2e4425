// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/workspace/analytical_workspace.h"

#include <gtest/gtest.h>

#include <numbers>

#include "exofit/core/angles.h"
#include "exofit/kinematics/batch_fk.h"
#include "exofit/kinematics/forward_kinematics.h"
#include "exofit/workspace/concave_hull.h"

namespace exofit::workspace {
namespace {

using kinematics::ExoskeletonModel;
using kinematics::Variant;

// The Table 2 chain with γ1 over −20…20°, so that a 20° grid holds γ1 = 0 (the no-clavicle
// variant's fixed angle).
ExoskeletonModel symmetricClavicleModel(Variant variant) {
  kinematics::ModelSpec spec = kinematics::table2Model(variant).spec();
  spec.jointRanges[0] = {radians(-20.0), radians(20.0)};
  return *ExoskeletonModel::create(spec);
}

TEST(AnalyticalWorkspace, GridCountsFollowTheStepAndEveryPointIsTheClosedForm) {
  const ExoskeletonModel model = kinematics::table2Model(Variant::CoronalClavicle);
  // Table 4 spans 20°, 200°, 240°, 120° and the elbow's 145°: at 30° that is 2, 8, 9, 5, 6.
  Result<AnalyticalWorkspace> w = computeAnalyticalWorkspace(model, {.gridStepRad = radians(30.0)});
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_EQ(w->gridSamples, (std::array<int, kJointCount>{2, 8, 9, 5, 6}));
  EXPECT_EQ(w->poses, 2 * 8 * 9 * 5 * 6);
  ASSERT_EQ(w->cloud.size(), w->poses);
  EXPECT_EQ(w->sampling, "grid 30° (2×8×9×5×6 = 4320 poses)");
  const kinematics::JointGrid grid = kinematics::gridOverRanges(model, w->gridSamples);
  for (std::size_t i : {std::size_t{0}, std::size_t{1}, std::size_t{777}, std::size_t{4319}}) {
    const Eigen::Vector3d want = kinematics::trackedPoint(model, grid.pose(i));
    EXPECT_LT((w->cloud.points.row(static_cast<Eigen::Index>(i)).transpose() - want).norm(), 1e-9)
        << i;
  }
  // The grid's ends are the ranges' ends.
  EXPECT_DOUBLE_EQ(grid.samplesRad[1].front(), model.jointRanges()[1].minRad);
  EXPECT_DOUBLE_EQ(grid.samplesRad[1].back(), model.jointRanges()[1].maxRad);
}

TEST(AnalyticalWorkspace, NoClavicleSweepsOneClavicleAngle) {
  Result<AnalyticalWorkspace> w = computeAnalyticalWorkspace(
      kinematics::table2Model(Variant::NoClavicle), {.gridStepRad = radians(30.0)});
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_EQ(w->gridSamples[0], 1);
  EXPECT_EQ(w->poses, 8 * 9 * 5 * 6);
}

TEST(AnalyticalWorkspace, QuasiRandomPosesAreTheSequenceOverTheRangeBox) {
  const ExoskeletonModel model = kinematics::table2Model(Variant::TransverseClavicle);
  Result<AnalyticalWorkspace> w =
      computeAnalyticalWorkspace(model, {.sampling = SweepSampling::QuasiRandom, .samples = 1000});
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_EQ(w->cloud.size(), 1000);
  EXPECT_EQ(w->sampling, "sobol 1000 poses");
  const Eigen::MatrixXd u = quasiRandomPoints(QuasiRandomSequence::Sobol, 1000, kJointCount);
  for (Eigen::Index i : {0, 1, 500, 999}) {
    JointAngles pose;
    for (int j = 0; j < kJointCount; ++j) {
      const JointRange& r = model.jointRanges()[j];
      pose[j] = r.minRad + u(i, j) * (r.maxRad - r.minRad);
    }
    EXPECT_LT((w->cloud.points.row(i).transpose() - kinematics::trackedPoint(model, pose)).norm(),
              1e-9)
        << i;
  }
}

TEST(AnalyticalWorkspace, ElbowOverrideReplacesTheElbowRange) {
  Result<AnalyticalWorkspace> w = computeAnalyticalWorkspace(
      kinematics::table2Model(Variant::CoronalClavicle),
      {.gridStepRad = radians(30.0), .elbowRangeRad = JointRange{0.0, 0.0}});
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_EQ(w->gridSamples[4], 1);
  EXPECT_EQ(w->rangesRad[4].maxRad, 0.0);
  // With the elbow straight (γ5 = 0) eqs. 6–8 put the wrist b1 + b2 + m from the GH centre
  // (c1·cos γ1 + x1, h2 − c2 + y1, c1·sin γ1 + z1), whatever γ2, γ3 and γ4.
  const ExoskeletonModel model = kinematics::table2Model(Variant::CoronalClavicle);
  const auto& d = model.dimensions();
  const kinematics::JointGrid grid = kinematics::gridOverRanges(model, w->gridSamples);
  for (Eigen::Index i = 0; i < w->cloud.size(); ++i) {
    const double g1 = grid.pose(static_cast<std::size_t>(i))[0];
    const Eigen::Vector3d gh(d.c1Mm * std::cos(g1) + d.x1Mm, d.h2Mm - d.c2Mm + d.y1Mm,
                             d.c1Mm * std::sin(g1) + d.z1Mm);
    EXPECT_NEAR((w->cloud.points.row(i).transpose() - gh).norm(), d.b1Mm + d.b2Mm + d.mMm, 1e-9);
  }
}

TEST(AnalyticalWorkspace, BadSamplingIsNamed) {
  const ExoskeletonModel model = kinematics::table2Model(Variant::CoronalClavicle);
  for (const SweepOptions& o :
       {SweepOptions{.gridStepRad = 0.0}, SweepOptions{.gridStepRad = radians(181.0)},
        SweepOptions{.gridStepRad = std::numeric_limits<double>::quiet_NaN()},
        SweepOptions{.sampling = SweepSampling::QuasiRandom, .samples = 3},
        SweepOptions{.gridStepRad = radians(1.0), .maxPoses = 1000000},
        SweepOptions{.elbowRangeRad = JointRange{radians(90.0), radians(10.0)}}}) {
    Result<AnalyticalWorkspace> w = computeAnalyticalWorkspace(model, o);
    ASSERT_FALSE(w);
    EXPECT_EQ(w.error().code, ErrorCode::InvalidArgument) << w.error().message;
  }
  Result<AnalyticalWorkspace> big =
      computeAnalyticalWorkspace(model, {.gridStepRad = radians(1.0), .maxPoses = 1000000});
  EXPECT_NE(big.error().message.find("quasi-random"), std::string::npos) << big.error().message;
}

TEST(AnalyticalWorkspace, TheClavicleOnlyAddsVolume) {
  // With γ1 = 0 on the coronal grid, the no-clavicle cloud is a subset of the coronal one, so
  // its convex hull cannot be larger; [PM18] Table 6 has the coronal workspace 31 % larger.
  const SweepOptions o{.gridStepRad = radians(20.0)};
  Result<AnalyticalWorkspace> none =
      computeAnalyticalWorkspace(symmetricClavicleModel(Variant::NoClavicle), o);
  Result<AnalyticalWorkspace> coronal =
      computeAnalyticalWorkspace(symmetricClavicleModel(Variant::CoronalClavicle), o);
  ASSERT_TRUE(none && coronal);
  EXPECT_EQ(coronal->poses, 3 * none->poses);
  const HullOptions convex{.alphaRadiusMm = 1e6, .surface = HullSurface::Skip};
  Result<Hull> a = computeConcaveHull(none->cloud.points, convex);
  Result<Hull> b = computeConcaveHull(coronal->cloud.points, convex);
  ASSERT_TRUE(a && b);
  EXPECT_GT(b->convexHullVolumeMm3, a->convexHullVolumeMm3 * 1.02);
  // Every no-clavicle point is one of the coronal points (γ1 = 0 is the middle sample).
  for (Eigen::Index i = 0; i < none->cloud.size(); i += 97) {
    const Eigen::Index j = none->cloud.size() + i;  // the γ1 = 0 block comes second
    EXPECT_LT((none->cloud.points.row(i) - coronal->cloud.points.row(j)).norm(), 1e-9) << i;
  }
}

TEST(AnalyticalWorkspace, DeterministicWithAnyThreadCount) {
  const ExoskeletonModel model = kinematics::table2Model(Variant::CoronalClavicle);
  for (SweepSampling s : {SweepSampling::Grid, SweepSampling::QuasiRandom}) {
    Result<AnalyticalWorkspace> a = computeAnalyticalWorkspace(
        model, {.sampling = s, .gridStepRad = radians(25.0), .samples = 5000, .threads = 1});
    Result<AnalyticalWorkspace> b = computeAnalyticalWorkspace(
        model, {.sampling = s, .gridStepRad = radians(25.0), .samples = 5000, .threads = 0});
    ASSERT_TRUE(a && b);
    EXPECT_TRUE(a->cloud.points == b->cloud.points);
  }
}

}  // namespace
}  // namespace exofit::workspace
