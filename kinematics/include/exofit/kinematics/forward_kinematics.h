// SPDX-License-Identifier: GPL-3.0-or-later
// Forward kinematics of one pose ([PM18] eqs. 2–11): the ZXZ-Euler chain as 4×4 transforms,
// the closed form of the tracked point, and its positional Jacobian. Lengths mm, angles
// radians, results in the kinematic base frame.
#pragma once

#include <Eigen/Core>
#include <array>

#include "exofit/kinematics/exoskeleton_model.h"

namespace exofit::kinematics {

// One row of [PM18] Table 1 / Table 5: a rotation R = Rz(α)·Rx(β)·Rz(γ) and a translation.
struct EulerRow {
  double alphaRad = 0.0;
  double betaRad = 0.0;
  double gammaRad = 0.0;
  Eigen::Vector3d translationMm = Eigen::Vector3d::Zero();  // (dx, dy, dz)
};

// Rz(α)·Rx(β)·Rz(γ).
Eigen::Matrix3d zxzRotation(double alphaRad, double betaRad, double gammaRad);

// E = [R v; 0 1] of one row ([PM18] eq. 2).
Eigen::Matrix4d eulerTransform(const EulerRow& row);

// The six rows of the model's chain at a pose: Table 1 rows 1–6 (coronal, no clavicle) or
// rows 7, 8, 3, 4, 5, 6 (transverse).
std::array<EulerRow, 6> chainRows(const ExoskeletonModel& model, const JointAngles& anglesRad);

// The tracked point in the last frame, ⁶P = (0, a2 − e1 − t, m − a1) ([PM18] eq. 5), mm.
Eigen::Vector3d trackedPointInLastFrame(const ChainDimensions& dimensions);

// base ← frame i for i = 1…6: the running products E1, E1·E2, …, M_T (or N_T).
std::array<Eigen::Matrix4d, 6> chainFrames(const ExoskeletonModel& model,
                                           const JointAngles& anglesRad);

// M_T = E1·…·E6 ([PM18] eq. 3) or N_T = E7·E8·E3·…·E6 (eq. 11).
Eigen::Matrix4d endEffectorTransform(const ExoskeletonModel& model, const JointAngles& anglesRad);

// ⁰P = M_T·⁶P by multiplying the 4×4 chain ([PM18] eq. 4), mm.
Eigen::Vector3d trackedPointByChain(const ExoskeletonModel& model, const JointAngles& anglesRad);

// ⁰P by the closed form ([PM18] eqs. 6–8; the transverse one derived from eq. 11, see
// docs/kinematics.md), mm. Agrees with trackedPointByChain to rounding (~1e-12 mm).
Eigen::Vector3d trackedPoint(const ExoskeletonModel& model, const JointAngles& anglesRad);

// ∂⁰P/∂γ (3×5, mm per radian) of the closed form; the γ1 column is 0 for NoClavicle.
Eigen::Matrix<double, 3, 5> trackedPointJacobian(const ExoskeletonModel& model,
                                                 const JointAngles& anglesRad);

}  // namespace exofit::kinematics
