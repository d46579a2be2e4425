// SPDX-License-Identifier: GPL-3.0-or-later
// Parameters from detected landmarks (issue 4 → issue 5): a landmark result that carries the same
// geometry as a truth file must give the same parameters; what the landmarks lack is named.
#include <gtest/gtest.h>

#include "exofit/core/parameter_inputs.h"
#include "exofit/kinematics/parameter_derivation.h"
#include "synthetic_subject.h"

namespace exofit::kinematics {
namespace {

using test::SyntheticArm;
using test::syntheticTruth;

// What exofit landmarks would report for the synthetic subject: its joints, axes, frame, the
// back plate and a t profile that rises linearly along the arm (t at mid-arm = arm.tMm).
LandmarkResult landmarksOf(const SubjectTruth& truth, double tMm) {
  LandmarkResult r;
  r.frame = BodyFrame{truth.bodyFromMesh, truth.side, 0.9};
  r.joints = truth.joints;
  r.axes = *truth.axes;
  for (const auto& [id, p] : truth.landmarksMm)
    r.landmarks[id] = Landmark{
        .positionMm = p, .source = LandmarkSource::Detected, .confidence = 0.8, .measure = "test"};
  ParameterMeasures m;
  m.backPlateMm = truth.pointsMm.at("back_plate");
  m.ringFraction = 0.5;
  m.upperArmHalfThicknessMm = tMm;
  for (int k = 0; k <= 4; ++k) {
    const double f = 0.3 + 0.1 * k;
    m.halfThicknessProfile.emplace_back(f, tMm + 20.0 * (f - 0.5));
  }
  r.parameterMeasures = m;
  return r;
}

class Sides : public ::testing::TestWithParam<Side> {};

TEST_P(Sides, LandmarksGiveTheParametersOfTheTruthTheyCarry) {
  SyntheticArm arm;
  arm.side = GetParam();
  arm.bodyFromMesh = makeRigid(
      Eigen::AngleAxisd(-1.1, Eigen::Vector3d(0.3, 1.0, -0.4).normalized()).toRotationMatrix(),
      {-250.0, 40.0, 900.0});
  const SubjectTruth truth = syntheticTruth(arm);
  const auto fromTruth = parameterInputsFromTruth(truth);
  ASSERT_TRUE(fromTruth) << fromTruth.error().message;
  const auto fromLandmarks =
      parameterInputsFromLandmarks(landmarksOf(truth, arm.tMm), std::string(64, 'c'));
  ASSERT_TRUE(fromLandmarks) << fromLandmarks.error().message;
  EXPECT_EQ(fromLandmarks->inputKind, "landmarks");
  EXPECT_EQ(fromLandmarks->sourceScanSha256, std::string(64, 'c'));
  EXPECT_EQ(fromLandmarks->side, arm.side);
  EXPECT_TRUE(fromLandmarks->qualityFlags.empty());
  const auto a = computeSubjectParameters(*fromTruth, {});
  const auto b = computeSubjectParameters(*fromLandmarks, {});
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_NEAR(b->dimensions.d1Mm, a->dimensions.d1Mm, 1e-9);
  EXPECT_NEAR(b->dimensions.d2Mm, a->dimensions.d2Mm, 1e-9);
  EXPECT_NEAR(b->dimensions.d3Mm, a->dimensions.d3Mm, 1e-9);
  EXPECT_NEAR(b->dimensions.d4Mm, a->dimensions.d4Mm, 1e-9);
  EXPECT_NEAR(b->dimensions.tMm, arm.tMm, 1e-9);
  for (int i = 0; i < kJointCount; ++i)
    EXPECT_NEAR(b->restAnglesRad[i], a->restAnglesRad[i], 1e-9) << jointName(i);
}

INSTANTIATE_TEST_SUITE_P(BothSides, Sides, ::testing::Values(Side::Right, Side::Left));

TEST(ParametersFromLandmarks, TIsTakenAtTheDevicesRingPosition) {
  const SubjectTruth truth = syntheticTruth({});
  const LandmarkResult r = landmarksOf(truth, 45.0);
  // The profile rises 20 mm per unit fraction: 0.4 → 43, 0.65 → 48, beyond its ends it is held.
  EXPECT_NEAR(parameterInputsFromLandmarks(r, "", 0.4)->upperArmHalfThicknessMm, 43.0, 1e-9);
  EXPECT_NEAR(parameterInputsFromLandmarks(r, "", 0.65)->upperArmHalfThicknessMm, 48.0, 1e-9);
  EXPECT_NEAR(parameterInputsFromLandmarks(r, "", 0.9)->upperArmHalfThicknessMm, 49.0, 1e-9);
  EXPECT_EQ(parameterInputsFromLandmarks(r, "", 1.0).error().code, ErrorCode::InvalidParameters);
  EXPECT_EQ(parameterInputsFromLandmarks(r, "", 0.0).error().code, ErrorCode::InvalidParameters);
}

TEST(ParametersFromLandmarks, MissingMeasuresAreNamedAndLowConfidenceIsFlagged) {
  const SubjectTruth truth = syntheticTruth({});
  LandmarkResult r = landmarksOf(truth, 45.0);
  r.landmarks[LandmarkId::P7] = Landmark{.positionMm = truth.joints.elbowMm,
                                         .source = LandmarkSource::Detected,
                                         .confidence = 0.1,
                                         .measure = "olecranon bulge contrast 0.2 mm"};
  const auto flagged = parameterInputsFromLandmarks(r, "");
  ASSERT_TRUE(flagged);
  ASSERT_EQ(flagged->qualityFlags.size(), 1u);
  EXPECT_NE(flagged->qualityFlags[0].message.find("confidence 0.10"), std::string::npos);
  r.parameterMeasures.reset();
  const auto missing = parameterInputsFromLandmarks(r, "");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::MissingData);
  EXPECT_NE(missing.error().message.find("re-run exofit landmarks"), std::string::npos);
}

}  // namespace
}  // namespace exofit::kinematics
