// SPDX-License-Identifier: GPL-3.0-or-later
// The device side of the per-user parameters (spec §3.1, §4, §5): design offsets that are not
// measured on the subject, the A3 ring, joint ranges and the scissors shoulder mechanism.
// Defaults are the papers' values where the papers give one ([PM18] Tables 2 and 4,
// [C19] Table 2); docs/kinematics.md lists the others and why they were chosen.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string_view>

#include "exofit/core/angles.h"
#include "exofit/core/error.h"

namespace exofit {

// The five joint angles γ1…γ5 of [PM18] Table 1, radians: γ1 clavicle (SC, A1), γ2 abduction
// (A2), γ3 flexion (A4), γ4 humeral rotation (A3 ring), γ5 elbow flexion (A5).
using JointAngles = Eigen::Matrix<double, 5, 1>;
inline constexpr int kJointCount = 5;

// Stable names of the joints in files and on the command line, index 0…4 = γ1…γ5:
// "sc", "abduction", "flexion", "humeral_rotation", "elbow".
std::string_view jointName(int index);
std::optional<int> parseJointName(std::string_view name);

// A closed interval of one joint angle, radians.
struct JointRange {
  double minRad = 0.0;
  double maxRad = 0.0;
  bool contains(double angleRad) const { return angleRad >= minRad && angleRad <= maxRad; }
};
using JointRanges = std::array<JointRange, kJointCount>;

// [PM18] Table 4 (SC −5…15°, shoulder 1/2/3 read as γ2/γ3/γ4: −40…160°, −60…180°,
// −100…20°) and the elbow's 0…145°, which the paper does not give (spec §4).
JointRanges table4JointRanges();

// Where the no-clavicle variant (γ1 fixed) holds its clavicle link.
enum class ClavicleLock {
  AtRestAngle,  // at the subject's scan-pose clavicle angle: the device's GH stays on the subject's
  AtZero,       // at γ1 = 0 literally ([PM18] eq. 9): GH level with the SC joint
};
std::string_view clavicleLockName(ClavicleLock lock);  // "rest" / "zero"
std::optional<ClavicleLock> parseClavicleLock(std::string_view text);

// Link offsets of [PM18] Table 1 that are design choices, mm. y1 and c2 are Table 2's; the
// paper gives no value for h1, e1, a1, a2 (they cancel out of the tracked point), so they
// default to 0: the frames then sit on the anatomical axes and cadgen sets the clearances.
struct DesignOffsets {
  double y1Mm = -14.0;  // J1 from the back plate origin, antero-posterior (plate thickness)
  double c2Mm = 21.89;  // J2 behind J1 (clavicle link step), antero-posterior
  double h1Mm = 0.0;    // J4 lateral of the GH centre along A4
  double e1Mm = 0.0;    // J5 lateral of the A3 ring radius at the elbow
  double a1Mm = 0.0;    // forearm link frame along the forearm from J5
  double a2Mm = 0.0;    // forearm link frame toward the forearm axis
};

// The scissors shoulder mechanism of [C19]: n rhombi of curved links on a sphere.
struct ScissorsDesign {
  double alphaRad = radians(35.0);  // link curvature angle α (arc of the short links)
  double betaRad = radians(8.0);    // intrusive angle β of the bearings
  int rhombi = 2;                   // n ≥ 1
  double sphereRadiusMm = 60.0;     // radius of the sphere the links move on
};

// Checks α > 0, 2αn < 180°, 0 ≤ β < α, n ≥ 1, radius > 0 and finiteness ([C19] eqs. 23–24).
// Error: InvalidParameters naming the violated condition with its values in degrees.
Status validateScissorsDesign(const ScissorsDesign& design);

// Everything about the device that the subject's scan does not decide.
struct DeviceConfig {
  DesignOffsets offsets;
  double ringPositionFraction = 0.5;  // b1 / d3: A3 ring position from GH ("middle of the arm")
  double ringClearanceMm = 5.0;       // ring inner radius = t + clearance
  // γ1's range is relative to the subject's rest clavicle angle; γ2…γ5 are chain angles
  // (0 = arm hanging, elbow straight).
  JointRanges jointRanges = table4JointRanges();
  ClavicleLock noClavicleLock = ClavicleLock::AtRestAngle;
  ScissorsDesign ssm;
};

// Checks every field for finiteness and plausible ranges (offsets within ±500 mm, ring
// fraction in (0, 1), clearance 0–50 mm, ranges min < max within ±360°, the SSM as above).
// Error: InvalidParameters naming the field, its value and the allowed range.
Status validateDeviceConfig(const DeviceConfig& config);

}  // namespace exofit
