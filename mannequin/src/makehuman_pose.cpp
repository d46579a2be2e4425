// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/mannequin/makehuman_pose.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <string>

namespace exofit::mannequin {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// +1 for the left arm (+X lateral in MakeHuman's axes), −1 for the right.
double mhLateral(Side side) { return side == Side::Left ? 1.0 : -1.0; }

Result<int> findBone(const MakeHumanAssets& assets, std::string_view base, Side side) {
  const std::string name = armBoneName(base, side);
  const auto it = assets.boneIndex.find(name);
  if (it == assets.boneIndex.end())
    return fail(ErrorCode::MalformedFile,
                fmt::format("the skeleton has no bone '{}'; use MakeHuman's default skeleton "
                            "(rigs/default.mhskel)",
                            name));
  return it->second;
}

// Bone `b` or one of its ancestors is `root`.
bool descendsFrom(const MakeHumanAssets& assets, int b, int root) {
  for (; b >= 0; b = assets.bones[b].parent)
    if (b == root) return true;
  return false;
}

// The component of `v` perpendicular to the unit vector `axis`.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& v, const Eigen::Vector3d& axis) {
  return v - v.dot(axis) * axis;
}

}  // namespace

std::string armBoneName(std::string_view base, Side side) {
  return std::string(base) + (side == Side::Left ? ".L" : ".R");
}

Result<ArmJoints> armJoints(const MakeHumanAssets& assets, const Vertices& vertices, Side side) {
  auto joint = [&](std::string_view bone, bool head) -> Result<Eigen::Vector3d> {
    auto b = findBone(assets, bone, side);
    if (!b) return std::unexpected(b.error());
    const MakeHumanBone& mb = assets.bones[*b];
    // [SOURCE.md] the joint is the mean of its vertex list (Skeleton.getJointPosition).
    return meanOfVertices(vertices, assets.joints.at(head ? mb.headJoint : mb.tailJoint));
  };
  ArmJoints j;
  const std::array<std::tuple<Eigen::Vector3d*, const char*, bool>, 6> wanted{{
      {&j.sc, "clavicle", true},
      {&j.clavicleTail, "clavicle", false},
      {&j.gh, "upperarm01", true},
      {&j.elbow, "lowerarm01", true},
      {&j.wrist, "wrist", true},
      {&j.handEnd, "wrist", false},
  }};
  for (const auto& [slot, bone, head] : wanted) {
    auto p = joint(bone, head);
    if (!p) return std::unexpected(p.error());
    *slot = *p;
  }
  return j;
}

ArmAngles measureArmAngles(const ArmJoints& j, Side side) {
  const double s = mhLateral(side);
  const Eigen::Vector3d u = (j.elbow - j.gh).normalized();
  const Eigen::Vector3d f = j.wrist - j.elbow;
  ArmAngles a;
  a.abduction = std::atan2(s * u.x(), -u.y());
  a.elevation = std::acos(std::clamp(-u.y(), -1.0, 1.0));
  a.elbowFlexion = std::acos(std::clamp(u.dot(f.normalized()), -1.0, 1.0));
  const Eigen::Vector3d zPerp = perpendicular(Eigen::Vector3d::UnitZ(), u);
  const Eigen::Vector3d fPerp = perpendicular(f, u);
  // For the left arm a right-handed turn about û carries +Z toward medial (−X); the right arm
  // is the mirror image, so its sign flips.
  a.internalRotation = std::atan2(s * u.dot(zPerp.cross(fPerp)), zPerp.dot(fPerp));
  a.shoulderFlexion = std::asin(std::clamp(u.z(), -1.0, 1.0));
  return a;
}

Result<PosedArm> poseArm(const MakeHumanAssets& assets, const Vertices& rest, Side side,
                         const ArmPose& pose) {
  const double abdDeg = pose.abductionRad / kDeg, flexDeg = pose.elbowFlexionRad / kDeg,
               rotDeg = pose.internalRotationRad / kDeg;
  if (!std::isfinite(abdDeg) || abdDeg < kPoseArmMinAbductionDeg ||
      abdDeg > kPoseArmMaxAbductionDeg)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("abduction {:.1f}° is outside {}…{}°", abdDeg, kPoseArmMinAbductionDeg,
                            kPoseArmMaxAbductionDeg));
  if (!std::isfinite(flexDeg) || flexDeg < kPoseArmMinElbowFlexionDeg ||
      flexDeg > kPoseArmMaxElbowFlexionDeg)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("elbow flexion {:.1f}° is outside {}…{}° (0 = straight arm)", flexDeg,
                            kPoseArmMinElbowFlexionDeg, kPoseArmMaxElbowFlexionDeg));
  if (!std::isfinite(rotDeg) || std::abs(rotDeg) > kPoseArmMaxAbsInternalRotationDeg)
    return fail(ErrorCode::InvalidArgument, fmt::format("internal rotation {:.1f}° is outside ±{}°",
                                                        rotDeg, kPoseArmMaxAbsInternalRotationDeg));
  auto joints = armJoints(assets, rest, side);
  if (!joints) return std::unexpected(joints.error());
  const ArmJoints& j = *joints;
  const Eigen::Vector3d u = j.elbow - j.gh;
  const Eigen::Vector3d f = j.wrist - j.elbow;
  const Eigen::Vector3d n = u.cross(f);
  const Eigen::Vector3d uHat = u.normalized();
  if (n.norm() < 1e-9 * u.norm() * f.norm() ||
      perpendicular(Eigen::Vector3d::UnitZ(), uHat).norm() < 1e-6)
    return fail(ErrorCode::NumericalFailure,
                "the rest arm is straight or its humerus is antero-posterior; the flexion "
                "axis or the rotation reference is undefined");
  const ArmAngles now = measureArmAngles(j, side);
  const double s = mhLateral(side);

  // [SOURCE.md, "Posing the arm"] three rotations about rest-pose centres.
  const Rigid3 te = rotationAbout(j.elbow, n.normalized(), pose.elbowFlexionRad - now.elbowFlexion);
  const Rigid3 ti =
      rotationAbout(j.gh, uHat, s * (pose.internalRotationRad - now.internalRotation));
  const Rigid3 ta =
      rotationAbout(j.gh, s * Eigen::Vector3d::UnitZ(), pose.abductionRad - now.abduction);

  PosedArm out;
  out.restAngles = now;
  out.humerusFromRest = ta * ti;
  out.forearmFromRest = ta * ti * te;

  auto humerus = findBone(assets, "upperarm01", side);
  auto forearm = findBone(assets, "lowerarm01", side);
  if (!humerus) return std::unexpected(humerus.error());
  if (!forearm) return std::unexpected(forearm.error());
  // Forearm set: lowerarm01 and every descendant (hand, fingers); humerus set: upperarm01 and
  // its descendants outside the forearm set (upperarm02). Clavicle and shoulder01 stay fixed.
  std::vector<const Rigid3*> boneMotion(assets.bones.size(), nullptr);
  for (int b = 0; b < static_cast<int>(assets.bones.size()); ++b) {
    if (descendsFrom(assets, b, *forearm))
      boneMotion[b] = &out.forearmFromRest;
    else if (descendsFrom(assets, b, *humerus))
      boneMotion[b] = &out.humerusFromRest;
  }

  // Linear blend skinning: v' = Σ_b w_b M_b v, weights normalised per vertex. Raw 3×4
  // row-major matrices: the loop covers every vertex, also in Debug test builds.
  using Affine34 = std::array<double, 12>;
  auto rows34 = [](const Rigid3& m) {
    Affine34 a{};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) a[4 * r + c] = m.matrix()(r, c);
    return a;
  };
  const Affine34 identity = rows34(Rigid3::Identity()), humerusRows = rows34(out.humerusFromRest),
                 forearmRows = rows34(out.forearmFromRest);
  out.vertices = rest;
  const SkinWeights& skin = assets.skin;
  double* posedRows = out.vertices.data();
  for (Eigen::Index v = 0; v < rest.rows(); ++v) {
    Affine34 blend{};
    bool moves = false;
    for (int k = skin.offsets[v]; k < skin.offsets[v + 1]; ++k) {
      const Rigid3* motion = boneMotion[skin.bones[k]];
      moves = moves || motion != nullptr;
      const Affine34& m = motion == nullptr                ? identity
                          : motion == &out.humerusFromRest ? humerusRows
                                                           : forearmRows;
      for (int i = 0; i < 12; ++i) blend[i] += skin.weights[k] * m[i];
    }
    if (!moves) continue;
    double* p = posedRows + 3 * v;
    const double x = p[0], y = p[1], z = p[2];
    for (int r = 0; r < 3; ++r)
      p[r] = blend[4 * r] * x + blend[4 * r + 1] * y + blend[4 * r + 2] * z + blend[4 * r + 3];
  }

  // [SOURCE.md] posed truth: SC and GH unchanged, elbow' = T_a·T_i·elbow,
  // wrist' = T_a·T_i·T_e·wrist.
  out.joints = j;
  out.joints.elbow = out.humerusFromRest * j.elbow;
  out.joints.wrist = out.forearmFromRest * j.wrist;
  out.joints.handEnd = out.forearmFromRest * j.handEnd;
  return out;
}

}  // namespace exofit::mannequin
