// SPDX-License-Identifier: GPL-3.0-or-later
// The MakeHuman rig's arm: joint centres as means of joint-cube vertices, the arm angles as the
// asset folder's SOURCE.md defines them, and posing one arm by linear-blend skinning with three
// rigid rotations about rest-pose centres (T_e elbow flexion, T_i humeral rotation, T_a
// abduction). Every function works in MakeHuman's axes (+Y up, +Z anterior, +X the subject's
// LEFT) with any unit and origin; docs/makehuman.md states the conventions and signs.
#pragma once

#include <Eigen/Core>
#include <numbers>

#include "exofit/core/anatomy.h"
#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/core/transform.h"
#include "exofit/mannequin/makehuman_assets.h"

namespace exofit::mannequin {

// The rig joints of one arm, in the frame and unit of the vertices they were taken from.
struct ArmJoints {
  Eigen::Vector3d sc = Eigen::Vector3d::Zero();            // clavicle.X____head (rig SC, deep)
  Eigen::Vector3d clavicleTail = Eigen::Vector3d::Zero();  // clavicle.X____tail (scapula cube)
  Eigen::Vector3d gh = Eigen::Vector3d::Zero();            // upperarm01.X____head (GH centre)
  Eigen::Vector3d elbow = Eigen::Vector3d::Zero();         // lowerarm01.X____head
  Eigen::Vector3d wrist = Eigen::Vector3d::Zero();         // wrist.X____head
  Eigen::Vector3d handEnd = Eigen::Vector3d::Zero();       // wrist.X____tail
};

// The rig bone name of `base` on `side`: "upperarm01" → "upperarm01.L" for the left arm.
std::string armBoneName(std::string_view base, Side side);

// The joints of the `side` arm from `vertices` (all vertices, helpers included, so the joint
// cubes are there). Error: MalformedFile when the skeleton lacks one of the bones above.
Result<ArmJoints> armJoints(const MakeHumanAssets& assets, const Vertices& vertices, Side side);

// Arm angles, radians (SOURCE.md definitions, mirrored for the right arm).
struct ArmAngles {
  double abduction = 0.0;         // humerus from −Y in the frontal XY plane, + toward lateral
  double elevation = 0.0;         // humerus from −Y in 3D
  double elbowFlexion = 0.0;      // between (elbow − GH) and (wrist − elbow); 0 = straight
  double internalRotation = 0.0;  // forearm ⊥ humerus from +Z ⊥ humerus, + toward medial
  double shoulderFlexion = 0.0;   // humerus out of the frontal plane, asin(û·Z), + anterior
};

// The angles of `joints` of the `side` arm.
ArmAngles measureArmAngles(const ArmJoints& joints, Side side);

// A requested arm pose, radians. Defaults: the posed samples' 35°, 90°, 10°.
struct ArmPose {
  double abductionRad = 35.0 * std::numbers::pi / 180.0;
  double elbowFlexionRad = 90.0 * std::numbers::pi / 180.0;
  double internalRotationRad = 10.0 * std::numbers::pi / 180.0;
};

// Hard limits of poseArm (plain LBS folds the skin beyond them), degrees.
inline constexpr double kPoseArmMinAbductionDeg = -10.0, kPoseArmMaxAbductionDeg = 120.0;
inline constexpr double kPoseArmMinElbowFlexionDeg = 5.0, kPoseArmMaxElbowFlexionDeg = 150.0;
inline constexpr double kPoseArmMaxAbsInternalRotationDeg = 90.0;

// The posed body and its forward kinematics.
struct PosedArm {
  Vertices vertices;                            // every vertex, skinned
  ArmJoints joints;                             // posed joints (forward kinematics)
  Rigid3 humerusFromRest = Rigid3::Identity();  // T_a·T_i (upperarm01/02)
  Rigid3 forearmFromRest = Rigid3::Identity();  // T_a·T_i·T_e (lowerarm01 and below)
  ArmAngles restAngles;                         // the angles before posing
};

// Poses the `side` arm of `rest` (rest-pose vertices, all of them) to `pose`:
// T_e = rotation about n = u × f through the elbow by (flexion − current flexion), T_i = rotation
// about û through GH by ±(rotation − current rotation), T_a = rotation about ±Z through GH by
// (abduction − current abduction) (signs: + for the left arm, − for the right, so both arms
// reach the same anatomical angles); forearm bones get T_a·T_i·T_e, humerus bones T_a·T_i, all
// others identity; vertices are blended with the normalised skin weights. Errors:
// InvalidArgument (a pose angle outside the limits above or not finite), MalformedFile (bones
// missing), NumericalFailure (a rest arm that is straight or vertical, where the angles are
// undefined).
Result<PosedArm> poseArm(const MakeHumanAssets& assets, const Vertices& rest, Side side,
                         const ArmPose& pose);

}  // namespace exofit::mannequin
