// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/kinematics/parameter_derivation.h"

#include <gtest/gtest.h>

#include "exofit/kinematics/forward_kinematics.h"
#include "synthetic_subject.h"

// When the mannequin's committed samples land on main (issue 3), a test here must derive the
// parameters from each sample's truth and compare them with the anthropometry it was
// requested with (within 1 mm). Until then the synthetic subject below stands in: its joints
// are placed by the 4×4 chain at known dimensions, so the derivation must return them exactly.

namespace exofit::kinematics {
namespace {

using test::SyntheticArm;
using test::syntheticTruth;

Rigid3 someMeshFrame() {
  return makeRigid(
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).toRotationMatrix(),
      {12.0, -340.0, 55.0});
}

SubjectParameters derive(const SyntheticArm& arm, const DeviceConfig& device = {}) {
  const auto inputs = parameterInputsFromTruth(syntheticTruth(arm));
  EXPECT_TRUE(inputs) << inputs.error().message;
  const auto params = computeSubjectParameters(*inputs, device);
  EXPECT_TRUE(params) << params.error().message;
  return *params;
}

std::vector<std::string> warnings(const SubjectParameters& p) {
  std::vector<std::string> codes;
  for (const QualityFlag& f : p.qualityFlags)
    if (f.severity == FlagSeverity::Warning) codes.push_back(f.code);
  return codes;
}

class BothSides : public ::testing::TestWithParam<Side> {};

TEST_P(BothSides, ParametersFromATruthEqualTheGeometryItWasBuiltWith) {
  SyntheticArm arm;
  arm.side = GetParam();
  arm.bodyFromMesh = someMeshFrame();
  const SubjectParameters p = derive(arm);
  EXPECT_TRUE(warnings(p).empty()) << ::testing::PrintToString(warnings(p));
  const SubjectDimensions& d = p.dimensions;
  EXPECT_NEAR(d.d1Mm, arm.d1Mm, 1e-9);
  EXPECT_NEAR(d.d2Mm, arm.d2Mm, 1e-9);
  EXPECT_NEAR(d.d3Mm, arm.d3Mm, 1e-9);
  EXPECT_NEAR(d.d4Mm, arm.d4Mm, 1e-9);
  EXPECT_EQ(d.tMm, arm.tMm);
  const ChainDimensions& c = p.chain;
  EXPECT_NEAR(c.x1Mm, 0.0, 1e-9);  // the plate sits on A1
  EXPECT_NEAR(c.z1Mm, 0.0, 1e-9);
  EXPECT_EQ(c.y1Mm, -14.0);
  EXPECT_EQ(c.c2Mm, 21.89);
  EXPECT_NEAR(c.c1Mm, arm.d1Mm, 1e-9);
  EXPECT_NEAR(c.h2Mm, arm.d2Mm + 21.89 + 14.0, 1e-9);
  EXPECT_NEAR(c.b1Mm, 0.5 * arm.d3Mm, 1e-9);  // ring at mid-arm by default
  EXPECT_NEAR(c.b1Mm + c.b2Mm, arm.d3Mm, 1e-9);
  EXPECT_NEAR(c.mMm, arm.d4Mm, 1e-9);
  EXPECT_EQ(p.ringInnerRadiusMm, arm.tMm + 5.0);
  const double want[] = {arm.clavicleDeg, arm.abductionDeg, arm.flexionDeg, arm.humeralRotationDeg,
                         arm.elbowDeg};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(degrees(p.restAnglesRad[i]), want[i], 1e-9) << i;
  }
  // The SC range is measured from the rest angle; the others are chain angles.
  EXPECT_NEAR(degrees(p.jointRanges[0].minRad), arm.clavicleDeg - 5.0, 1e-9);
  EXPECT_NEAR(degrees(p.jointRanges[0].maxRad), arm.clavicleDeg + 15.0, 1e-9);
  EXPECT_NEAR(degrees(p.jointRanges[1].maxRad), 160.0, 1e-9);
  EXPECT_NEAR(degrees(p.noClavicleAngleRad), arm.clavicleDeg, 1e-9);
  // The chain at the rest angles puts the wrist where the scan has it, in the body frame.
  const SubjectTruth truth = syntheticTruth(arm);
  for (Variant v : {Variant::CoronalClavicle, Variant::NoClavicle}) {
    const auto model = modelFromParameters(p, v);
    ASSERT_TRUE(model);
    const Eigen::Vector3d wristBody =
        toBodyFrame(p.baseFrame, trackedPoint(*model, p.restAnglesRad));
    EXPECT_LT((wristBody - truth.bodyFromMesh * truth.joints.wristMm).norm(), 1e-9);
  }
  EXPECT_LT((p.jointsBody.ghMm - truth.bodyFromMesh * truth.joints.ghMm).norm(), 1e-9);
  EXPECT_EQ(p.landmarks.size(), truth.landmarksMm.size());
}

INSTANTIATE_TEST_SUITE_P(Sides, BothSides, ::testing::Values(Side::Right, Side::Left));

TEST(ParameterDerivation, LeftArmIsTheMirrorOfTheRightArm) {
  SyntheticArm right;
  SyntheticArm left = right;
  left.side = Side::Left;
  const SubjectParameters r = derive(right), l = derive(left);
  EXPECT_NEAR(r.chain.c1Mm, l.chain.c1Mm, 1e-9);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(r.restAnglesRad[i], l.restAnglesRad[i], 1e-9);
  }
  // In the body frame the left GH sits on the subject's left (−x) of the plate.
  EXPECT_GT(r.jointsBody.ghMm.x(), right.plateBodyMm.x());
  EXPECT_LT(l.jointsBody.ghMm.x(), left.plateBodyMm.x());
  EXPECT_NEAR(bodyFromBaseMatrix(l.baseFrame).determinant(), -1.0, 1e-12);
}

TEST(ParameterDerivation, Table2SubjectGivesTable2) {
  // A subject with Table 2's dimensions and a level clavicle; the ring where Table 2 has it.
  SyntheticArm arm;
  arm.d1Mm = 172.55;
  arm.d2Mm = 101.23 - 21.89 - 14.0;
  arm.d3Mm = 161.29 + 91.79;
  arm.d4Mm = 200.0;
  arm.clavicleDeg = 0.0;
  DeviceConfig device;
  device.ringPositionFraction = 161.29 / (161.29 + 91.79);
  const SubjectParameters p = derive(arm, device);
  const ChainDimensions t2 = table2Dimensions();
  EXPECT_NEAR(p.chain.c1Mm, t2.c1Mm, 1e-9);
  EXPECT_NEAR(p.chain.h2Mm, t2.h2Mm, 1e-9);
  EXPECT_NEAR(p.chain.b1Mm, t2.b1Mm, 1e-9);
  EXPECT_NEAR(p.chain.b2Mm, t2.b2Mm, 1e-9);
  EXPECT_NEAR(p.chain.mMm, t2.mMm, 1e-9);
  const JointAngles q = (JointAngles() << 0.1, 0.2, 0.3, -0.4, 1.2).finished();
  EXPECT_LT((trackedPoint(*modelFromParameters(p, Variant::CoronalClavicle), q) -
             trackedPoint(table2Model(Variant::CoronalClavicle), q))
                .norm(),
            1e-9);
}

TEST(ParameterDerivation, ClavicleLockAndTransverseRange) {
  SyntheticArm arm;
  DeviceConfig device;
  device.noClavicleLock = ClavicleLock::AtZero;
  const SubjectParameters p = derive(arm, device);
  EXPECT_EQ(p.noClavicleAngleRad, 0.0);
  const auto transverse = modelFromParameters(p, Variant::TransverseClavicle);
  EXPECT_NEAR(degrees(transverse->jointRanges()[0].minRad), -5.0, 1e-9);
  bool flagged = false;
  for (const QualityFlag& f : p.qualityFlags) flagged |= f.code == "transverse_gh_offset";
  EXPECT_TRUE(flagged);
}

TEST(ParameterDerivation, BrokenAxisRulesBecomeFlags) {
  SubjectTruth truth = syntheticTruth();
  truth.joints.elbowMm += Eigen::Vector3d(0.0, 9.0, 0.0);  // off A3 and A5
  truth.axes->a1.direction =
      Eigen::AngleAxisd(radians(10.0), Eigen::Vector3d::UnitZ()) * truth.axes->a1.direction;
  const auto p = computeSubjectParameters(*parameterInputsFromTruth(truth), {});
  ASSERT_TRUE(p) << p.error().message;
  const std::vector<std::string> codes = warnings(*p);
  for (const char* code : {"elbow_off_a3", "elbow_off_a5", "a1_not_coronal_normal"})
    EXPECT_NE(std::find(codes.begin(), codes.end(), code), codes.end()) << code;
}

TEST(ParameterDerivation, InputFlagsAreCarried) {
  auto inputs = *parameterInputsFromTruth(syntheticTruth());
  inputs.qualityFlags.push_back({"p2_low_confidence", FlagSeverity::Warning, "fold contour noisy"});
  const auto p = computeSubjectParameters(inputs, {});
  ASSERT_TRUE(p);
  EXPECT_EQ(p->qualityFlags.front().code, "p2_low_confidence");
}

TEST(ParameterDerivation, StraightElbowLeavesHumeralRotationUndetermined) {
  SyntheticArm arm;
  arm.elbowDeg = 3.0;
  const SubjectParameters p = derive(arm);
  const std::vector<std::string> codes = warnings(p);
  EXPECT_NE(std::find(codes.begin(), codes.end(), "humeral_rotation_undetermined"), codes.end());
  EXPECT_EQ(p.restAnglesRad[3], 0.0);
}

TEST(ParameterDerivation, GeometryThatCannotCarryTheChainIsRefused) {
  const auto inputs = *parameterInputsFromTruth(syntheticTruth());
  auto wrongSide = inputs;
  wrongSide.side = Side::Left;
  EXPECT_EQ(computeSubjectParameters(wrongSide, {}).error().code, ErrorCode::SideMismatch);
  auto thin = inputs;
  thin.upperArmHalfThicknessMm = 1.0;
  EXPECT_EQ(computeSubjectParameters(thin, {}).error().code, ErrorCode::NotABody);
  auto shortForearm = inputs;
  shortForearm.joints.wristMm = shortForearm.joints.elbowMm + Eigen::Vector3d(0.0, 0.0, 5.0);
  const auto e = computeSubjectParameters(shortForearm, {});
  EXPECT_EQ(e.error().code, ErrorCode::NotABody);
  EXPECT_NE(e.error().message.find("d4"), std::string::npos);
  auto nan = inputs;
  nan.joints.ghMm.x() = std::nan("");
  EXPECT_EQ(computeSubjectParameters(nan, {}).error().code, ErrorCode::NonFiniteValue);
  DeviceConfig badDevice;
  badDevice.ringPositionFraction = 1.2;
  EXPECT_EQ(computeSubjectParameters(inputs, badDevice).error().code, ErrorCode::InvalidParameters);
}

TEST(ParameterDerivation, DeterministicAcrossRuns) {
  const SubjectParameters a = derive({}), b = derive({});
  EXPECT_EQ(a.chain.c1Mm, b.chain.c1Mm);
  EXPECT_EQ(a.restAnglesRad, b.restAnglesRad);
  EXPECT_EQ(a.qualityFlags.size(), b.qualityFlags.size());
}

}  // namespace
}  // namespace exofit::kinematics
