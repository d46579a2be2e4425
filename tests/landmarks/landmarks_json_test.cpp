// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/landmarks_json.h"

#include <gtest/gtest.h>

#include "exofit/io/body_frame_json.h"
#include "exofit/io/landmark_overrides_json.h"

namespace exofit {
namespace {

LandmarkResult sampleResult() {
  LandmarkResult r;
  r.frame.bodyFromScan =
      makeRigid(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
                Eigen::Vector3d(10, -20, 30));
  r.frame.side = Side::Left;
  r.frame.confidence = 0.8;
  for (LandmarkId id : kAllLandmarks) {
    const double k = static_cast<double>(static_cast<int>(id));
    r.landmarks[id] = Landmark{Eigen::Vector3d(k, 2 * k, -k), LandmarkSource::Detected, 0.5, "m"};
    r.quality[id] = LandmarkQuality{0.5, "fit residual", 1.25 + k, "mm"};
  }
  r.landmarks[LandmarkId::P2].source = LandmarkSource::Override;
  r.axes.a3 = Axis{Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0, 1)};
  r.joints.ghMm = Eigen::Vector3d(4, 5, 6);
  r.auxiliaryMm["P7_skin"] = Eigen::Vector3d(7, 8, 9);
  r.status = DetectionStatus::LowConfidence;
  r.warnings = {"P1: low confidence"};
  r.options.p4 = P4Reading::Midpoint;
  r.options.l3 = L3Sense::TowardNeck;
  r.options.ringFraction = 0.45;
  r.options.ghDepthFraction = 0.625;
  r.options.gh = GhRule::HumerusAxis;
  r.options.elbow = ElbowRule::AxesCrossing;
  r.options.wrist = WristRule::ForearmAxis;
  r.parameterMeasures = ParameterMeasures{.backPlateMm = Eigen::Vector3d(11, -150, 1300),
                                          .ringFraction = 0.45,
                                          .upperArmHalfThicknessMm = 47.5,
                                          .halfThicknessProfile = {{0.3, 50.0}, {0.7, 44.0}}};
  return r;
}

TEST(LandmarksJson, RoundTrip) {
  io::LandmarksDocument doc{sampleResult(),    "scan.ply", std::string(64, 'a'),
                            LengthUnit::Metre, true,       "exofit test"};
  const auto back = io::landmarksFromJson(io::landmarksToJson(doc));
  ASSERT_TRUE(back) << back.error().message;
  const LandmarkResult& r = back->result;
  EXPECT_EQ(back->scanSha256, doc.scanSha256);
  EXPECT_EQ(back->scanUnit, LengthUnit::Metre);
  EXPECT_EQ(r.frame.side, Side::Left);
  EXPECT_TRUE(r.frame.bodyFromScan.isApprox(doc.result.frame.bodyFromScan, 1e-12));
  EXPECT_EQ(r.landmarks.size(), kAllLandmarks.size());
  EXPECT_EQ(r.landmarks.at(LandmarkId::P2).source, LandmarkSource::Override);
  EXPECT_EQ(r.landmarks.at(LandmarkId::P9).positionMm,
            doc.result.landmarks.at(LandmarkId::P9).positionMm);
  EXPECT_DOUBLE_EQ(r.quality.at(LandmarkId::P3).value, doc.result.quality.at(LandmarkId::P3).value);
  EXPECT_EQ(r.axes.a3.pointMm, doc.result.axes.a3.pointMm);
  EXPECT_EQ(r.joints.ghMm, doc.result.joints.ghMm);
  EXPECT_EQ(r.auxiliaryMm.at("P7_skin"), doc.result.auxiliaryMm.at("P7_skin"));
  EXPECT_EQ(r.status, DetectionStatus::LowConfidence);
  EXPECT_EQ(r.options.p4, P4Reading::Midpoint);
  EXPECT_EQ(r.options.l3, L3Sense::TowardNeck);
  EXPECT_EQ(r.options.ringFraction, 0.45);
  EXPECT_EQ(r.options.ghDepthFraction, 0.625);
  EXPECT_EQ(r.options.gh, GhRule::HumerusAxis);
  EXPECT_EQ(r.options.elbow, ElbowRule::AxesCrossing);
  EXPECT_EQ(r.options.wrist, WristRule::ForearmAxis);
  ASSERT_TRUE(r.parameterMeasures);
  EXPECT_EQ(r.parameterMeasures->backPlateMm, doc.result.parameterMeasures->backPlateMm);
  EXPECT_EQ(r.parameterMeasures->upperArmHalfThicknessMm, 47.5);
  ASSERT_EQ(r.parameterMeasures->halfThicknessProfile.size(), 2u);
  EXPECT_DOUBLE_EQ(halfThicknessAt(*r.parameterMeasures, 0.5), 47.0);
  // Without the measures (the back not in the scan) the document still round-trips.
  doc.result.parameterMeasures.reset();
  const auto without = io::landmarksFromJson(io::landmarksToJson(doc));
  ASSERT_TRUE(without) << without.error().message;
  EXPECT_FALSE(without->result.parameterMeasures);
}

TEST(LandmarksJson, CorruptDocumentsNameTheField) {
  io::LandmarksDocument doc{sampleResult(), "scan.ply", "x", LengthUnit::Millimetre, true, ""};
  std::string text = io::landmarksToJson(doc);
  EXPECT_EQ(io::landmarksFromJson("{").error().code, ErrorCode::MalformedFile);
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return io::landmarksFromJson(t);
  };
  const auto badUnits = replaced("\"units\": \"mm\"", "\"units\": \"m\"");
  ASSERT_FALSE(badUnits);
  EXPECT_EQ(badUnits.error().code, ErrorCode::SchemaMismatch);
  const auto badName = replaced("\"P10\"", "\"P12\"");
  ASSERT_FALSE(badName);
  EXPECT_EQ(badName.error().code, ErrorCode::SchemaMismatch);
  EXPECT_NE(badName.error().message.find("P12"), std::string::npos);
  const auto badProfile =
      replaced("\"half_thickness_profile\": [", "\"half_thickness_profile\": [[0.9, 1.0],");
  ASSERT_FALSE(badProfile);
  EXPECT_EQ(badProfile.error().code, ErrorCode::SchemaMismatch);
  EXPECT_NE(badProfile.error().message.find("ascend"), std::string::npos);
  const auto noT = replaced("\"upper_arm_half_thickness_mm\"", "\"t_mm\"");
  ASSERT_FALSE(noT);
  EXPECT_EQ(noT.error().code, ErrorCode::SchemaMismatch);
  EXPECT_NE(noT.error().message.find("upper_arm_half_thickness_mm"), std::string::npos);
  const auto badRule = replaced("\"humerus_axis\"", "\"humerus\"");
  ASSERT_FALSE(badRule);
  EXPECT_EQ(badRule.error().code, ErrorCode::SchemaMismatch);
  EXPECT_NE(badRule.error().message.find("gh_rule"), std::string::npos);
  // Files written before the rules existed read as the paper's rules.
  const auto older = replaced("\"gh_rule\": \"humerus_axis\",", "");
  ASSERT_TRUE(older) << older.error().message;
  EXPECT_EQ(older->result.options.gh, GhRule::DeltoidMidpoint);
  // The GH depth: absent is the paper's midpoint; outside 0–1 is named.
  const auto noDepth = replaced("\"gh_depth_fraction\": 0.625,", "");
  ASSERT_TRUE(noDepth) << noDepth.error().message;
  EXPECT_EQ(noDepth->result.options.ghDepthFraction, 0.5);
  const auto badDepth = replaced("\"gh_depth_fraction\": 0.625", "\"gh_depth_fraction\": 1.5");
  ASSERT_FALSE(badDepth);
  EXPECT_EQ(badDepth.error().code, ErrorCode::SchemaMismatch);
  EXPECT_NE(badDepth.error().message.find("gh_depth_fraction"), std::string::npos);
}

TEST(OverridesJson, RoundTripAndErrors) {
  LandmarkOverrides o;
  o.positionsMm[LandmarkId::P4Prime] = Eigen::Vector3d(1.5, -2, 3);
  o.positionsMm[LandmarkId::P7] = Eigen::Vector3d(4, 5, 6.25);
  std::string sha;
  const auto back = io::overridesFromJson(io::overridesToJson(o, "abc"), &sha);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(sha, "abc");
  EXPECT_EQ(back->positionsMm, o.positionsMm);
  const auto wrongFrame = io::overridesFromJson(
      R"({"schema":"exofit.landmark_overrides","schema_version":1,"units":"mm","frame":"body","landmarks_mm":{}})");
  ASSERT_FALSE(wrongFrame);
  EXPECT_EQ(wrongFrame.error().code, ErrorCode::SchemaMismatch);
  const auto nonFinite = io::overridesFromJson(
      R"({"schema":"exofit.landmark_overrides","schema_version":1,"units":"mm","frame":"scan","landmarks_mm":{"P1":[1,2,"x"]}})");
  ASSERT_FALSE(nonFinite);
  EXPECT_EQ(nonFinite.error().code, ErrorCode::SchemaMismatch);
}

TEST(FrameJson, ReadsFrameAndLandmarksDocuments) {
  io::GivenFrame f{sampleResult().frame.bodyFromScan, Side::Right};
  const auto back = io::frameFromJson(io::frameToJson(f));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_TRUE(back->bodyFromScan.isApprox(f.bodyFromScan, 1e-12));
  EXPECT_EQ(back->side, Side::Right);
  io::LandmarksDocument doc{sampleResult(), "scan.ply", "x", LengthUnit::Millimetre, true, ""};
  const auto fromLandmarks = io::frameFromJson(io::landmarksToJson(doc));
  ASSERT_TRUE(fromLandmarks) << fromLandmarks.error().message;
  EXPECT_EQ(fromLandmarks->side, Side::Left);
  const auto notRigid = io::frameFromJson(
      R"({"schema":"exofit.frame","schema_version":1,"units":"mm","body_from_scan":[[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]})");
  ASSERT_FALSE(notRigid);
  EXPECT_EQ(notRigid.error().code, ErrorCode::SchemaMismatch);
}

}  // namespace
}  // namespace exofit
