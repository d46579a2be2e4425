// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <numbers>

#include "exofit/cadgen/exoskeleton_parts.h"

namespace exofit::cadgen {
namespace {

SubjectParameters parameters() {
  SubjectParameters p;
  p.subjectId = "layout_test";
  p.side = Side::Left;
  // The scan is rotated 30° about z and moved: body ← source.
  p.bodyFromSource = makeRigid(
      Eigen::AngleAxisd(std::numbers::pi / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
      Eigen::Vector3d(10, -20, 900));
  p.jointsBody = {{-20, 80, 450}, {-185, 0, 460}, {-350, 0, 220}, {-350, 250, 220}};
  const Eigen::Vector3d down = (p.jointsBody.elbowMm - p.jointsBody.ghMm).normalized();
  p.axesBody.a1 = {p.jointsBody.scMm, Eigen::Vector3d::UnitY()};
  p.axesBody.a2 = {{-165, 0, 440}, Eigen::Vector3d::UnitY()};
  p.axesBody.a3 = {p.jointsBody.ghMm, down};
  p.axesBody.a4 = {p.jointsBody.ghMm, Eigen::Vector3d::UnitY().cross(down).normalized()};
  p.axesBody.a5 = {p.jointsBody.elbowMm, down.cross(Eigen::Vector3d::UnitY()).normalized()};
  p.dimensions.tMm = 44.0;
  p.ringInnerRadiusMm = 49.0;
  p.chain.b1Mm = 150.0;
  return p;
}

TEST(PartLayout, ParametersAreCarriedFromTheBodyFrameIntoTheScanFrame) {
  const SubjectParameters p = parameters();
  const Result<PartLayout> l = layoutFromParameters(p);
  ASSERT_TRUE(l) << l.error().message;
  EXPECT_EQ(l->side, Side::Left);
  EXPECT_EQ(l->subjectId, "layout_test");
  // Mapping back with bodyFromScan gives the body-frame values.
  EXPECT_LT((l->bodyFromScan * l->joints.ghMm - p.jointsBody.ghMm).norm(), 1e-9);
  EXPECT_LT((l->bodyFromScan * l->joints.wristMm - p.jointsBody.wristMm).norm(), 1e-9);
  EXPECT_LT((l->bodyFromScan * l->axes.a3.pointMm - p.axesBody.a3.pointMm).norm(), 1e-9);
  EXPECT_LT((l->bodyFromScan.linear() * l->axes.a5.direction - p.axesBody.a5.direction).norm(),
            1e-12);
  EXPECT_NEAR(l->axes.a4.direction.norm(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(l->upperArmHalfThicknessMm, 44.0);
  EXPECT_DOUBLE_EQ(l->ringPositionMm, 150.0);
  EXPECT_DOUBLE_EQ(l->ringClearanceMm, 5.0);
}

TEST(PartLayout, RefusesParametersWithoutARing) {
  SubjectParameters p = parameters();
  p.dimensions.tMm = 0.0;
  EXPECT_EQ(layoutFromParameters(p).error().code, ErrorCode::InvalidParameters);
  p = parameters();
  p.ringInnerRadiusMm = 40.0;  // below t: the ring would cut the arm
  EXPECT_EQ(layoutFromParameters(p).error().code, ErrorCode::InvalidParameters);
}

TEST(PartLayout, TruthWithoutAxesOrThicknessIsMissingData) {
  SubjectTruth t;
  EXPECT_EQ(layoutFromTruth(t).error().code, ErrorCode::MissingData);
  t.axes = AxisSet{};
  EXPECT_EQ(layoutFromTruth(t).error().code, ErrorCode::MissingData);
  t.dimensions = SubjectDimensions{};
  t.dimensions->tMm = 40.0;
  const Result<PartLayout> l = layoutFromTruth(t, 4.0);
  ASSERT_TRUE(l) << l.error().message;
  EXPECT_DOUBLE_EQ(l->ringClearanceMm, 4.0);
}

}  // namespace
}  // namespace exofit::cadgen
