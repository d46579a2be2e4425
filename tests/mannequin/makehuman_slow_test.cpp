// SPDX-License-Identifier: GPL-3.0-or-later
// MakeHuman tests that build many bodies, labelled slow (seconds in Release, minutes under the
// sanitizers): the 30 random bodies of the accuracy study (issue 4), every posed sample, and
// SOURCE.md's rest-pose table and measure-* examples. The default suite keeps one of each kind.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "exofit/mannequin/makehuman_subject.h"
#include "makehuman_sample_checks.h"
#include "makehuman_test_data.h"
#include "makehuman_truth_checks.h"

namespace exofit::mannequin {
namespace {

TEST(MakeHumanSubject, ReproducesEveryPosedSample) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  const std::vector<std::string> names = test::posedSampleNames();
  if (names.empty()) GTEST_SKIP() << "no posed samples in " << test::makeHumanSampleDir();
  for (const std::string& name : names) test::expectReproducesSample(*assets, name, name, true);
}

// The rest-pose values of the asset folder's SOURCE.md table (left side; cm and degrees, one
// decimal), rebuilt with the recipe.
struct RestRow {
  const char* label;
  MakeHumanMacros macros;
  double stature, scGh, ghElbow, elbowWrist, loop, abduction, flexion, rotation;  // NaN: not given
};

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

TEST(MakeHumanMorph, RestValuesMatchTheSourceTable) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  const std::vector<RestRow> rows{
      {"default", {}, 165.9, 14.9, 24.2, 23.9, 26.8, 41.8, 43.0, -2.9},
      {"gender=1", {.gender = 1}, 173.0, 16.7, 25.2, 26.7, 29.2, 41.1, 46.6, -5.0},
      {"gender=0", {.gender = 0}, 159.0, 13.2, 23.2, 21.1, 24.5, 42.5, 38.7, 0.1},
      {"g1 h.25",
       {.gender = 1, .height = 0.25},
       154.7,
       15.9,
       22.8,
       23.6,
       kNone,
       kNone,
       kNone,
       kNone},
      {"g1 h.75",
       {.gender = 1, .height = 0.75},
       209.2,
       18.9,
       32.1,
       31.6,
       kNone,
       kNone,
       kNone,
       kNone},
      {"g1 h1", {.gender = 1, .height = 1}, 245.3, 21.1, 39.0, 36.5, kNone, kNone, kNone, kNone},
      {"g0 h.25",
       {.gender = 0, .height = 0.25},
       140.6,
       12.4,
       20.9,
       18.0,
       kNone,
       kNone,
       kNone,
       kNone},
      {"g0 h.75",
       {.gender = 0, .height = 0.75},
       195.1,
       15.4,
       30.2,
       25.9,
       kNone,
       kNone,
       kNone,
       kNone},
      {"g1 age1", {.gender = 1, .age = 1}, 170.0, 15.8, 23.4, 22.8, 24.9, kNone, kNone, kNone},
      {"g1 p1",
       {.gender = 1, .proportions = 1},
       173.0,
       20.0,
       24.6,
       26.8,
       32.0,
       kNone,
       kNone,
       kNone},
      {"g1 p0",
       {.gender = 1, .proportions = 0},
       173.0,
       13.8,
       25.8,
       27.5,
       27.4,
       kNone,
       kNone,
       kNone},
      {"g1 w1", {.gender = 1, .weight = 1}, 173.0, 16.7, 25.2, 26.7, 32.3, kNone, kNone, kNone},
      {"g1 m1", {.gender = 1, .muscle = 1}, 173.0, 16.7, 25.2, 26.7, 30.2, kNone, kNone, kNone},
  };
  for (const RestRow& row : rows) {
    SCOPED_TRACE(row.label);
    const auto s = buildMakeHumanSubject(
        *assets, {.macros = row.macros, .pose = std::nullopt, .anomaly = AnomalyPolicy::Warn});
    ASSERT_TRUE(s) << s.error().message;
    const SubjectTruth& t = s->truth;
    // One decimal in cm: half a millimetre of rounding.
    auto near = [](double ours, double table, const char* what) {
      if (!std::isnan(table)) {
        EXPECT_NEAR(ours, table, 0.051) << what;
      }
    };
    near(t.parameters.at("stature_mm") / 10, row.stature, "stature");
    near(t.parameters.at("sc_gh_3d_mm") / 10, row.scGh, "SC-GH");
    near(t.dimensions->d3Mm / 10, row.ghElbow, "GH-elbow");
    near(t.dimensions->d4Mm / 10, row.elbowWrist, "elbow-wrist");
    near(t.parameters.at("upper_arm_loop_perimeter_mm") / 10, row.loop, "upper-arm loop");
    near(t.pose.at("abduction_deg"), row.abduction, "abduction");
    near(t.pose.at("elbow_flexion_deg"), row.flexion, "flexion");
    near(t.pose.at("internal_rotation_deg"), row.rotation, "rotation");
  }
}

TEST(MakeHumanMorph, MeasureModifiersMatchTheSourceExamples) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  struct Example {
    const char* modifier;
    double minusOne, plusOne;  // cm at −1 and +1 (gender = 1)
    double (*length)(const SubjectTruth&);
  };
  const std::vector<Example> examples{
      {"measure-upperarm-length", 20.4, 32.2,
       [](const SubjectTruth& t) { return t.dimensions->d3Mm; }},
      {"measure-lowerarm-length", 22.3, 33.2,
       [](const SubjectTruth& t) { return t.dimensions->d4Mm; }},
      {"measure-shoulder-dist", 15.3, 19.1,
       [](const SubjectTruth& t) { return t.parameters.at("sc_gh_3d_mm"); }},
  };
  for (const Example& e : examples)
    for (const double value : {-1.0, 1.0}) {
      SCOPED_TRACE(std::string(e.modifier) + " " + std::to_string(value));
      const auto s = buildMakeHumanSubject(
          *assets,
          {.macros = {.gender = 1}, .modifiers = {{e.modifier, value}}, .pose = std::nullopt});
      ASSERT_TRUE(s) << s.error().message;
      // 0.06 cm: the lower-arm −1 value is 22.248 cm against the table's 22.3 (double
      // rounding of 22.25 upstream of this test, we assume).
      EXPECT_NEAR(e.length(s->truth) / 10, value < 0 ? e.minusOne : e.plusOne, 0.06);
    }
}

TEST(MakeHumanSlow, ThirtyRandomBodiesAreVariedAndConsistent) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  double minStature = 1e9, maxStature = 0.0;
  int left = 0, female = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const MakeHumanSubjectOptions o = randomMakeHumanOptions(seed);
    const auto s = buildMakeHumanSubject(*assets, o);
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_TRUE(s->warnings.empty()) << s->warnings.front();
    test::expectConsistentTruth(*s, o);
    minStature = std::min(minStature, s->truth.parameters.at("stature_mm"));
    maxStature = std::max(maxStature, s->truth.parameters.at("stature_mm"));
    left += o.side == Side::Left;
    female += o.macros.gender < 0.5;
  }
  std::printf("[ random ] 30 bodies: stature %.0f–%.0f mm, %d left arms, %d female\n", minStature,
              maxStature, left, female);
  EXPECT_GT(maxStature - minStature, 250.0);
  EXPECT_GE(left, 10);
  EXPECT_LE(left, 20);
  EXPECT_GE(female, 10);
  EXPECT_LE(female, 20);
}

}  // namespace
}  // namespace exofit::mannequin
