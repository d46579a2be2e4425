// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/mannequin/makehuman_subject.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <set>

#include "exofit/core/mesh_validation.h"
#include "makehuman_synthetic.h"
#include "makehuman_test_data.h"
#include "makehuman_truth_checks.h"
#include "test_files.h"

namespace exofit::mannequin {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Vector3d vec(const nlohmann::json& a) {
  return {a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>()};
}

// The options a sample's JSON describes (macros, extra targets, requested left-arm pose).
MakeHumanSubjectOptions optionsOfSample(const nlohmann::json& doc, bool posed) {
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

TEST(MakeHumanSubject, ReproducesEveryPosedSample) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  const std::vector<std::string> names = test::posedSampleNames();
  if (names.empty()) GTEST_SKIP() << "no posed samples in " << test::makeHumanSampleDir();
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const nlohmann::json doc = test::readSampleJson(test::makeHumanSampleDir() / (name + ".json"));
    const auto ply = test::readSamplePly(test::makeHumanSampleDir() / (name + ".ply"));
    ASSERT_TRUE(ply);
    const auto subject = buildMakeHumanSubject(*assets, optionsOfSample(doc, true));
    ASSERT_TRUE(subject) << subject.error().message;
    const SampleErrors e = compareWithSample(*subject, doc, *ply, true);
    EXPECT_LT(e.vertexMm, 0.01);
    std::printf("[ sample ] %-24s posed: max vertex error %.5f mm, max joint error %.5f mm\n",
                name.c_str(), e.vertexMm, e.jointMm);
    RecordProperty(name + "_max_vertex_error_mm", std::to_string(e.vertexMm));
  }
}

TEST(MakeHumanSubject, ReproducesTheRestSample) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  const auto dir = test::makeHumanSampleDir();
  if (!std::filesystem::exists(dir / "m_avg_rest.ply"))
    GTEST_SKIP() << "no m_avg_rest.ply in " << dir;
  const nlohmann::json doc = test::readSampleJson(dir / "m_avg.json");
  const auto ply = test::readSamplePly(dir / "m_avg_rest.ply");
  ASSERT_TRUE(ply);
  const auto subject = buildMakeHumanSubject(*assets, optionsOfSample(doc, false));
  ASSERT_TRUE(subject) << subject.error().message;
  const SampleErrors e = compareWithSample(*subject, doc, *ply, false);
  EXPECT_LT(e.vertexMm, 0.01);
  std::printf("[ sample ] %-24s rest:  max vertex error %.5f mm, max joint error %.5f mm\n",
              "m_avg_rest", e.vertexMm, e.jointMm);
}

TEST(MakeHumanSubject, TruthIsConsistentOnBothSides) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  for (const Side side : {Side::Left, Side::Right}) {
    SCOPED_TRACE(std::string(sideName(side)));
    const MakeHumanSubjectOptions o{.macros = {.gender = 0.0, .weight = 0.7}, .side = side};
    const auto s = buildMakeHumanSubject(*assets, o);
    ASSERT_TRUE(s) << s.error().message;
    test::expectConsistentTruth(*s, o);
  }
}

TEST(MakeHumanSubject, RightSideMirrorsTheLeft) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  const MakeHumanMacros m{.gender = 1, .muscle = 0.6, .height = 0.6};
  const auto left = buildMakeHumanSubject(*assets, {.macros = m, .side = Side::Left});
  const auto right = buildMakeHumanSubject(*assets, {.macros = m, .side = Side::Right});
  ASSERT_TRUE(left && right);
  const SubjectTruth &l = left->truth, &r = right->truth;
  auto mirror = [](const Eigen::Vector3d& p) { return Eigen::Vector3d(-p.x(), p.y(), p.z()); };
  for (const auto& [a, b] :
       {std::pair{l.joints.scMm, r.joints.scMm}, std::pair{l.joints.ghMm, r.joints.ghMm},
        std::pair{l.joints.elbowMm, r.joints.elbowMm},
        std::pair{l.joints.wristMm, r.joints.wristMm},
        std::pair{l.landmarksMm.at(LandmarkId::P1), r.landmarksMm.at(LandmarkId::P1)}})
    EXPECT_LT((mirror(a) - b).norm(), 0.01);
  EXPECT_NEAR(l.dimensions->d1Mm, r.dimensions->d1Mm, 0.01);
  EXPECT_NEAR(l.dimensions->d2Mm, r.dimensions->d2Mm, 0.01);
  EXPECT_NEAR(l.dimensions->tMm, r.dimensions->tMm, 0.01);
  for (const char* angle : {"abduction_deg", "elbow_flexion_deg", "internal_rotation_deg",
                            "clavicle_elevation_deg", "rest_internal_rotation_deg"})
    EXPECT_NEAR(l.pose.at(angle), r.pose.at(angle), 1e-6) << angle;
  // The mirrored hinge: the axis is a cross product, so it flips with the mirror.
  EXPECT_LT((-mirror(l.axes->a5.direction) - r.axes->a5.direction).norm(), 1e-6);
}

TEST(MakeHumanSubject, IsDeterministic) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  const MakeHumanSubjectOptions o = randomMakeHumanOptions(11);
  const auto a = buildMakeHumanSubject(*assets, o);
  const auto b = buildMakeHumanSubject(*assets, o);
  ASSERT_TRUE(a && b) << (a ? b.error().message : a.error().message);
  EXPECT_TRUE(a->mesh.vertices == b->mesh.vertices);
  EXPECT_TRUE(a->mesh.faces == b->mesh.faces);
  EXPECT_EQ(a->truth.parameters, b->truth.parameters);
  EXPECT_EQ(a->truth.pose, b->truth.pose);
  EXPECT_EQ(a->truth.pointsMm, b->truth.pointsMm);
  EXPECT_EQ(a->truth.landmarksMm, b->truth.landmarksMm);
}

TEST(MakeHumanSubject, RandomOptionsAreVariedRealisticAndReproducible) {
  // No data needed: the options alone.
  std::set<double> heights;
  int right = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const MakeHumanSubjectOptions o = randomMakeHumanOptions(seed);
    const MakeHumanSubjectOptions again = randomMakeHumanOptions(seed);
    EXPECT_EQ(o.macros.height, again.macros.height);
    EXPECT_EQ(o.pose->abductionRad, again.pose->abductionRad);
    const MakeHumanMacros& m = o.macros;
    EXPECT_FALSE(inUpstreamAnomalyCorner(m)) << seed;
    EXPECT_GE(m.age, 0.5);
    EXPECT_TRUE(m.gender <= 0.15 || m.gender >= 0.85);
    const double* range = m.gender >= 0.5 ? kRealisticHeightMale : kRealisticHeightFemale;
    EXPECT_GE(m.height, range[0]);
    EXPECT_LE(m.height, range[1]);
    EXPECT_NEAR(m.african + m.asian + m.caucasian, 1.0, 1e-12);
    EXPECT_TRUE(macroTargets(m).has_value());
    EXPECT_GE(o.pose->abductionRad / kDeg, kScanAbductionMinDeg);
    EXPECT_LE(o.pose->elbowFlexionRad / kDeg, kScanFlexionMaxDeg);
    heights.insert(m.height);
    right += o.side == Side::Right;
  }
  EXPECT_EQ(heights.size(), 200u);
  EXPECT_GT(right, 70);
  EXPECT_LT(right, 130);
}

TEST(MakeHumanSubject, RandomBodiesBuildAndReachTheirPose) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  // Three here; the 30 of the accuracy study are in makehuman_slow_test.cpp.
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const MakeHumanSubjectOptions o = randomMakeHumanOptions(seed);
    const auto s = buildMakeHumanSubject(*assets, o);
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_TRUE(s->warnings.empty()) << s->warnings.front();
    test::expectConsistentTruth(*s, o);
  }
}

TEST(MakeHumanSubject, RefusesABaseMeshWithoutHm08Numbering) {
  // The synthetic folder loads (it has MakeHuman's layout and bone names) but its 32-vertex body
  // cannot carry hm08's landmark and loop vertices: a clear error, not a read past the mesh.
  const test::TempDir tmp("exofit_makehuman_numbering");
  test::writeSyntheticAssets(tmp.path());
  const auto assets = loadMakeHumanAssets(tmp.path());
  ASSERT_TRUE(assets) << assets.error().message;
  for (const Side side : {Side::Left, Side::Right}) {
    const auto s = buildMakeHumanSubject(*assets, {.side = side});
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().code, ErrorCode::MalformedFile);
    EXPECT_NE(s.error().message.find("hm08"), std::string::npos) << s.error().message;
    EXPECT_NE(s.error().message.find(tmp.path().string()), std::string::npos) << s.error().message;
  }
}

TEST(MakeHumanSubject, BadInputsAreRefusedWithTheirCause) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  EXPECT_EQ(buildMakeHumanSubject(*assets, {.macros = {.age = 0.3}}).error().code,
            ErrorCode::InvalidArgument);
  EXPECT_EQ(buildMakeHumanSubject(*assets, {.targets = {{"no-such-target", 1.0}}}).error().code,
            ErrorCode::InvalidArgument);
  EXPECT_EQ(buildMakeHumanSubject(*assets, {.modifiers = {{"measure-upperarm-length", 2.0}}})
                .error()
                .code,
            ErrorCode::InvalidArgument);
  const auto corner = buildMakeHumanSubject(
      *assets, {.macros = {.age = 0.8, .muscle = 0.7, .weight = 0.7, .height = 0.3}});
  ASSERT_FALSE(corner);
  EXPECT_EQ(corner.error().code, ErrorCode::InvalidArgument);
  const auto warned = buildMakeHumanSubject(
      *assets, {.macros = {.age = 0.8, .muscle = 0.7, .weight = 0.7, .height = 0.3},
                .pose = ArmPose{.abductionRad = 60 * kDeg},
                .anomaly = AnomalyPolicy::Warn});
  ASSERT_TRUE(warned) << warned.error().message;
  EXPECT_EQ(warned->warnings.size(), 2u);  // the anomaly corner and the pose
}

}  // namespace
}  // namespace exofit::mannequin
