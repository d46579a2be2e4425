// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/kinematics/forward_kinematics.h"

#include <Eigen/Geometry>
#include <cmath>

#include "arm_terms.h"

namespace exofit::kinematics {

namespace {

constexpr double kHalfPi = kPi / 2.0;

}  // namespace

Eigen::Matrix3d zxzRotation(double alphaRad, double betaRad, double gammaRad) {
  return (Eigen::AngleAxisd(alphaRad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(betaRad, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(gammaRad, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

Eigen::Matrix4d eulerTransform(const EulerRow& row) {
  Eigen::Matrix4d e = Eigen::Matrix4d::Identity();
  e.topLeftCorner<3, 3>() = zxzRotation(row.alphaRad, row.betaRad, row.gammaRad);
  e.topRightCorner<3, 1>() = row.translationMm;
  return e;
}

std::array<EulerRow, 6> chainRows(const ExoskeletonModel& model, const JointAngles& anglesRad) {
  const ChainDimensions& d = model.dimensions();
  const JointAngles q = effectiveAngles(model, anglesRad);
  // [PM18] Table 1, rows 3–6 (shared by all variants).
  const EulerRow e3{-kHalfPi, -kHalfPi, q[2], {d.h1Mm, 0.0, -d.h2Mm}};
  const EulerRow e4{
      kHalfPi, -kHalfPi, q[3], {d.b1Mm, d.tMm * std::sin(q[3]), d.tMm * std::cos(q[3]) - d.h1Mm}};
  const EulerRow e5{0.0, kHalfPi, q[4] - kHalfPi, {0.0, -d.e1Mm, -d.b2Mm}};
  const EulerRow e6{kHalfPi, kHalfPi, 0.0, {d.a1Mm, 0.0, -d.a2Mm}};
  if (model.variant() == Variant::TransverseClavicle) {
    // [PM18] Table 5: E7 turns the clavicle about the base's vertical axis.
    const EulerRow e7{0.0, 0.0, q[0], {d.x1Mm, d.y1Mm, d.z1Mm}};
    const EulerRow e8{0.0, kHalfPi, q[1], {d.c1Mm, -d.c2Mm, 0.0}};
    return {e7, e8, e3, e4, e5, e6};
  }
  const EulerRow e1{0.0, kHalfPi, q[0], {d.x1Mm, d.y1Mm, d.z1Mm}};
  const EulerRow e2{0.0, 0.0, q[1], {d.c1Mm, 0.0, d.c2Mm}};
  return {e1, e2, e3, e4, e5, e6};
}

Eigen::Vector3d trackedPointInLastFrame(const ChainDimensions& d) {
  return {0.0, d.a2Mm - d.e1Mm - d.tMm, d.mMm - d.a1Mm};  // [PM18] eq. 5
}

std::array<Eigen::Matrix4d, 6> chainFrames(const ExoskeletonModel& model,
                                           const JointAngles& anglesRad) {
  const std::array<EulerRow, 6> rows = chainRows(model, anglesRad);
  std::array<Eigen::Matrix4d, 6> frames;
  Eigen::Matrix4d running = Eigen::Matrix4d::Identity();
  for (size_t i = 0; i < rows.size(); ++i) {
    running = running * eulerTransform(rows[i]);  // [PM18] eq. 3
    frames[i] = running;
  }
  return frames;
}

Eigen::Matrix4d endEffectorTransform(const ExoskeletonModel& model, const JointAngles& anglesRad) {
  return chainFrames(model, anglesRad).back();
}

Eigen::Vector3d trackedPointByChain(const ExoskeletonModel& model, const JointAngles& anglesRad) {
  const Eigen::Vector4d local = trackedPointInLastFrame(model.dimensions()).homogeneous();
  return (endEffectorTransform(model, anglesRad) * local).head<3>();  // [PM18] eq. 4
}

Eigen::Vector3d trackedPoint(const ExoskeletonModel& model, const JointAngles& anglesRad) {
  const ChainDimensions& d = model.dimensions();
  const JointAngles q = effectiveAngles(model, anglesRad);
  const detail::ArmTerms arm = detail::armTerms(d, q[2], q[3], q[4]);
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]);
  const double offsetY = d.h2Mm - d.c2Mm;
  if (model.variant() == Variant::TransverseClavicle) {
    const double s2 = std::sin(q[1]), c2 = std::cos(q[1]);
    const double u = s2 * arm.a - c2 * arm.c + d.c1Mm;
    const double v = arm.b + offsetY;
    return {c1 * u - s1 * v + d.x1Mm, s1 * u + c1 * v + d.y1Mm, -c2 * arm.a - s2 * arm.c + d.z1Mm};
  }
  // [PM18] eqs. 6–8.
  const double s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
  return {s12 * arm.a - c12 * arm.c + d.c1Mm * c1 + d.x1Mm, arm.b + offsetY + d.y1Mm,
          -c12 * arm.a - s12 * arm.c + d.c1Mm * s1 + d.z1Mm};
}

Eigen::Matrix<double, 3, 5> trackedPointJacobian(const ExoskeletonModel& model,
                                                 const JointAngles& anglesRad) {
  const ChainDimensions& d = model.dimensions();
  const JointAngles q = effectiveAngles(model, anglesRad);
  const double m = d.mMm;
  const double s3 = std::sin(q[2]), c3 = std::cos(q[2]);
  const double s4 = std::sin(q[3]), c4 = std::cos(q[3]);
  const double s5 = std::sin(q[4]), c5 = std::cos(q[4]);
  const detail::ArmTerms arm = detail::armTerms(d, q[2], q[3], q[4]);
  // Partial derivatives of (A, B, C) by γ3, γ4, γ5 (columns 0, 1, 2).
  Eigen::Matrix3d dArm;
  dArm.col(0) << -arm.b, arm.a, 0.0;  // ∂A/∂γ3 = −B, ∂B/∂γ3 = A
  dArm.col(1) << m * s3 * s4 * s5, -m * c3 * s4 * s5, m * c4 * s5;
  dArm.col(2) << -m * (c3 * s5 + s3 * c4 * c5), m * (c3 * c4 * c5 - s3 * s5), m * s4 * c5;

  Eigen::Matrix<double, 3, 5> j;
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]);
  if (model.variant() == Variant::TransverseClavicle) {
    const double s2 = std::sin(q[1]), c2 = std::cos(q[1]);
    const double u = s2 * arm.a - c2 * arm.c + d.c1Mm;
    const double v = arm.b + d.h2Mm - d.c2Mm;
    j.col(0) << -s1 * u - c1 * v, c1 * u - s1 * v, 0.0;
    const double du2 = c2 * arm.a + s2 * arm.c, dw2 = s2 * arm.a - c2 * arm.c;
    j.col(1) << c1 * du2, s1 * du2, dw2;
    for (int k = 0; k < 3; ++k) {
      const double du = s2 * dArm(0, k) - c2 * dArm(2, k), dv = dArm(1, k);
      j.col(2 + k) << c1 * du - s1 * dv, s1 * du + c1 * dv, -c2 * dArm(0, k) - s2 * dArm(2, k);
    }
  } else {
    const double s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
    j.col(1) << c12 * arm.a + s12 * arm.c, 0.0, s12 * arm.a - c12 * arm.c;
    j.col(0) = j.col(1) + Eigen::Vector3d(-d.c1Mm * s1, 0.0, d.c1Mm * c1);
    for (int k = 0; k < 3; ++k)
      j.col(2 + k) << s12 * dArm(0, k) - c12 * dArm(2, k), dArm(1, k),
          -c12 * dArm(0, k) - s12 * dArm(2, k);
  }
  if (model.variant() == Variant::NoClavicle) j.col(0).setZero();
  return j;
}

}  // namespace exofit::kinematics
