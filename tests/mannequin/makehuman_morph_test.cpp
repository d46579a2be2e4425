// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/mannequin/makehuman_morph.h"

#include <gtest/gtest.h>

#include <numbers>

#include "exofit/core/angles.h"
#include "exofit/mannequin/makehuman_pose.h"
#include "exofit/mannequin/makehuman_subject.h"
#include "makehuman_synthetic.h"
#include "makehuman_test_data.h"
#include "test_files.h"

namespace exofit::mannequin {
namespace {

double weightOf(const std::vector<WeightedTarget>& targets, const std::string& name) {
  for (const auto& t : targets)
    if (t.name == name) return t.weight;
  return 0.0;
}

double sumWhere(const std::vector<WeightedTarget>& targets, const std::string& part) {
  double sum = 0.0;
  for (const auto& t : targets)
    if (t.name.find(part) != std::string::npos) sum += t.weight;
  return sum;
}

TEST(MakeHumanMorph, DefaultsSplitEvenly) {
  const auto t = macroTargets({});
  ASSERT_TRUE(t) << t.error().message;
  // 3 races × 2 genders (young only) + 2 universal targets; height and proportions at 0.5
  // select nothing.
  EXPECT_EQ(t->size(), 8u);
  EXPECT_NEAR(weightOf(*t, "macrodetails/asian-female-young.target"), 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(weightOf(*t, "macrodetails/universal-male-young-averagemuscle-averageweight.target"),
              0.5, 1e-15);
}

TEST(MakeHumanMorph, WeightsFollowTheMacroRule) {
  const MakeHumanMacros m{.gender = 0.8,
                          .age = 0.75,
                          .muscle = 0.85,
                          .weight = 0.2,
                          .height = 0.65,
                          .proportions = 0.3,
                          .african = 0.2,
                          .asian = 0.3,
                          .caucasian = 0.5};
  const auto t = macroTargets(m);
  ASSERT_TRUE(t) << t.error().message;
  // Each family's weights sum to the product of its axes' totals (SOURCE.md).
  EXPECT_NEAR(sumWhere(*t, "macrodetails/universal-"), 1.0, 1e-12);
  EXPECT_NEAR(sumWhere(*t, "macrodetails/african-") + sumWhere(*t, "macrodetails/asian-") +
                  sumWhere(*t, "macrodetails/caucasian-"),
              1.0, 1e-12);
  EXPECT_NEAR(sumWhere(*t, "height/"), 2 * 0.65 - 1, 1e-12);
  EXPECT_NEAR(sumWhere(*t, "proportions/"), 1 - 2 * 0.3, 1e-12);
  // One product spelled out: male 0.8 · old 0.5 · maxmuscle 0.7 · minweight 0.6 · maxheight 0.3.
  EXPECT_NEAR(weightOf(*t, "macrodetails/height/male-old-maxmuscle-minweight-maxheight.target"),
              0.8 * 0.5 * 0.7 * 0.6 * 0.3, 1e-15);
  EXPECT_NEAR(weightOf(*t, "macrodetails/caucasian-female-old.target"), 0.5 * 0.2 * 0.5, 1e-15);
  EXPECT_EQ(weightOf(*t, "macrodetails/height/male-old-maxmuscle-minweight-minheight.target"), 0);
  for (const auto& target : *t) EXPECT_GT(target.weight, 0.0) << target.name;
  EXPECT_NEAR(ageYears(0.75), 57.5, 1e-12);
  EXPECT_NEAR(ageFromYears(57.5), 0.75, 1e-12);
}

TEST(MakeHumanMorph, RefusesWhatTheAssetsCannotBuild) {
  const auto young = macroTargets({.age = 0.4});
  ASSERT_FALSE(young);
  EXPECT_EQ(young.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(young.error().message.find("25 years"), std::string::npos);
  EXPECT_EQ(macroTargets({.gender = 1.2}).error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(macroTargets({.muscle = std::nan("")}).error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(macroTargets({.african = 0.5, .asian = 0.5, .caucasian = 0.5}).error().code,
            ErrorCode::InvalidArgument);
  // Races rounded for printing are accepted and renormalised.
  const auto rounded =
      macroTargets({.african = 0.333333, .asian = 0.333333, .caucasian = 0.333333});
  ASSERT_TRUE(rounded);
  EXPECT_NEAR(sumWhere(*rounded, "-young.target"), 1.0, 1e-12);
}

TEST(MakeHumanMorph, AnomalyCornerIsRefusedUnlessAllowed) {
  const MakeHumanMacros corner{.age = 0.7, .muscle = 0.6, .weight = 0.6, .height = 0.4};
  EXPECT_TRUE(inUpstreamAnomalyCorner(corner));
  const auto refused = macroTargets(corner);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::InvalidArgument);
  const auto allowed = macroTargets(corner, AnomalyPolicy::Warn);
  ASSERT_TRUE(allowed);
  EXPECT_GT(weightOf(*allowed, "macrodetails/height/male-old-maxmuscle-maxweight-minheight.target"),
            0.0);
  EXPECT_FALSE(inUpstreamAnomalyCorner({.age = 0.7, .muscle = 0.6, .weight = 0.6, .height = 0.5}));
}

TEST(MakeHumanMorph, ModifiersPickTheirTargetPair) {
  const test::TempDir tmp("exofit_makehuman");
  const std::filesystem::path& dir = tmp.path();
  test::writeSyntheticAssets(dir);
  const auto assets = loadMakeHumanAssets(dir);
  ASSERT_TRUE(assets) << assets.error().message;
  const auto up = modifierTargets(*assets, {"measure-test", 0.6});
  ASSERT_TRUE(up) << up.error().message;
  ASSERT_EQ(up->size(), 1u);
  EXPECT_EQ((*up)[0].name, "measure/measure-test-incr.target");
  EXPECT_DOUBLE_EQ((*up)[0].weight, 0.6);
  const auto down = modifierTargets(*assets, {"measure-test", -0.25});
  ASSERT_TRUE(down);
  EXPECT_EQ((*down)[0].name, "measure/measure-test-decr.target");
  EXPECT_DOUBLE_EQ((*down)[0].weight, 0.25);
  EXPECT_EQ(modifierTargets(*assets, {"measure-test", 1.5}).error().code,
            ErrorCode::InvalidArgument);
  EXPECT_EQ(modifierTargets(*assets, {"measure-nothing", 0.5}).error().code,
            ErrorCode::InvalidArgument);
  // Repeated names add up; opposite weights cancel and drop out.
  const auto merged = combineTargets(*assets, {{"measure-test-incr", 0.25},
                                               {"measure/measure-test-incr.target", 0.5},
                                               {"torso/plain-test", 0.3},
                                               {"torso/plain-test.target", -0.3}});
  ASSERT_TRUE(merged) << merged.error().message;
  ASSERT_EQ(merged->size(), 1u);
  EXPECT_DOUBLE_EQ((*merged)[0].weight, 0.75);
  // The morph moves exactly the listed vertex by weight × offset.
  const auto v = morphVertices(*assets, *merged);
  ASSERT_TRUE(v) << v.error().message;
  const int elbow = test::SyntheticIndices{}.jointsLeft + 3;
  EXPECT_NEAR((*v)(elbow, 0) - assets->baseDm(elbow, 0), 0.75 * 0.3, 1e-12);
  EXPECT_NEAR((*v - assets->baseDm).norm(), 0.75 * 0.3 * std::sqrt(2.0), 1e-12);
}

TEST(MakeHumanMorph, BareBaseMeshMatchesTheSourceTable) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  const auto v = morphVertices(*assets, {});
  ASSERT_TRUE(v);
  const auto j = armJoints(*assets, *v, Side::Left);
  ASSERT_TRUE(j);
  // base.obj, no targets: SC-GH 15.2, GH-elbow 22.8, elbow-wrist 22.6 cm; 39.6°, 46.9°, −8.6°.
  EXPECT_NEAR((j->gh - j->sc).norm(), 1.52, 0.0051);
  EXPECT_NEAR((j->elbow - j->gh).norm(), 2.28, 0.0051);
  EXPECT_NEAR((j->wrist - j->elbow).norm(), 2.26, 0.0051);
  const ArmAngles a = measureArmAngles(*j, Side::Left);
  EXPECT_NEAR(a.abduction / kDeg, 39.6, 0.051);
  EXPECT_NEAR(a.elbowFlexion / kDeg, 46.9, 0.051);
  EXPECT_NEAR(a.internalRotation / kDeg, -8.6, 0.051);
  const auto body = v->topRows(assets->bodyVertexCount);
  EXPECT_NEAR(body.col(1).maxCoeff() - body.col(1).minCoeff(), 16.66, 0.0051);
}

TEST(MakeHumanMorph, MuscleAndWeightThickenTheArmAndKeepTheJoints) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  auto build = [&](MakeHumanMacros m) {
    auto s = buildMakeHumanSubject(*assets, {.macros = m});
    EXPECT_TRUE(s) << s.error().message;
    return std::move(*s);
  };
  const MakeHumanSubject average = build({.gender = 1});
  for (const MakeHumanMacros& m :
       {MakeHumanMacros{.gender = 1, .muscle = 0.9}, MakeHumanMacros{.gender = 1, .weight = 0.9},
        MakeHumanMacros{.gender = 1, .muscle = 0.2, .weight = 0.1}}) {
    const MakeHumanSubject other = build(m);
    const SubjectTruth &a = average.truth, &b = other.truth;
    for (const auto& [p, q] :
         {std::pair{a.joints.scMm, b.joints.scMm}, std::pair{a.joints.ghMm, b.joints.ghMm},
          std::pair{a.joints.elbowMm, b.joints.elbowMm},
          std::pair{a.joints.wristMm, b.joints.wristMm}})
      EXPECT_LT((p - q).norm(), 1e-9);
    const bool thicker = m.muscle > 0.5 || m.weight > 0.5;
    const double da = a.dimensions->tMm, db = b.dimensions->tMm;
    EXPECT_TRUE(thicker ? db > da + 1.0 : db < da - 1.0) << "t " << da << " → " << db;
    EXPECT_TRUE(thicker ? b.parameters.at("upper_arm_loop_perimeter_mm") >
                              a.parameters.at("upper_arm_loop_perimeter_mm")
                        : b.parameters.at("upper_arm_loop_perimeter_mm") <
                              a.parameters.at("upper_arm_loop_perimeter_mm"));
  }
}

}  // namespace
}  // namespace exofit::mannequin
