// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/landmarks/detect_landmarks.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace exofit
