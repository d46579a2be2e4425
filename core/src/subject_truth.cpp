// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/subject_truth.h"

namespace exofit {

namespace {
Axis moveAxis(const Axis& a, const Rigid3& t) {
  return Axis{.pointMm = t * a.pointMm, .direction = (t.linear() * a.direction).normalized()};
}
}  // namespace

SubjectTruth transformTruth(const SubjectTruth& truth, const Rigid3& newFromOld) {
  SubjectTruth out = truth;
  out.bodyFromMesh = truth.bodyFromMesh * newFromOld.inverse();
  out.joints = JointCentres{.scMm = newFromOld * truth.joints.scMm,
                            .ghMm = newFromOld * truth.joints.ghMm,
                            .elbowMm = newFromOld * truth.joints.elbowMm,
                            .wristMm = newFromOld * truth.joints.wristMm};
  for (auto& [id, p] : out.landmarksMm) p = newFromOld * p;
  for (auto& [name, p] : out.pointsMm) p = newFromOld * p;
  if (truth.axes) {
    const AxisSet& a = *truth.axes;
    out.axes =
        AxisSet{moveAxis(a.a1, newFromOld), moveAxis(a.a2, newFromOld), moveAxis(a.a3, newFromOld),
                moveAxis(a.a4, newFromOld), moveAxis(a.a5, newFromOld)};
  }
  return out;
}

}  // namespace exofit
