// SPDX-License-Identifier: GPL-3.0-or-later
// The 30 random bodies of the accuracy study (issue 4): all build, reach their pose and carry a
// consistent truth. Labelled slow (a few seconds in Release, minutes under sanitizers).
#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "exofit/mannequin/makehuman_subject.h"
#include "makehuman_test_data.h"
#include "makehuman_truth_checks.h"

namespace exofit::mannequin {
namespace {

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
