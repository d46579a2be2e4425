// SPDX-License-Identifier: GPL-3.0-or-later
// The scissors shoulder mechanism (SSM) of [C19] §2 and spec §5: n rhombi of curved links on
// a sphere whose revolute axes all meet at the sphere centre. Orientation from link angles
// (φ1, φ2, φ6) and from ZXZ angles (θ1, θ2, θ3), inverse kinematics, Jacobians,
// manipulability, singular configurations and the design limits of the intrusive angle β.
// Angles radians; the design (α, β, n, radius) is core's ScissorsDesign.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "exofit/core/device_config.h"
#include "exofit/core/error.h"

namespace exofit::kinematics {

// Joint angles of the links: φ1 base joint, φ2 scissors internal angle (the exterior angle at
// the side vertex B, [C19] eq. 2: 0 stretched, π folded), φ6 end joint.
struct SsmLinkAngles {
  double phi1Rad = 0.0;
  double phi2Rad = 0.0;
  double phi6Rad = 0.0;
};

// ZXZ Euler angles of the end effector ([C19] eq. 6); θ2 is the pitch.
struct SsmZxzAngles {
  double theta1Rad = 0.0;
  double theta2Rad = 0.0;
  double theta3Rad = 0.0;
};

// How link angles map to ZXZ angles. [C19] eqs. 3 and 5 (θ1 = φ1 + φ2/2, θ3 = φ6 − φ2/2)
// hold in the plane only: on the sphere the diagonal bisects the rhombus angle at the base
// vertex, which is 2ψ with cos ψ = tan(θr/2)/tan α, not φ2 (docs/kinematics.md; a test shows
// that eq. 1's loop does not close with eq. 3). Both agree on θ2 (eq. 4).
enum class SsmLinkModel {
  SphericalLoop,   // exact closed loop: θ1 = φ1 + ψ, θ3 = φ6 − ψ
  PaperEquations,  // [C19] eqs. 3–5 as printed
};

// Rz(φ1)·Rz(φ2)·Rx(α)·Rz(−φ2)·Rx(α)·Rz(φ6): [C19] eq. 1 as printed (single rhombus).
Eigen::Matrix3d ssmOrientationEq1(const SsmLinkAngles& links, double alphaRad);

// The pitch of one rhombus: arccos(cos²α − sin²α·cos φ2) ([C19] eq. 4), evaluated as
// 2·asin(sin α·|cos(φ2/2)|).
double ssmRhombusPitch(double phi2Rad, double alphaRad);

// Half the rhombus angle at the base vertex, ψ with cos ψ = tan(θr/2)/tan α (ψ → φ2/2 as α → 0).
double ssmHalfBaseAngle(double phi2Rad, double alphaRad);

// ZXZ angles of n rhombi from link angles: θ2 = n·θr(φ2) (congruent rhombi along one great
// circle), θ1 and θ3 per `model`.
SsmZxzAngles ssmZxzFromLinks(const SsmLinkAngles& links, const ScissorsDesign& design,
                             SsmLinkModel model = SsmLinkModel::SphericalLoop);

// Link angles of n rhombi from ZXZ angles (inverse of ssmZxzFromLinks). Error:
// InvalidArgument when θ2 is outside [0, 2αn], the stretched-to-folded travel.
Result<SsmLinkAngles> ssmLinksFromZxz(const SsmZxzAngles& zxz, const ScissorsDesign& design,
                                      SsmLinkModel model = SsmLinkModel::SphericalLoop);

// Rz(θ1)·Rx(θ2)·Rz(θ3) ([C19] eq. 6).
Eigen::Matrix3d ssmOrientationFromZxz(const SsmZxzAngles& zxz);

// The end-effector orientation by walking the links of n rhombi:
// Rz(φ1)·[Rz(2ψ)·Rx(α)·Rz(−φ2)·Rx(α)]ⁿ·Rz(φ6) (SphericalLoop) or with φ2 in place of 2ψ
// (PaperEquations; equal to eq. 1 for n = 1).
Eigen::Matrix3d ssmOrientationFromLinks(const SsmLinkAngles& links, const ScissorsDesign& design,
                                        SsmLinkModel model = SsmLinkModel::SphericalLoop);

// Angle, radians, between the far vertex reached along the upper chain (A→B→C) and along the
// lower chain (A→D→C) of the first rhombus: 0 when the loop closes.
double ssmLoopClosureError(const SsmLinkAngles& links, double alphaRad, SsmLinkModel model);

// Inverse kinematics [C19] eqs. 7–9 with θ2 ∈ [0, π]. Where sin θ2 = 0 (singular) θ1 + θ3
// (or θ1 − θ3) is all that is defined; the solution then takes θ3 = 0 and sets `singular`.
struct SsmIkSolution {
  SsmZxzAngles zxz;
  bool singular = false;
};
SsmIkSolution ssmInverseKinematics(const Eigen::Matrix3d& orientation);

// ω = J(θ)·θ̇ in the base frame ([C19] eq. 16).
Eigen::Matrix3d ssmZxzJacobian(const SsmZxzAngles& zxz);

// Manipulability |det J(θ)| = |sin θ2| ([C19] eq. 17).
double ssmManipulabilityZxz(double theta2Rad);

// End-effector-frame angular velocity per link rate, ᵉω = J(φ)·(φ̇1, φ̇2, φ̇6), the exact
// derivative of ssmOrientationFromLinks ([C19] eqs. 18–21 for n = 1 and PaperEquations).
Eigen::Matrix3d ssmLinkJacobian(const SsmLinkAngles& links, const ScissorsDesign& design,
                                SsmLinkModel model = SsmLinkModel::SphericalLoop);

// |det J(φ)| = n·sin²α·|sin φ2|·|sin(n·θr)| / sin θr of the SphericalLoop model; for n = 1
// this is |sin φ2·sin²α| ([C19] eq. 22), which eq. 1 (PaperEquations) also gives.
double ssmManipulabilityLinks(double phi2Rad, const ScissorsDesign& design);

// The pitch limits of a built SSM ([C19] eqs. 23–24).
struct SsmLimits {
  double theta2StretchedRad = 0.0;  // 2αn: the ideal mechanism's full stretch (singular)
  double theta2PrimeRad = 0.0;      // θ2′ with cos θ2′ = cos α / cos β
  double theta2MaxRad = 0.0;        // 2n·θ2′: the bearings collide when stretched
  double theta2MinRad = 0.0;        // 2n·β: the bearings collide when folded
  double phi2AtMaxRad = 0.0;        // φ2 at θ2max
  double phi2AtMinRad = 0.0;        // φ2 at θ2min
};

// Limits of a validated design. Errors: InvalidParameters (validateScissorsDesign).
Result<SsmLimits> computeSsmLimits(const ScissorsDesign& design);

// A configuration where the manipulability vanishes.
struct SsmSingularity {
  std::string name;               // "folded", "stretched", "gimbal_lock"
  double theta2Rad = 0.0;         // pitch there
  std::optional<double> phi2Rad;  // scissors angle there, when the mechanism can reach it
  bool withinLimits = false;      // inside [θ2min, θ2max]
  double marginRad = 0.0;         // distance from the nearest pitch limit
  std::string description;        // what it means for the shoulder
};

// The singular configurations of [C19] §2.2.3: folded (θ2 = 0, φ2 = π), stretched (φ2 = 0,
// θ2 = 2αn) and, in ZXZ angles, θ2 = π (reached only if 2αn ≥ π, which validation refuses).
std::vector<SsmSingularity> ssmSingularities(const SsmLimits& limits);

// One curved link of the SSM, for the part generator: an arc of the sphere with revolute
// joints at the given arc positions.
struct SsmLink {
  std::string name;                 // "end_AB", "crossing_1_upper", …
  double arcRad = 0.0;              // α for end links, 2α for crossing links
  std::vector<double> jointsAtRad;  // joint positions along the arc from its start
  int layer = 0;                    // radial layer (0 inner, 1 outer): links sharing a joint differ
};

// The links of n rhombi: 4 end links of arc α and 2(n − 1) crossing links of arc 2α pivoted at
// their middle ([C19] §2.2, Fig. 5), assigned to two alternating layers. Errors:
// InvalidParameters (validateScissorsDesign).
Result<std::vector<SsmLink>> ssmLinkLayout(const ScissorsDesign& design);

// One sample of the pitch travel.
struct SsmRangeSample {
  double theta2Rad = 0.0;
  double phi2Rad = 0.0;
  double manipulabilityZxz = 0.0;    // |sin θ2|
  double manipulabilityLinks = 0.0;  // ssmManipulabilityLinks(φ2)
};

struct SsmAnalysisOptions {
  int samples = 11;  // evenly spaced pitches over [θ2min, θ2max], ends included (≥ 2)
};

// Everything `exofit ssm` reports about a design, and what a part generator needs: the pitch
// limits, the shoulder rotations they allow about the neutral 90° pitch, manipulability over
// the travel, the singular configurations and the link layout.
struct SsmAnalysis {
  ScissorsDesign design;
  SsmLimits limits;
  double externalRotationRad = 0.0;  // 90° − θ2min: rotation available below the neutral pitch
  double internalRotationRad = 0.0;  // θ2max − 90°: rotation available above it
  std::vector<SsmRangeSample> samples;
  SsmRangeSample leastManipulable;  // the sample with the smallest link-angle manipulability
  std::vector<SsmSingularity> singularities;
  std::vector<SsmLink> links;
};

// Analyses a design. Errors: InvalidParameters (validateScissorsDesign).
Result<SsmAnalysis> computeSsmAnalysis(const ScissorsDesign& design,
                                       const SsmAnalysisOptions& options = {});

}  // namespace exofit::kinematics
