// SPDX-License-Identifier: GPL-3.0-or-later
#include "synthetic_subject.h"

#include "exofit/core/subject_parameters.h"
#include "exofit/kinematics/forward_kinematics.h"

namespace exofit::test {

SubjectTruth syntheticTruth(const SyntheticArm& arm) {
  using namespace kinematics;
  // With h1 = t = e1 = a1 = a2 = 0 the chain's frame origins sit on the anatomical joints:
  // frame 3 at GH, frame 5 at the elbow, and the tracked point at the wrist. Joint i turns
  // about frame i's z axis.
  ChainDimensions c;
  c.y1Mm = -14.0;
  c.c1Mm = arm.d1Mm;
  c.c2Mm = 21.89;
  c.h2Mm = arm.d2Mm + c.c2Mm - c.y1Mm;
  c.b1Mm = 0.4 * arm.d3Mm;
  c.b2Mm = arm.d3Mm - c.b1Mm;
  c.mMm = arm.d4Mm;
  const ExoskeletonModel model = *ExoskeletonModel::create({.dimensions = c});
  JointAngles q;
  q << radians(arm.clavicleDeg), radians(arm.abductionDeg), radians(arm.flexionDeg),
      radians(arm.humeralRotationDeg), radians(arm.elbowDeg);
  const auto frames = chainFrames(model, q);
  const KinematicBaseFrame base{.originBodyMm = arm.plateBodyMm, .side = arm.side};
  const Rigid3 meshFromBody = arm.bodyFromMesh.inverse();
  const auto point = [&](const Eigen::Vector3d& pBase) {
    return Eigen::Vector3d(meshFromBody * toBodyFrame(base, pBase));
  };
  const auto axis = [&](const Eigen::Vector3d& pBase, const Eigen::Vector3d& dBase) {
    const Eigen::Vector3d dBody =
        directionToBaseFrame(base, dBase);  // the mirror is its own inverse
    return Axis{.pointMm = point(pBase), .direction = (meshFromBody.linear() * dBody).normalized()};
  };
  const Eigen::Vector3d sc(0.0, arm.scDepthMm, 0.0);
  const Eigen::Vector3d gh = frames[2].topRightCorner<3, 1>();
  const Eigen::Vector3d elbow = frames[4].topRightCorner<3, 1>();
  const Eigen::Vector3d wrist = trackedPointByChain(model, q);

  SubjectTruth t;
  t.subjectId = "synthetic_" + std::string(sideName(arm.side));
  t.generator = "exofit tests (synthetic_subject)";
  t.side = arm.side;
  t.bodyFromMesh = arm.bodyFromMesh;
  t.joints = {
      .scMm = point(sc), .ghMm = point(gh), .elbowMm = point(elbow), .wristMm = point(wrist)};
  t.axes = AxisSet{axis(sc, frames[0].block<3, 1>(0, 2)), axis(gh, frames[1].block<3, 1>(0, 2)),
                   axis(gh, frames[3].block<3, 1>(0, 2)), axis(gh, frames[2].block<3, 1>(0, 2)),
                   axis(elbow, frames[4].block<3, 1>(0, 2))};
  t.dimensions = SubjectDimensions{
      .d1Mm = arm.d1Mm, .d2Mm = arm.d2Mm, .d3Mm = arm.d3Mm, .d4Mm = arm.d4Mm, .tMm = arm.tMm};
  t.pointsMm["back_plate"] = point(Eigen::Vector3d::Zero());
  t.landmarksMm[LandmarkId::P1] = t.joints.scMm;
  t.landmarksMm[LandmarkId::P4Prime] = t.joints.ghMm;
  t.landmarksMm[LandmarkId::P8] = t.joints.wristMm;
  t.landmarksMm[LandmarkId::P11] = t.joints.elbowMm;
  t.pose = {{"clavicle_deg", arm.clavicleDeg},
            {"abduction_deg", arm.abductionDeg},
            {"flexion_deg", arm.flexionDeg},
            {"humeral_rotation_deg", arm.humeralRotationDeg},
            {"elbow_flexion_deg", arm.elbowDeg}};
  return t;
}

}  // namespace exofit::test
