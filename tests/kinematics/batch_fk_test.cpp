// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/kinematics/batch_fk.h"

#include <gtest/gtest.h>

#include <random>

#include "exofit/kinematics/forward_kinematics.h"

namespace exofit::kinematics {
namespace {

JointGrid unevenGrid() {
  // Different counts per joint catch index-order mistakes.
  JointGrid g;
  const std::array<int, 5> counts{3, 4, 5, 2, 7};
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < counts[static_cast<size_t>(j)]; ++i)
      g.samplesRad[static_cast<size_t>(j)].push_back(angle(rng));
  return g;
}

ExoskeletonModel offsetModel(Variant v) {
  ChainDimensions d = table2Dimensions();
  d.x1Mm = 3.0;
  d.z1Mm = -4.0;
  d.h1Mm = 30.0;
  d.tMm = 45.0;
  d.e1Mm = 12.0;
  d.a1Mm = 20.0;
  d.a2Mm = 70.0;
  return *ExoskeletonModel::create({.dimensions = d, .variant = v, .fixedClavicleRad = 0.2});
}

TEST(BatchFk, GridPoseOrderHasTheLastJointFastest) {
  const JointGrid g = unevenGrid();
  EXPECT_EQ(g.poseCount(), 3u * 4u * 5u * 2u * 7u);
  EXPECT_EQ(g.pose(0)[4], g.samplesRad[4][0]);
  EXPECT_EQ(g.pose(1)[4], g.samplesRad[4][1]);
  EXPECT_EQ(g.pose(7)[3], g.samplesRad[3][1]);
  EXPECT_EQ(g.pose(g.poseCount() - 1)[0], g.samplesRad[0][2]);
}

TEST(BatchFk, GridEqualsPoseByPoseForEveryVariantAndMethod) {
  const JointGrid g = unevenGrid();
  for (Variant v : {Variant::NoClavicle, Variant::CoronalClavicle, Variant::TransverseClavicle}) {
    const ExoskeletonModel model = offsetModel(v);
    const Vertices closed = computeGridFk(model, g, {.method = FkMethod::ClosedForm, .threads = 1});
    const Vertices chain = computeGridFk(model, g, {.method = FkMethod::Chain, .threads = 1});
    ASSERT_EQ(closed.rows(), static_cast<Eigen::Index>(g.poseCount()));
    double worst = 0.0;
    for (std::size_t i = 0; i < g.poseCount(); ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      const Eigen::Vector3d p = trackedPointByChain(model, g.pose(i));
      worst = std::max(worst, (closed.row(row).transpose() - p).norm());
      worst = std::max(worst, (chain.row(row).transpose() - p).norm());
    }
    EXPECT_LT(worst, 1e-9) << variantName(v);
  }
}

TEST(BatchFk, ThreadCountDoesNotChangeTheResult) {
  // Large enough to be split: 2·6·6·6·400 poses.
  const ExoskeletonModel model = offsetModel(Variant::CoronalClavicle);
  const JointGrid g = gridOverRanges(model, {2, 6, 6, 6, 400});
  ASSERT_GT(g.poseCount(), 100000u);
  const Vertices one = computeGridFk(model, g, {.threads = 1});
  const Vertices two = computeGridFk(model, g, {.threads = 2});
  const Vertices all = computeGridFk(model, g);
  EXPECT_EQ(one, two);  // bitwise: each pose is computed the same way
  EXPECT_EQ(one, all);
  Vertices reused = Vertices::Zero(static_cast<Eigen::Index>(g.poseCount()), 3);
  computeGridFkInto(model, g, reused, {.threads = 2});
  EXPECT_EQ(one, reused);
}

TEST(BatchFk, GridOverRangesSpansEachRange) {
  const ExoskeletonModel model = table2Model(Variant::CoronalClavicle);
  const JointGrid g = gridOverRanges(model, {3, 5, 1, 2, 9});
  EXPECT_DOUBLE_EQ(g.samplesRad[0].front(), model.jointRanges()[0].minRad);
  EXPECT_DOUBLE_EQ(g.samplesRad[0].back(), model.jointRanges()[0].maxRad);
  EXPECT_EQ(g.samplesRad[1].size(), 5u);
  EXPECT_DOUBLE_EQ(g.samplesRad[2][0],
                   0.5 * (model.jointRanges()[2].minRad + model.jointRanges()[2].maxRad));
  const JointGrid none = gridOverRanges(model.withVariant(Variant::NoClavicle), {3, 5, 1, 2, 9});
  ASSERT_EQ(none.samplesRad[0].size(), 1u);
  EXPECT_EQ(none.samplesRad[0][0], 0.0);
  EXPECT_EQ(none.poseCount(), 5u * 2u * 9u);
}

TEST(BatchFk, PoseListMatchesSinglePoses) {
  const ExoskeletonModel model = offsetModel(Variant::TransverseClavicle);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  PoseList poses(50000, 5);
  for (Eigen::Index i = 0; i < poses.rows(); ++i)
    for (int j = 0; j < 5; ++j) poses(i, j) = angle(rng);
  const Vertices closed = computeBatchFk(model, poses, {.threads = 2});
  const Vertices chain = computeBatchFk(model, poses, {.method = FkMethod::Chain, .threads = 1});
  for (Eigen::Index i = 0; i < poses.rows(); i += 997) {
    const JointAngles q = poses.row(i).transpose();
    EXPECT_EQ(closed.row(i).transpose(), trackedPoint(model, q));
  }
  EXPECT_LT((closed - chain).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(BatchFk, EmptyGridGivesNoPoints) {
  JointGrid g = unevenGrid();
  g.samplesRad[2].clear();
  EXPECT_EQ(g.poseCount(), 0u);
  EXPECT_EQ(computeGridFk(table2Model(Variant::CoronalClavicle), g).rows(), 0);
}

}  // namespace
}  // namespace exofit::kinematics
