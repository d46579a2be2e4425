// SPDX-License-Identifier: GPL-3.0-or-later
// A virtual subject whose joints and axes are placed by the 4×4 chain of [PM18] Table 1 at
// known dimensions and scan-pose angles, so tests know exactly what parameter derivation must
// return. Used by the kinematics, io and CLI tests.
#pragma once

#include "exofit/core/subject_truth.h"

namespace exofit::test {

struct SyntheticArm {
  Side side = Side::Right;
  double d1Mm = 160.0;       // SC → GH in the coronal plane
  double d2Mm = 70.0;        // back plate → GH, anterior
  double d3Mm = 290.0;       // GH → elbow
  double d4Mm = 250.0;       // elbow → wrist
  double tMm = 45.0;         // upper-arm half-thickness
  double scDepthMm = 150.0;  // SC in front of the back plate (on A1)
  // Scan-pose chain angles γ1…γ5, degrees.
  double clavicleDeg = 8.0;
  double abductionDeg = 27.0;
  double flexionDeg = 10.0;
  double humeralRotationDeg = -20.0;
  double elbowDeg = 85.0;
  Eigen::Vector3d plateBodyMm{60.0, -110.0, 1350.0};  // the back plate point, body frame
  Rigid3 bodyFromMesh = Rigid3::Identity();           // mesh frame of the written truth
};

// The truth of that subject: joint centres, axes A1–A5, points_mm.back_plate, dimensions
// (d1–d4, t) and pose, all in the mesh frame (mm).
SubjectTruth syntheticTruth(const SyntheticArm& arm = {});

}  // namespace exofit::test
