// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/mannequin/anthropometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace exofit::mannequin {
namespace {

TEST(Anthropometry, EveryPresetLiesInsideEveryKeyRange) {
  for (const Preset& p : presets()) {
    const auto body = presetAnthropometry(p.name);
    ASSERT_TRUE(body) << p.name;
    for (const ParameterKey& k : parameterKeys()) {
      EXPECT_GE((*body).*k.member, k.minMm) << p.name << " " << k.key;
      EXPECT_LE((*body).*k.member, k.maxMm) << p.name << " " << k.key;
    }
  }
}

TEST(Anthropometry, DefaultsAreTheMaleMedianPreset) {
  const Anthropometry defaults;
  const auto male = presetAnthropometry("male_p50");
  ASSERT_TRUE(male);
  for (const ParameterKey& k : parameterKeys())
    EXPECT_NEAR(defaults.*k.member, (*male).*k.member, 0.06) << k.key;
}

TEST(Anthropometry, DerivationFollowsTheDocumentedRatios) {
  const AnsurMeasures m = ansurPercentile(Sex::Female, 95);
  EXPECT_EQ(m.stature, 1740.0);
  const Anthropometry b = anthropometryFromAnsur(m, Sex::Female);
  EXPECT_DOUBLE_EQ(b.upperArmLengthMm, 340.0 * 0.916);
  EXPECT_DOUBLE_EQ(b.forearmLengthMm, 268.0 * 1.045);
  EXPECT_DOUBLE_EQ(b.upperArmCircumferenceMm, 0.95 * 360.0);
  const double dz = (1433.8 - 1427.8) - 0.131 * b.upperArmLengthMm;
  EXPECT_NEAR(b.clavicleLengthMm, std::hypot(0.417 * 396.0, dz), 1e-9);
  EXPECT_GT(b.bustProminenceMm, 0.0);
  EXPECT_EQ(anthropometryFromAnsur(ansurPercentile(Sex::Male, 5), Sex::Male).bustProminenceMm, 0.0);
}

TEST(Anthropometry, PercentilesAreOrdered) {
  for (Sex sex : {Sex::Female, Sex::Male}) {
    const Anthropometry p5 = anthropometryFromAnsur(ansurPercentile(sex, 5), sex);
    const Anthropometry p95 = anthropometryFromAnsur(ansurPercentile(sex, 95), sex);
    for (const ParameterKey& k : parameterKeys())
      if (k.key != "bust_prominence") {
        EXPECT_LT(p5.*k.member, p95.*k.member) << k.key;
      }
  }
}

TEST(Anthropometry, SetParameterChecksKeyAndRange) {
  Anthropometry b;
  ASSERT_TRUE(setParameter(b, "forearm_length", 250.0));
  EXPECT_EQ(b.forearmLengthMm, 250.0);
  EXPECT_EQ(parameterValue(b, "forearm_length"), 250.0);
  const auto unknown = setParameter(b, "forearm_lenght", 250.0);
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(unknown.error().message.find("forearm_length"), std::string::npos);
  const auto range = setParameter(b, "stature", 17.5);
  ASSERT_FALSE(range);
  EXPECT_EQ(range.error().code, ErrorCode::InvalidArgument);
  EXPECT_FALSE(setParameter(b, "stature", std::nan("")));
  EXPECT_FALSE(parameterValue(b, "nope"));
  EXPECT_FALSE(presetAnthropometry("male_p51"));
}

TEST(Anthropometry, SeededVariationIsSmallReproducibleAndRespectsFixedKeys) {
  const Anthropometry base;
  const std::vector<std::string> fixed{"upper_arm_length"};
  const Anthropometry a = varyAnthropometry(base, 7, fixed);
  const Anthropometry again = varyAnthropometry(base, 7, fixed);
  const Anthropometry other = varyAnthropometry(base, 8, fixed);
  EXPECT_EQ(a.upperArmLengthMm, base.upperArmLengthMm);
  int differing = 0;
  for (const ParameterKey& k : parameterKeys()) {
    EXPECT_EQ(a.*k.member, again.*k.member) << k.key;
    EXPECT_LE(std::abs(a.*k.member - base.*k.member), 0.05 * base.*k.member + 1e-9) << k.key;
    if (a.*k.member != other.*k.member) ++differing;
  }
  EXPECT_GE(differing, 10);
  // Fixing a key does not change how the others vary.
  const Anthropometry unfixed = varyAnthropometry(base, 7, {});
  EXPECT_EQ(unfixed.forearmLengthMm, a.forearmLengthMm);
  EXPECT_NE(unfixed.upperArmLengthMm, base.upperArmLengthMm);
}

TEST(Anthropometry, SeededHeightsRiseTogetherSoTheShoulderStaysNearTheNotch) {
  const Anthropometry base;
  const double baseGap = base.acromialHeightMm - base.suprasternaleHeightMm;
  double sum = 0.0, sum2 = 0.0, statureCorrelation = 0.0;
  const int n = 400;
  for (int seed = 1; seed <= n; ++seed) {
    const Anthropometry v = varyAnthropometry(base, seed, {});
    const double gap = v.acromialHeightMm - v.suprasternaleHeightMm - baseGap;
    sum += gap;
    sum2 += gap * gap;
    statureCorrelation += (v.statureMm / base.statureMm - 1.0) *
                          (v.suprasternaleHeightMm / base.suprasternaleHeightMm - 1.0);
  }
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_LT(sd, 15.0);  // independent 2 % draws would give ~40 mm
  EXPECT_GT(sd, 4.0);   // but the gap still varies
  EXPECT_GT(statureCorrelation / n / (0.02 * 0.02), 0.8);
}

}  // namespace
}  // namespace exofit::mannequin
