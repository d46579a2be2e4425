// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/transform.h"

#include <gtest/gtest.h>

#include "test_meshes.h"

namespace exofit {
namespace {

TEST(Transform, CompositionFollowsTheNamingRule) {
  const Rigid3 bodyFromScan = rotationAbout({1, 2, 3}, {0, 0, 1}, 0.7);
  const Rigid3 scanFromCamera =
      makeRigid(Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitX()).toRotationMatrix(), {5, 0, -1});
  const Rigid3 bodyFromCamera = bodyFromScan * scanFromCamera;
  const Eigen::Vector3d p(0.3, -4, 2);
  EXPECT_LT((bodyFromCamera * p - bodyFromScan * (scanFromCamera * p)).norm(), 1e-12);
  EXPECT_TRUE(isProperRotation(bodyFromCamera.linear()));
}

TEST(Transform, RotationAboutKeepsItsCentre) {
  const Eigen::Vector3d c(10, -5, 2);
  const Rigid3 t = rotationAbout(c, Eigen::Vector3d(1, 1, 0), 1.1);
  EXPECT_LT((t * c - c).norm(), 1e-12);
}

TEST(Transform, MeshTransformPreservesAreaAndVolume) {
  const Mesh m = test::box(2, 3, 4);
  const Rigid3 t = makeRigid(
      Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(), {7, 8, 9});
  const Mesh moved = transformMesh(t, m);
  EXPECT_NEAR(surfaceArea(moved), surfaceArea(m), 1e-10);
  EXPECT_NEAR(signedVolume(moved), signedVolume(m), 1e-10);
  const Vertices d = transformDirections(t, Vertices::Identity(3, 3));
  EXPECT_NEAR(d.row(0).norm(), 1.0, 1e-12);
}

TEST(Transform, ReflectionIsNotAProperRotation) {
  EXPECT_FALSE(isProperRotation(Eigen::Vector3d(-1, 1, 1).asDiagonal()));
}

}  // namespace
}  // namespace exofit
