// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/landmarks/detect_landmarks.h"

#include <gtest/gtest.h>

#include <limits>

#include "test_meshes.h"

namespace exofit {
namespace {

TEST(DetectLandmarks, SphereIsNotABody) {
  const auto r = landmarks::detectLandmarks(test::uvSphere(250.0, 60, 120));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::NotABody) << r.error().message;
}

TEST(DetectLandmarks, EmptyAndTinyMeshesAreNotABody) {
  EXPECT_EQ(landmarks::detectLandmarks(Mesh{}).error().code, ErrorCode::NotABody);
  EXPECT_EQ(landmarks::detectLandmarks(test::box(400, 300, 600)).error().code, ErrorCode::NotABody);
}

TEST(DetectLandmarks, AGhDepthOutsideP6ToP5IsRefusedBeforeAnyWork) {
  for (const double f : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    LandmarkOptions o;
    o.ghDepthFraction = f;
    const auto r = landmarks::detectLandmarks(test::uvSphere(250.0, 60, 120), o);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument) << r.error().message;
    EXPECT_NE(r.error().message.find("GH depth"), std::string::npos) << r.error().message;
  }
}

}  // namespace
}  // namespace exofit
