// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/device_config.h"

#include <gtest/gtest.h>

namespace exofit {
namespace {

TEST(DeviceConfig, JointNamesRoundTrip) {
  for (int i = 0; i < kJointCount; ++i) EXPECT_EQ(parseJointName(jointName(i)), i);
  EXPECT_FALSE(parseJointName("wrist"));
  EXPECT_EQ(jointName(7), "?");
}

TEST(DeviceConfig, DefaultsAreThePapersValues) {
  const DeviceConfig c;
  EXPECT_TRUE(validateDeviceConfig(c));
  const JointRanges r = table4JointRanges();
  const double want[5][2] = {{-5, 15}, {-40, 160}, {-60, 180}, {-100, 20}, {0, 145}};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(degrees(r[static_cast<size_t>(i)].minRad), want[i][0], 1e-12);
    EXPECT_NEAR(degrees(r[static_cast<size_t>(i)].maxRad), want[i][1], 1e-12);
  }
  EXPECT_EQ(c.offsets.y1Mm, -14.0);
  EXPECT_EQ(c.offsets.c2Mm, 21.89);
  EXPECT_EQ(c.ssm.sphereRadiusMm, 60.0);
  EXPECT_EQ(parseClavicleLock(clavicleLockName(ClavicleLock::AtZero)), ClavicleLock::AtZero);
  EXPECT_FALSE(parseClavicleLock("free"));
}

TEST(DeviceConfig, BadFieldsAreNamed) {
  const auto message = [](const DeviceConfig& c) {
    const Status s = validateDeviceConfig(c);
    EXPECT_FALSE(s);
    EXPECT_EQ(s.error().code, ErrorCode::InvalidParameters);
    return s.error().message;
  };
  DeviceConfig c;
  c.offsets.h1Mm = 900.0;
  EXPECT_NE(message(c).find("offsets.h1"), std::string::npos);
  c = {};
  c.ringClearanceMm = -1.0;
  EXPECT_NE(message(c).find("clearance"), std::string::npos);
  c = {};
  c.jointRanges[3] = {1.0, 0.5};
  EXPECT_NE(message(c).find("humeral_rotation"), std::string::npos);
  c = {};
  c.ssm.rhombi = 0;
  EXPECT_NE(message(c).find("rhombi"), std::string::npos);
}

TEST(Angles, ConversionsAndWrap) {
  EXPECT_DOUBLE_EQ(radians(180.0), kPi);
  EXPECT_DOUBLE_EQ(degrees(kPi / 2), 90.0);
  EXPECT_NEAR(wrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-0.5), -0.5, 1e-15);
  EXPECT_NEAR(wrapAngle(radians(370.0)), radians(10.0), 1e-12);
}

}  // namespace
}  // namespace exofit
