// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/mannequin/makehuman_pose.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "exofit/core/angles.h"
#include "exofit/mannequin/makehuman_morph.h"
#include "makehuman_synthetic.h"
#include "makehuman_test_data.h"
#include "test_files.h"

namespace exofit::mannequin {
namespace {

const MakeHumanAssets& syntheticAssets() {
  static const MakeHumanAssets assets = [] {
    const test::TempDir tmp("exofit_makehuman");
    const std::filesystem::path& dir = tmp.path();
    test::writeSyntheticAssets(dir);
    auto loaded = loadMakeHumanAssets(dir);
    EXPECT_TRUE(loaded) << loaded.error().message;
    return loaded ? std::move(*loaded) : MakeHumanAssets{};
  }();
  return assets;
}

Eigen::Vector3d mirrorX(const Eigen::Vector3d& p) { return {-p.x(), p.y(), p.z()}; }

void expectPoseReached(const PosedArm& posed, const ArmJoints& rest, Side side, const ArmPose& pose,
                       double tolMm) {
  const ArmAngles a = measureArmAngles(posed.joints, side);
  EXPECT_NEAR(a.abduction, pose.abductionRad, 1e-9);
  EXPECT_NEAR(a.elbowFlexion, pose.elbowFlexionRad, 1e-9);
  EXPECT_NEAR(a.internalRotation, pose.internalRotationRad, 1e-9);
  // SC, the clavicle and GH do not move; the bones keep their lengths.
  EXPECT_LT((posed.joints.sc - rest.sc).norm(), tolMm);
  EXPECT_LT((posed.joints.clavicleTail - rest.clavicleTail).norm(), tolMm);
  EXPECT_LT((posed.joints.gh - rest.gh).norm(), tolMm);
  EXPECT_NEAR((posed.joints.elbow - posed.joints.gh).norm(), (rest.elbow - rest.gh).norm(), tolMm);
  EXPECT_NEAR((posed.joints.wrist - posed.joints.elbow).norm(), (rest.wrist - rest.elbow).norm(),
              tolMm);
}

TEST(MakeHumanPose, SyntheticArmReachesThePoseRigidly) {
  const MakeHumanAssets& assets = syntheticAssets();
  ASSERT_GT(assets.vertexCount(), 0);
  const test::SyntheticIndices ix;
  for (const Side side : {Side::Left, Side::Right}) {
    SCOPED_TRACE(std::string(sideName(side)));
    const ArmPose pose{
        .abductionRad = 33 * kDeg, .elbowFlexionRad = 95 * kDeg, .internalRotationRad = 12 * kDeg};
    const auto rest = armJoints(assets, assets.baseDm, side);
    ASSERT_TRUE(rest);
    const auto posed = poseArm(assets, assets.baseDm, side, pose);
    ASSERT_TRUE(posed) << posed.error().message;
    expectPoseReached(*posed, *rest, side, pose, 1e-12);
    // Skinned joint vertices equal the forward kinematics.
    const auto skinned = armJoints(assets, posed->vertices, side);
    ASSERT_TRUE(skinned);
    EXPECT_LT((skinned->elbow - posed->joints.elbow).norm(), 1e-12);
    EXPECT_LT((skinned->wrist - posed->joints.wrist).norm(), 1e-12);
    EXPECT_LT((skinned->handEnd - posed->joints.handEnd).norm(), 1e-12);
    const int skin = side == Side::Left ? 0 : ix.rightArmOffset;
    for (int k = 0; k < 4; ++k) {
      auto restOf = [&](int i) -> Eigen::Vector3d { return assets.baseDm.row(i).transpose(); };
      auto posedOf = [&](int i) -> Eigen::Vector3d { return posed->vertices.row(i).transpose(); };
      const int upper = ix.upperArmLeft + skin + k, fore = ix.forearmLeft + skin + k,
                elbow = ix.elbowSkinLeft + skin + k;
      EXPECT_LT((posedOf(upper) - posed->humerusFromRest * restOf(upper)).norm(), 1e-12);
      EXPECT_LT((posedOf(fore) - posed->forearmFromRest * restOf(fore)).norm(), 1e-12);
      // Half/half weights blend the two motions linearly.
      const Eigen::Vector3d blended = 0.5 * (posed->humerusFromRest * restOf(elbow)) +
                                      0.5 * (posed->forearmFromRest * restOf(elbow));
      EXPECT_LT((posedOf(elbow) - blended).norm(), 1e-12);
    }
    // The torso and the other arm stay.
    const int otherSkin = side == Side::Left ? ix.rightArmOffset : 0;
    for (int i : {0, 3, 7, ix.upperArmLeft + otherSkin, ix.forearmLeft + otherSkin})
      EXPECT_EQ(posed->vertices.row(i), assets.baseDm.row(i)) << "vertex " << i;
  }
}

TEST(MakeHumanPose, LeftAndRightAreMirrorImages) {
  const MakeHumanAssets& assets = syntheticAssets();
  const ArmPose pose{};
  const auto left = poseArm(assets, assets.baseDm, Side::Left, pose);
  const auto right = poseArm(assets, assets.baseDm, Side::Right, pose);
  ASSERT_TRUE(left && right);
  for (Eigen::Index i = 0; i < assets.vertexCount(); ++i) {
    // Posing the left arm of the mirrored body is posing the right arm of this one.
    const Eigen::Vector3d l = left->vertices.row(i).transpose();
    const Eigen::Vector3d r = right->vertices.row(assets.mirror[i]).transpose();
    EXPECT_LT((mirrorX(l) - r).norm(), 1e-5) << "vertex " << i;  // file holds 6 decimals
  }
}

TEST(MakeHumanPose, RestAnglesGiveTheRestBody) {
  const MakeHumanAssets& assets = syntheticAssets();
  const auto rest = armJoints(assets, assets.baseDm, Side::Left);
  ASSERT_TRUE(rest);
  const ArmAngles a = measureArmAngles(*rest, Side::Left);
  const auto posed =
      poseArm(assets, assets.baseDm, Side::Left, {a.abduction, a.elbowFlexion, a.internalRotation});
  ASSERT_TRUE(posed);
  EXPECT_LT((posed->vertices - assets.baseDm).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(MakeHumanPose, RefusesImpossiblePoses) {
  const MakeHumanAssets& assets = syntheticAssets();
  for (const ArmPose pose :
       {ArmPose{.abductionRad = 170 * kDeg}, ArmPose{.elbowFlexionRad = 0},
        ArmPose{.elbowFlexionRad = 175 * kDeg}, ArmPose{.internalRotationRad = 120 * kDeg},
        ArmPose{.abductionRad = std::nan("")}}) {
    const auto posed = poseArm(assets, assets.baseDm, Side::Left, pose);
    ASSERT_FALSE(posed);
    EXPECT_EQ(posed.error().code, ErrorCode::InvalidArgument);
  }
  // A straight rest arm has no flexion axis.
  Vertices straight = assets.baseDm;
  const test::SyntheticIndices ix;
  const Eigen::Vector3d gh = straight.row(ix.jointsLeft + 2),
                        elbow = straight.row(ix.jointsLeft + 3);
  straight.row(ix.jointsLeft + 4) = (2 * elbow - gh).transpose();
  const auto posed = poseArm(assets, straight, Side::Left, {});
  ASSERT_FALSE(posed);
  EXPECT_EQ(posed.error().code, ErrorCode::NumericalFailure);
  // A skeleton without the arm bones.
  MakeHumanAssets noWrist = assets;
  noWrist.boneIndex.erase("wrist.R");
  EXPECT_EQ(armJoints(noWrist, assets.baseDm, Side::Right).error().code, ErrorCode::MalformedFile);
}

TEST(MakeHumanPose, RealArmReachesEveryScanPose) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  const auto targets = macroTargets({.gender = 1});
  ASSERT_TRUE(targets);
  const auto restDm = morphVertices(*assets, *targets);
  ASSERT_TRUE(restDm);
  const Vertices rest = *restDm * 100.0;  // mm; the origin does not matter for posing
  for (const Side side : {Side::Left, Side::Right})
    for (const double abd : {30.0, 40.0, 60.0})
      for (const double flex : {80.0, 100.0})
        for (const double rot : {0.0, 20.0, -15.0}) {
          SCOPED_TRACE(fmt::format("{} {} {} {}", sideName(side), abd, flex, rot));
          const ArmPose pose{abd * kDeg, flex * kDeg, rot * kDeg};
          const auto restJoints = armJoints(*assets, rest, side);
          const auto posed = poseArm(*assets, rest, side, pose);
          ASSERT_TRUE(posed) << posed.error().message;
          expectPoseReached(*posed, *restJoints, side, pose, 1e-9);
          // The joint cubes are weighted to their bones: skinning them gives the FK joints.
          const auto skinned = armJoints(*assets, posed->vertices, side);
          EXPECT_LT((skinned->elbow - posed->joints.elbow).norm(), 1e-6);
          EXPECT_LT((skinned->wrist - posed->joints.wrist).norm(), 1e-6);
          EXPECT_LT((skinned->gh - posed->joints.gh).norm(), 1e-6);
        }
}

TEST(MakeHumanPose, RealLeftAndRightPosesAreMirrorImages) {
  EXOFIT_REQUIRE_MAKEHUMAN(assets);
  const auto targets = macroTargets({.gender = 1});
  const auto restDm = morphVertices(*assets, *targets);
  ASSERT_TRUE(restDm);
  const Vertices rest = *restDm * 100.0;
  const auto left = poseArm(*assets, rest, Side::Left, {});
  const auto right = poseArm(*assets, rest, Side::Right, {});
  ASSERT_TRUE(left && right);
  double worstVertex = 0.0, worstRestVertex = 0.0;
  for (Eigen::Index i = 0; i < assets->bodyVertexCount; ++i) {
    const Eigen::Vector3d l = left->vertices.row(i).transpose();
    const Eigen::Vector3d r = right->vertices.row(assets->mirror[i]).transpose();
    worstVertex = std::max(worstVertex, (mirrorX(l) - r).norm());
    worstRestVertex = std::max(
        worstRestVertex,
        (mirrorX(rest.row(i).transpose()) - rest.row(assets->mirror[i]).transpose()).norm());
  }
  const double joints = std::max({(mirrorX(left->joints.elbow) - right->joints.elbow).norm(),
                                  (mirrorX(left->joints.wrist) - right->joints.wrist).norm(),
                                  (mirrorX(left->joints.gh) - right->joints.gh).norm(),
                                  (mirrorX(left->joints.sc) - right->joints.sc).norm()});
  std::printf(
      "[ mirror ] rest body asymmetry %.2e mm; posed left vs right: vertices %.2e mm, "
      "joints %.2e mm\n",
      worstRestVertex, worstVertex, joints);
  // The posing adds no asymmetry beyond the body's own.
  EXPECT_LT(joints, 1e-6);
  EXPECT_LT(worstVertex, worstRestVertex + 1e-6);
}

}  // namespace
}  // namespace exofit::mannequin
