// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/truth_json.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace exofit::io {
namespace {

SubjectTruth sampleTruth() {
  SubjectTruth t;
  t.subjectId = "unit";
  t.generator = "test";
  t.side = Side::Left;
  t.meshUnit = LengthUnit::Metre;
  t.bodyFromMesh = rotationAbout({1, 2, 3}, {0, 1, 1}, 0.4);
  t.joints = {.scMm = {1, 2, 3},
              .ghMm = {150, 2, 3},
              .elbowMm = {160, 2, -290},
              .wristMm = {160, 250, -290}};
  t.landmarksMm[LandmarkId::P4Prime] = {150, 2, 3};
  t.axes = AxisSet{};
  t.axes->a3 = Axis{.pointMm = {150, 2, 3}, .direction = {0, 0, -1}};
  t.dimensions = SubjectDimensions{.d1Mm = 149, .d2Mm = 60, .d3Mm = 293, .d4Mm = 248, .tMm = 45};
  t.pose["abduction_deg"] = 35;
  t.parameters["stature_mm"] = 1750;
  t.pointsMm["back_plate"] = {1, -100, 3};
  t.provenance["seed"] = "7";
  return t;
}

TEST(TruthJson, RoundTripKeepsEveryField) {
  const SubjectTruth t = sampleTruth();
  const auto back = truthFromJson(truthToJson(t));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->subjectId, "unit");
  EXPECT_EQ(back->side, Side::Left);
  EXPECT_EQ(back->meshUnit, LengthUnit::Metre);
  EXPECT_TRUE(back->bodyFromMesh.isApprox(t.bodyFromMesh, 1e-12));
  EXPECT_EQ(back->joints.elbowMm, t.joints.elbowMm);
  EXPECT_EQ(back->landmarksMm.at(LandmarkId::P4Prime), t.landmarksMm.at(LandmarkId::P4Prime));
  ASSERT_TRUE(back->axes);
  EXPECT_EQ(back->axes->a3.direction, Eigen::Vector3d(0, 0, -1));
  ASSERT_TRUE(back->dimensions);
  EXPECT_EQ(back->dimensions->d3Mm, 293);
  EXPECT_EQ(back->pose.at("abduction_deg"), 35);
  EXPECT_EQ(back->pointsMm.at("back_plate"), t.pointsMm.at("back_plate"));
  EXPECT_EQ(back->provenance.at("seed"), "7");
}

TEST(TruthJson, TransformMovesPointsAndFrameTogether) {
  const SubjectTruth t = sampleTruth();
  const Rigid3 move =
      makeRigid(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix(), {5, 6, 7});
  const SubjectTruth moved = transformTruth(t, move);
  // The body-frame position of a joint does not depend on where the mesh is.
  EXPECT_LT((moved.bodyFromMesh * moved.joints.ghMm - t.bodyFromMesh * t.joints.ghMm).norm(), 1e-9);
  EXPECT_NEAR(distanceToAxis(moved.axes->a3, moved.joints.ghMm), 0.0, 1e-9);
}

TEST(TruthJson, SchemaErrorsNameTheField) {
  nlohmann::json doc = nlohmann::json::parse(truthToJson(sampleTruth()));
  doc["joint_centres_mm"].erase("GH");
  auto r = truthFromJson(doc.dump());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::SchemaMismatch);
  EXPECT_NE(r.error().message.find("joint_centres_mm.GH"), std::string::npos);

  doc = nlohmann::json::parse(truthToJson(sampleTruth()));
  doc["units"] = "m";
  EXPECT_EQ(truthFromJson(doc.dump()).error().code, ErrorCode::SchemaMismatch);
  doc = nlohmann::json::parse(truthToJson(sampleTruth()));
  doc["schema_version"] = 99;
  EXPECT_EQ(truthFromJson(doc.dump()).error().code, ErrorCode::SchemaMismatch);
  doc = nlohmann::json::parse(truthToJson(sampleTruth()));
  doc["body_from_mesh"][0][0] = 2.0;
  EXPECT_EQ(truthFromJson(doc.dump()).error().code, ErrorCode::SchemaMismatch);
  EXPECT_EQ(truthFromJson("{not json").error().code, ErrorCode::MalformedFile);
}

TEST(TruthJson, MissingFileIsNamed) {
  const auto r = readTruth("/nonexistent/truth.json");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::FileNotFound);
}

}  // namespace
}  // namespace exofit::io
