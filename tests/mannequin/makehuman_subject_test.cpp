// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/mannequin/makehuman_subject.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <set>

#include "exofit/core/angles.h"
#include "exofit/core/mesh_validation.h"
#include "makehuman_sample_checks.h"
#include "makehuman_synthetic.h"
#include "makehuman_test_data.h"
#include "makehuman_truth_checks.h"
#include "test_files.h"

namespace exofit::mannequin {
namespace {

// One posed sample here (extra targets, the default pose); all nine in makehuman_slow_test.cpp.
TEST(MakeHumanSubject, ReproducesAPosedSample) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  const auto dir = test::makeHumanSampleDir();
  if (!std::filesystem::exists(dir / "m_long_upperarm_broad.json"))
    GTEST_SKIP() << "no m_long_upperarm_broad.json in " << dir;
  test::expectReproducesSample(*assets, "m_long_upperarm_broad", "m_long_upperarm_broad", true);
}

TEST(MakeHumanSubject, ReproducesTheRestSample) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  const auto dir = test::makeHumanSampleDir();
  if (!std::filesystem::exists(dir / "m_avg_rest.ply"))
    GTEST_SKIP() << "no m_avg_rest.ply in " << dir;
  test::expectReproducesSample(*assets, "m_avg", "m_avg_rest", false);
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
  // One here (a random body has ~64 targets: seconds under the sanitizers); the 30 of the
  // accuracy study are in makehuman_slow_test.cpp.
  for (std::uint64_t seed = 1; seed <= 1; ++seed) {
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
