// SPDX-License-Identifier: GPL-3.0-or-later
#include "makehuman_truth_checks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>

#include "exofit/core/angles.h"
#include "exofit/core/mesh_validation.h"

namespace exofit::test {

namespace {

// Winding number of the closed triangle mesh about `p`: the triangles' solid angles summed
// (Van Oosterom & Strackee 1983) over 4π; 1 inside an outward-oriented surface, 0 outside.
double windingNumber(const Mesh& mesh, const Eigen::Vector3d& p) {
  double solidAngle = 0.0;
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(f, 0)).transpose() - p;
    const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(f, 1)).transpose() - p;
    const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(f, 2)).transpose() - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    solidAngle += 2.0 * std::atan2(a.dot(b.cross(c)),
                                   la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb);
  }
  return solidAngle / (4.0 * std::numbers::pi);
}

}  // namespace

// The truth is consistent with itself and with the frame conventions of docs/makehuman.md.
void expectConsistentTruth(const mannequin::MakeHumanSubject& s,
                           const mannequin::MakeHumanSubjectOptions& o) {
  const SubjectTruth& t = s.truth;
  const Eigen::Matrix3d bodyFromMesh = t.bodyFromMesh.linear();
  EXPECT_TRUE(isProperRotation(bodyFromMesh));
  const Eigen::Vector3d anteriorMesh = bodyFromMesh.transpose() * Eigen::Vector3d::UnitY();
  const Eigen::Vector3d upMesh = bodyFromMesh.transpose() * Eigen::Vector3d::UnitZ();
  // The scanned GH lies toward the scanned side: body x < 0 on the left, > 0 on the right.
  const Eigen::Vector3d ghBody = t.bodyFromMesh * t.joints.ghMm;
  EXPECT_GT(lateralSign(o.side) * ghBody.x(), 100.0);
  EXPECT_GT((t.bodyFromMesh * t.joints.scMm).z(), (t.bodyFromMesh * t.joints.elbowMm).z());
  // P1 is the skin straight anterior of the rig SC, 5–8 cm in front of it (SOURCE.md caveat).
  const Eigen::Vector3d p1 = t.landmarksMm.at(LandmarkId::P1);
  const double depth = (p1 - t.joints.scMm).dot(anteriorMesh);
  EXPECT_GT(depth, 45.0);
  EXPECT_LT(depth, 80.0);
  EXPECT_LT((p1 - t.joints.scMm - depth * anteriorMesh).norm(), 1e-9);
  EXPECT_EQ(t.pointsMm.at("SC_skin_anterior"), p1);
  // GH lies between the deltoid's front (P5) and back (P6) on A2; SC between P1 and the back.
  EXPECT_GT((t.landmarksMm.at(LandmarkId::P5) - t.joints.ghMm).dot(anteriorMesh), 10.0);
  EXPECT_LT((t.landmarksMm.at(LandmarkId::P6) - t.joints.ghMm).dot(anteriorMesh), -10.0);
  EXPECT_LT((t.pointsMm.at("back_plate") - t.joints.scMm).dot(anteriorMesh), -10.0);
  EXPECT_EQ(t.landmarksMm.at(LandmarkId::P4Prime), t.joints.ghMm);
  EXPECT_EQ(t.landmarksMm.at(LandmarkId::P8), t.joints.wristMm);
  EXPECT_EQ(t.landmarksMm.at(LandmarkId::P11), t.joints.elbowMm);
  // Axes: A1, A2 normal to the coronal plane; A3 through GH and the elbow; A4 ⊥ A2, A3; A5 the
  // hinge through the elbow, ⊥ A3.
  ASSERT_TRUE(t.axes);
  const AxisSet& a = *t.axes;
  for (const Axis* axis : {&a.a1, &a.a2, &a.a3, &a.a4, &a.a5})
    EXPECT_NEAR(axis->direction.norm(), 1.0, 1e-12);
  EXPECT_LT(angleBetweenLines(a.a1.direction, anteriorMesh), 1e-12);
  EXPECT_LT(distanceToAxis(a.a1, t.joints.scMm), 1e-9);
  EXPECT_LT(angleBetweenLines(a.a2.direction, anteriorMesh), 1e-12);
  EXPECT_LT(distanceToAxis(a.a3, t.joints.elbowMm), 1e-9);
  EXPECT_NEAR(a.a4.direction.dot(a.a2.direction), 0.0, 1e-12);
  EXPECT_NEAR(a.a4.direction.dot(a.a3.direction), 0.0, 1e-12);
  EXPECT_NEAR(a.a5.direction.dot(a.a3.direction), 0.0, 1e-12);
  EXPECT_LT(distanceToAxis(a.a5, t.joints.elbowMm), 1e-9);
  // Dimensions: d1 is the coronal projection of the 3D SC–GH distance.
  ASSERT_TRUE(t.dimensions);
  const SubjectDimensions& d = *t.dimensions;
  const Eigen::Vector3d scGh = t.joints.ghMm - t.joints.scMm;
  EXPECT_NEAR(d.d1Mm, std::hypot(scGh.dot(bodyFromMesh.row(0)), scGh.dot(upMesh)), 1e-9);
  EXPECT_LE(d.d1Mm, t.parameters.at("sc_gh_3d_mm") + 1e-9);
  EXPECT_NEAR(d.d3Mm, (t.joints.elbowMm - t.joints.ghMm).norm(), 1e-9);
  EXPECT_NEAR(d.d4Mm, (t.joints.wristMm - t.joints.elbowMm).norm(), 1e-9);
  EXPECT_GT(d.d2Mm, 20.0);
  EXPECT_GT(d.tMm, 25.0);
  EXPECT_LT(d.tMm, 80.0);
  // The section and the MakeHuman loop measure the same arm within a few millimetres.
  EXPECT_NEAR(d.tMm, t.parameters.at("upper_arm_loop_t_mm"), 8.0);
  if (o.pose) {
    EXPECT_NEAR(t.pose.at("abduction_deg"), o.pose->abductionRad / kDeg, 1e-9);
    EXPECT_NEAR(t.pose.at("elbow_flexion_deg"), o.pose->elbowFlexionRad / kDeg, 1e-9);
    EXPECT_NEAR(t.pose.at("internal_rotation_deg"), o.pose->internalRotationRad / kDeg, 1e-9);
  }
  EXPECT_EQ(t.side, o.side);
  EXPECT_EQ(t.meshUnit, LengthUnit::Millimetre);
  // The skin keeps hm08's numbering and quads, split in two.
  EXPECT_EQ(s.mesh.vertexCount(), 13380);
  EXPECT_EQ(s.mesh.faceCount(), 2 * 13378);
  // hm08's body group is one closed, outward-oriented surface (a sphere: χ = 2).
  const ValidationReport report = validateMesh(s.mesh);
  EXPECT_TRUE(report.closed);
  EXPECT_EQ(report.eulerCharacteristic, 2);
  EXPECT_EQ(report.components, 1);
  EXPECT_TRUE(report.orientationConsistent);
  EXPECT_GT(signedVolume(s.mesh), 3e7);  // mm³: tens of litres, positive = outward faces
  // Every joint centre lies inside the skin, the posed elbow and wrist included.
  for (const auto& [name, joint] :
       {std::pair{"SC", t.joints.scMm}, std::pair{"GH", t.joints.ghMm},
        std::pair{"elbow", t.joints.elbowMm}, std::pair{"wrist", t.joints.wristMm}})
    EXPECT_NEAR(windingNumber(s.mesh, joint), 1.0, 1e-6) << name << " is not inside the body";
}

}  // namespace exofit::test
