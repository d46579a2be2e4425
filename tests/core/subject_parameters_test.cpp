// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/subject_parameters.h"

#include <gtest/gtest.h>

#include "exofit/core/parameter_inputs.h"

namespace exofit {
namespace {

TEST(SubjectParameters, Table2AndItsTable3Dimensions) {
  const ChainDimensions c = table2Dimensions();
  const SubjectDimensions d = dimensionsOfChain(c);
  EXPECT_DOUBLE_EQ(d.d1Mm, 172.55);
  EXPECT_NEAR(d.d2Mm, 101.23 - 21.89 - 14.0, 1e-12);
  EXPECT_NEAR(d.d3Mm, 253.08, 1e-12);
  EXPECT_DOUBLE_EQ(d.d4Mm, 200.0);
}

TEST(SubjectParameters, BaseFrameMirrorsTheLeftArm) {
  const Eigen::Vector3d origin(10, -100, 1300), p(-150, 20, 1320);
  for (Side side : {Side::Right, Side::Left}) {
    const KinematicBaseFrame f{.originBodyMm = origin, .side = side};
    const Eigen::Vector3d base = toBaseFrame(f, p);
    EXPECT_LT((toBodyFrame(f, base) - p).norm(), 1e-12);
    EXPECT_LT(((bodyFromBaseMatrix(f) * base.homogeneous()).head<3>() - p).norm(), 1e-12);
    EXPECT_NEAR(base.x(), lateralSign(side) * (p.x() - origin.x()), 1e-12);
    EXPECT_NEAR(base.z(), p.z() - origin.z(), 1e-12);
  }
  // A point on the subject's left is lateral (+x) in a left arm's base frame.
  EXPECT_GT(toBaseFrame({.originBodyMm = origin, .side = Side::Left}, p).x(), 0.0);
}

SubjectParameters consistent() {
  SubjectParameters p;
  p.chain = table2Dimensions();
  p.chain.tMm = 40.0;
  p.dimensions = dimensionsOfChain(p.chain);
  p.ringInnerRadiusMm = 45.0;
  p.jointRanges = table4JointRanges();
  return p;
}

TEST(SubjectParameters, ValidationNamesTheBrokenField) {
  EXPECT_TRUE(validateSubjectParameters(consistent()));
  SubjectParameters p = consistent();
  p.dimensions.d1Mm += 1.0;
  EXPECT_NE(validateSubjectParameters(p).error().message.find("d1 = c1"), std::string::npos);
  p = consistent();
  p.chain.b2Mm = 0.0;
  EXPECT_NE(validateSubjectParameters(p).error().message.find("chain.b2"), std::string::npos);
  p = consistent();
  p.restAnglesRad[4] = 4.0;
  EXPECT_NE(validateSubjectParameters(p).error().message.find("rest_angles.elbow"),
            std::string::npos);
  p = consistent();
  p.sourceScanSha256 = std::string(64, 'A');  // upper case is not the canonical form
  EXPECT_EQ(validateSubjectParameters(p).error().code, ErrorCode::InvalidParameters);
  p.sourceScanSha256 = std::string(64, 'f');
  EXPECT_TRUE(validateSubjectParameters(p));
}

TEST(ParameterInputs, FromTruthNeedsAxesPlateAndThickness) {
  SubjectTruth t;
  t.subjectId = "x";
  EXPECT_EQ(parameterInputsFromTruth(t).error().code, ErrorCode::MissingData);
  t.axes = AxisSet{};
  const auto noPlate = parameterInputsFromTruth(t);
  EXPECT_NE(noPlate.error().message.find("back_plate"), std::string::npos);
  t.pointsMm["back_plate"] = {0, -100, 1300};
  const auto noT = parameterInputsFromTruth(t);
  EXPECT_NE(noT.error().message.find("half-thickness"), std::string::npos);
  t.parameters["upper_arm_half_thickness_mm"] = 42.0;
  t.provenance["scan_sha256"] = std::string(64, '0');
  t.landmarksMm[LandmarkId::P7] = {1, 2, 3};
  const auto in = parameterInputsFromTruth(t);
  ASSERT_TRUE(in) << in.error().message;
  EXPECT_EQ(in->upperArmHalfThicknessMm, 42.0);
  EXPECT_EQ(in->sourceScanSha256, std::string(64, '0'));
  EXPECT_EQ(in->inputKind, "truth");
  EXPECT_EQ(in->landmarks.at(LandmarkId::P7).source, LandmarkSource::Truth);
  t.dimensions = SubjectDimensions{.tMm = 44.0};
  EXPECT_EQ(parameterInputsFromTruth(t)->upperArmHalfThicknessMm, 44.0);
}

}  // namespace
}  // namespace exofit
