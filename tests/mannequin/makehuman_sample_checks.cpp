// SPDX-License-Identifier: GPL-3.0-or-later
#include "makehuman_sample_checks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "exofit/core/angles.h"
#include "makehuman_test_data.h"

namespace exofit::test {

using namespace exofit::mannequin;

namespace {

Eigen::Vector3d vec(const nlohmann::json& a) {
  return {a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>()};
}

// The options a sample's JSON describes (macros, extra targets, requested left-arm pose).
MakeHumanSubjectOptions optionsOfSampleImpl(const nlohmann::json& doc, bool posed) {
  MakeHumanSubjectOptions o;
  const nlohmann::json& m = doc.at("makehuman_macro_parameters");
  o.macros = {.gender = m.at("gender"),
              .age = m.at("age"),
              .muscle = m.at("muscle"),
              .weight = m.at("weight"),
              .height = m.at("height"),
              .proportions = m.at("proportions"),
              .african = m.at("african"),
              .asian = m.at("asian"),
              .caucasian = m.at("caucasian")};
  for (const auto& [name, w] : doc.at("extra_modifier_targets").items())
    o.targets.push_back({name, w.get<double>()});
  const nlohmann::json& p = doc.at("requested_pose_left_arm_deg");
  if (posed)
    o.pose = ArmPose{.abductionRad = p.at("abduction").get<double>() * kDeg,
                     .elbowFlexionRad = p.at("flexion").get<double>() * kDeg,
                     .internalRotationRad = p.at("introt").get<double>() * kDeg};
  else
    o.pose.reset();
  o.side = Side::Left;
  o.subjectId = doc.at("subject");
  return o;
}

// Largest distance between our vertices (mm) and the sample's (m, floor at 0), and face identity.
double maxVertexErrorMm(const MakeHumanSubject& s, const test::SamplePly& ply) {
  EXPECT_EQ(s.mesh.vertexCount(), ply.verticesM.rows());
  if (s.mesh.vertexCount() != ply.verticesM.rows()) return INFINITY;
  // Our triangles are the sample's quads split (a, b, c), (a, c, d), in the same order.
  Eigen::Index t = 0;
  bool facesMatch = true;
  for (const auto& face : ply.faces)
    for (std::size_t k = 1; k + 1 < face.size(); ++k, ++t)
      facesMatch = facesMatch && t < s.mesh.faceCount() && s.mesh.faces(t, 0) == face[0] &&
                   s.mesh.faces(t, 1) == face[k] && s.mesh.faces(t, 2) == face[k + 1];
  EXPECT_TRUE(facesMatch && t == s.mesh.faceCount()) << "faces differ from the sample's";
  return (s.mesh.vertices - 1000.0 * ply.verticesM).rowwise().norm().maxCoeff();
}

struct SampleErrors {
  double vertexMm = 0.0;
  double jointMm = 0.0;
};

SampleErrors compareWithSample(const MakeHumanSubject& s, const nlohmann::json& doc,
                               const test::SamplePly& ply, bool posed) {
  SampleErrors e;
  e.vertexMm = maxVertexErrorMm(s, ply);
  const nlohmann::json& truth = doc.at(posed ? "ground_truth_posed" : "ground_truth_rest_pose");
  const nlohmann::json& left = truth.at("L");
  const SubjectTruth& t = s.truth;
  auto joint = [&](const Eigen::Vector3d& ours, const nlohmann::json& theirs, const char* what) {
    const double d = (ours - 1000.0 * vec(theirs)).norm();
    EXPECT_LT(d, 0.01) << what;
    e.jointMm = std::max(e.jointMm, d);
  };
  joint(t.joints.scMm, left.at("SC"), "SC");
  joint(t.pointsMm.at("clavicle_tail"), left.at("clavicle_tail"), "clavicle tail");
  joint(t.joints.ghMm, left.at("GH"), "GH");
  joint(t.joints.elbowMm, left.at("elbow"), "elbow");
  joint(t.joints.wristMm, left.at("wrist"), "wrist");
  if (left.contains("hand_end")) joint(t.pointsMm.at("hand_end"), left.at("hand_end"), "hand end");
  const nlohmann::json& right = truth.at("R");  // the unposed arm
  joint(t.pointsMm.at("other_SC"), right.at("SC"), "right SC");
  joint(t.pointsMm.at("other_GH"), right.at("GH"), "right GH");
  joint(t.pointsMm.at("other_elbow"), right.at("elbow"), "right elbow");
  joint(t.pointsMm.at("other_wrist"), right.at("wrist"), "right wrist");

  const nlohmann::json& skin = left.at("SC_skin_anterior");
  EXPECT_LT((t.pointsMm.at("SC_skin_anterior") - 1000.0 * vec(skin.at("xyz"))).norm(), 0.01);
  EXPECT_NEAR(t.parameters.at("sc_skin_depth_mm"), 1000.0 * skin.at("depth_m").get<double>(), 0.01);
  for (const auto& [name, landmark] : left.at("skin_landmarks").items())
    EXPECT_LT((t.pointsMm.at(name) - 1000.0 * vec(landmark.at("xyz"))).norm(), 0.01) << name;
  const nlohmann::json& angles = left.at("angles_deg");
  EXPECT_NEAR(t.pose.at("abduction_deg"), angles.at("abduction_frontal").get<double>(), 0.002);
  EXPECT_NEAR(t.pose.at("elevation_deg"), angles.at("elevation").get<double>(), 0.002);
  EXPECT_NEAR(t.pose.at("elbow_flexion_deg"), angles.at("elbow_flexion").get<double>(), 0.002);
  EXPECT_NEAR(t.pose.at("internal_rotation_deg"), angles.at("internal_rotation").get<double>(),
              0.002);
  const nlohmann::json& lengths = left.at("lengths_m");
  EXPECT_NEAR(t.parameters.at("sc_gh_3d_mm"), 1000.0 * lengths.at("SC_GH").get<double>(), 0.01);
  EXPECT_NEAR(t.dimensions->d3Mm, 1000.0 * lengths.at("GH_elbow").get<double>(), 0.01);
  EXPECT_NEAR(t.dimensions->d4Mm, 1000.0 * lengths.at("elbow_wrist").get<double>(), 0.01);
  EXPECT_LT((t.axes->a3.direction - vec(left.at("humerus_axis"))).norm(), 1e-5);
  EXPECT_LT((t.axes->a5.direction - vec(left.at("elbow_flexion_axis"))).norm(), 1e-5);
  const nlohmann::json& circ = left.at("circumferences_m");
  EXPECT_NEAR(t.parameters.at("upper_arm_loop_perimeter_mm"),
              1000.0 * circ.at("upper_arm").at("perimeter").get<double>(), 0.01);
  EXPECT_NEAR(t.parameters.at("wrist_loop_perimeter_mm"),
              1000.0 * circ.at("wrist").at("perimeter").get<double>(), 0.01);
  EXPECT_NEAR(t.parameters.at("stature_mm"), 1000.0 * doc.at("stature_m").get<double>(), 0.06);
  EXPECT_NEAR(s.groundDm,
              doc.at("transform_from_makehuman_units").at("subtract_from_y_before_scaling_dm"),
              1e-5);
  // The applied targets and their weights (the JSON rounds weights to 6 decimals).
  const nlohmann::json& applied = doc.at("applied_targets");
  EXPECT_EQ(s.appliedTargets.size(), applied.size());
  for (const WeightedTarget& target : s.appliedTargets) {
    EXPECT_TRUE(applied.contains(target.name)) << target.name;
    if (applied.contains(target.name)) {
      EXPECT_NEAR(target.weight, applied.at(target.name).get<double>(), 1e-6) << target.name;
    }
  }
  return e;
}

}  // namespace

MakeHumanSubjectOptions optionsOfSample(const nlohmann::json& doc, bool posed) {
  return optionsOfSampleImpl(doc, posed);
}

void expectReproducesSample(const MakeHumanAssets& assets, const std::string& name,
                            const std::string& plyName, bool posed) {
  SCOPED_TRACE(plyName);
  const nlohmann::json doc = readSampleJson(makeHumanSampleDir() / (name + ".json"));
  const auto ply = readSamplePly(makeHumanSampleDir() / (plyName + ".ply"));
  ASSERT_TRUE(ply);
  const auto subject = buildMakeHumanSubject(assets, optionsOfSampleImpl(doc, posed));
  ASSERT_TRUE(subject) << subject.error().message;
  const SampleErrors e = compareWithSample(*subject, doc, *ply, posed);
  EXPECT_LT(e.vertexMm, 0.01);
  std::printf("[ sample ] %-24s %s max vertex error %.5f mm, max joint error %.5f mm\n",
              plyName.c_str(), posed ? "posed:" : "rest: ", e.vertexMm, e.jointMm);
  ::testing::Test::RecordProperty(plyName + "_max_vertex_error_mm", std::to_string(e.vertexMm));
}

}  // namespace exofit::test
