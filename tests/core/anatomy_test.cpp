// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/anatomy.h"

#include <gtest/gtest.h>

namespace exofit {
namespace {

TEST(Anatomy, LandmarkNamesRoundTrip) {
  for (LandmarkId id : kAllLandmarks) EXPECT_EQ(parseLandmark(landmarkName(id)), id);
  EXPECT_EQ(parseLandmark("p4'"), LandmarkId::P4Prime);
  EXPECT_FALSE(parseLandmark("P12").has_value());
}

TEST(Anatomy, SidesAndLateralSign) {
  EXPECT_EQ(parseSide("LEFT"), Side::Left);
  EXPECT_EQ(parseSide(sideName(Side::Right)), Side::Right);
  EXPECT_FALSE(parseSide("both").has_value());
  EXPECT_EQ(lateralSign(Side::Right), 1.0);
  EXPECT_EQ(lateralSign(Side::Left), -1.0);
}

TEST(Anatomy, AxisDistancesAndAngles) {
  const Axis a{.pointMm = {0, 0, 0}, .direction = {0, 0, 2}};
  EXPECT_NEAR(distanceToAxis(a, {3, 4, 100}), 5.0, 1e-12);
  EXPECT_NEAR(angleBetweenLines({0, 0, 1}, {0, 0, -1}), 0.0, 1e-12);
  EXPECT_NEAR(angleBetweenLines({1, 0, 0}, {0, 1, 0}), M_PI / 2, 1e-12);
}

}  // namespace
}  // namespace exofit
