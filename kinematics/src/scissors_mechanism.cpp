// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/kinematics/scissors_mechanism.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "message_text.h"

namespace exofit::kinematics {

using detail::num;

namespace {

// Below this sin θ2 the ZXZ angles θ1 and θ3 are not separable.
constexpr double kSingularSine = 1e-9;

Eigen::Matrix3d rz(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
Eigen::Matrix3d rx(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

// The angle between the first side link and the reference link at the base vertex, and its
// derivative by φ2: φ2 (and 1) as printed in [C19] eq. 1, or the spherical 2ψ.
double baseVertexAngle(double phi2Rad, double alphaRad, SsmLinkModel model) {
  return model == SsmLinkModel::PaperEquations ? phi2Rad
                                               : 2.0 * ssmHalfBaseAngle(phi2Rad, alphaRad);
}

double baseVertexAngleRate(double phi2Rad, double alphaRad, SsmLinkModel model) {
  if (model == SsmLinkModel::PaperEquations) return 1.0;
  // d/dφ2 of 2·atan(tan(φ2/2)/cos α) = cos α / (cos²α·cos²(φ2/2) + sin²(φ2/2)).
  const double ca = std::cos(alphaRad), ch = std::cos(phi2Rad / 2.0), sh = std::sin(phi2Rad / 2.0);
  return ca / (ca * ca * ch * ch + sh * sh);
}

// Offset between the diagonal and the reference link at the base vertex (θ1 − φ1).
double diagonalOffset(double phi2Rad, double alphaRad, SsmLinkModel model) {
  return model == SsmLinkModel::PaperEquations ? phi2Rad / 2.0
                                               : ssmHalfBaseAngle(phi2Rad, alphaRad);
}

}  // namespace

Eigen::Matrix3d ssmOrientationEq1(const SsmLinkAngles& l, double alphaRad) {
  // [C19] eq. 1.
  return rz(l.phi1Rad) * rz(l.phi2Rad) * rx(alphaRad) * rz(-l.phi2Rad) * rx(alphaRad) *
         rz(l.phi6Rad);
}

double ssmRhombusPitch(double phi2Rad, double alphaRad) {
  // [C19] eq. 4 in half angles: 1 − cos θr = sin²α·(1 + cos φ2), so
  // sin(θr/2) = sin α·|cos(φ2/2)|, which keeps full precision near the fold (θr → 0).
  const double s = std::sin(alphaRad) * std::abs(std::cos(phi2Rad / 2.0));
  return 2.0 * std::asin(std::clamp(s, 0.0, 1.0));
}

double ssmHalfBaseAngle(double phi2Rad, double alphaRad) {
  // The diagonals of a spherical rhombus meet at right angles. In the right triangle (base
  // vertex A, side vertex B, centre O) the hypotenuse is α, the angle at B is (π − φ2)/2 and
  // Napier's rule cos α = cot ψ · cot((π − φ2)/2) gives tan ψ = tan(φ2/2) / cos α.
  return std::atan2(std::sin(phi2Rad / 2.0), std::cos(alphaRad) * std::cos(phi2Rad / 2.0));
}

SsmZxzAngles ssmZxzFromLinks(const SsmLinkAngles& l, const ScissorsDesign& design,
                             SsmLinkModel model) {
  const double offset = diagonalOffset(l.phi2Rad, design.alphaRad, model);
  // [C19] eqs. 3–5; n congruent rhombi add their pitches along one great circle.
  return {l.phi1Rad + offset, design.rhombi * ssmRhombusPitch(l.phi2Rad, design.alphaRad),
          l.phi6Rad - offset};
}

Result<SsmLinkAngles> ssmLinksFromZxz(const SsmZxzAngles& zxz, const ScissorsDesign& design,
                                      SsmLinkModel model) {
  const double stretched = 2.0 * design.alphaRad * design.rhombi;
  if (!(zxz.theta2Rad >= 0.0 && zxz.theta2Rad <= stretched + 1e-12))
    return fail(ErrorCode::InvalidArgument,
                "SSM: theta2 = " + num(degrees(zxz.theta2Rad)) +
                    "° is outside the scissors' travel [0, 2·alpha·n = " + num(degrees(stretched)) +
                    "°]");
  const double pitch = std::min(zxz.theta2Rad, stretched) / design.rhombi;
  // [C19] eq. 4 solved for φ2: cos(φ2/2) = sin(θr/2) / sin α.
  const double phi2 =
      2.0 * std::acos(std::clamp(std::sin(pitch / 2.0) / std::sin(design.alphaRad), -1.0, 1.0));
  const double offset = diagonalOffset(phi2, design.alphaRad, model);
  return SsmLinkAngles{zxz.theta1Rad - offset, phi2, zxz.theta3Rad + offset};
}

Eigen::Matrix3d ssmOrientationFromZxz(const SsmZxzAngles& zxz) {
  return rz(zxz.theta1Rad) * rx(zxz.theta2Rad) * rz(zxz.theta3Rad);  // [C19] eq. 6
}

Eigen::Matrix3d ssmOrientationFromLinks(const SsmLinkAngles& l, const ScissorsDesign& design,
                                        SsmLinkModel model) {
  const double a = baseVertexAngle(l.phi2Rad, design.alphaRad, model);
  const Eigen::Matrix3d step = rz(a) * rx(design.alphaRad) * rz(-l.phi2Rad) * rx(design.alphaRad);
  Eigen::Matrix3d r = rz(l.phi1Rad);
  for (int k = 0; k < design.rhombi; ++k) r = r * step;
  return r * rz(l.phi6Rad);
}

double ssmLoopClosureError(const SsmLinkAngles& l, double alphaRad, SsmLinkModel model) {
  const double a = baseVertexAngle(l.phi2Rad, alphaRad, model);
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d upper =
      rz(l.phi1Rad) * rz(a) * rx(alphaRad) * rz(-l.phi2Rad) * rx(alphaRad) * ez;  // A→B→C
  const Eigen::Vector3d lower =
      rz(l.phi1Rad) * rx(alphaRad) * rz(l.phi2Rad) * rx(alphaRad) * ez;  // A→D→C
  return std::atan2(upper.cross(lower).norm(), upper.dot(lower));
}

SsmIkSolution ssmInverseKinematics(const Eigen::Matrix3d& r) {
  // [C19] eq. 7 as atan2, which keeps full precision near θ2 = 0 and π.
  const double sinTheta2 = std::hypot(r(0, 2), r(1, 2));
  const double theta2 = std::atan2(sinTheta2, r(2, 2));
  if (sinTheta2 < kSingularSine) {
    // R = Rz(θ1 ± θ3)·Rx(θ2): only the sum (θ2 = 0) or difference (θ2 = π) is defined.
    return {{std::atan2(r(1, 0), r(0, 0)), theta2, 0.0}, true};
  }
  // [C19] eqs. 8–9 (the positive factor 1/sin θ2 does not change atan2).
  return {{std::atan2(r(0, 2), -r(1, 2)), theta2, std::atan2(r(2, 0), r(2, 1))}, false};
}

Eigen::Matrix3d ssmZxzJacobian(const SsmZxzAngles& zxz) {
  const double s1 = std::sin(zxz.theta1Rad), c1 = std::cos(zxz.theta1Rad);
  const double s2 = std::sin(zxz.theta2Rad), c2 = std::cos(zxz.theta2Rad);
  Eigen::Matrix3d j;
  j << 0.0, c1, s1 * s2,  //
      0.0, s1, -c1 * s2,  //
      1.0, 0.0, c2;       // [C19] eq. 16
  return j;
}

double ssmManipulabilityZxz(double theta2Rad) { return std::abs(std::sin(theta2Rad)); }  // eq. 17

Eigen::Matrix3d ssmLinkJacobian(const SsmLinkAngles& l, const ScissorsDesign& design,
                                SsmLinkModel model) {
  // R = Rz(φ1)·[Rz(a)·Rx(α)·Rz(−φ2)·Rx(α)]ⁿ·Rz(φ6) is a product of rotations about local z
  // and x. A factor rotating about local axis k by angle q contributes (factors after it)ᵀ·k·q̇
  // to the end-effector-frame angular velocity ([C19] eqs. 18–21 are the n = 1 case).
  const double alpha = design.alphaRad;
  const double a = baseVertexAngle(l.phi2Rad, alpha, model);
  const double aRate = baseVertexAngleRate(l.phi2Rad, alpha, model);
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d tail = rx(alpha) * rz(-l.phi2Rad) * rx(alpha);  // after Rz(a) in a step
  const Eigen::Matrix3d step = rz(a) * tail;
  Eigen::Matrix3d after = rz(l.phi6Rad);  // product of the factors to the right
  Eigen::Vector3d phi2Column = Eigen::Vector3d::Zero();
  for (int k = 0; k < design.rhombi; ++k) {
    // The step nearest the end first: Rz(−φ2) sits before the last Rx(α) of its step.
    const Eigen::Matrix3d afterMinusPhi2 = rx(alpha) * after;
    const Eigen::Matrix3d afterA = tail * after;
    phi2Column += -(afterMinusPhi2.transpose() * ez) + aRate * (afterA.transpose() * ez);
    after = step * after;
  }
  Eigen::Matrix3d j;
  j.col(0) = after.transpose() * ez;  // φ1: everything after Rz(φ1)
  j.col(1) = phi2Column;
  j.col(2) = ez;  // φ6: the last factor
  return j;
}

double ssmManipulabilityLinks(double phi2Rad, const ScissorsDesign& design) {
  const double sa = std::sin(design.alphaRad);
  const double pitch = ssmRhombusPitch(phi2Rad, design.alphaRad);
  const double n = design.rhombi;
  // |det ∂θ/∂φ| = n·|dθr/dφ2| = n·sin²α·|sin φ2| / sin θr, times |det J(θ)| = |sin(n·θr)|.
  // At the fold (θr → 0) sin φ2 / sin θr → 1 / sin α.
  const double ratio =
      std::sin(pitch) > 1e-12 ? std::abs(std::sin(phi2Rad)) / std::sin(pitch) : 1.0 / sa;
  return n * sa * sa * ratio * std::abs(std::sin(n * pitch));
}

Result<SsmLimits> computeSsmLimits(const ScissorsDesign& design) {
  if (auto s = validateScissorsDesign(design); !s) return std::unexpected(s.error());
  const double n = design.rhombi;
  SsmLimits lim;
  lim.theta2StretchedRad = 2.0 * design.alphaRad * n;                                    // eq. 23
  lim.theta2PrimeRad = std::acos(std::cos(design.alphaRad) / std::cos(design.betaRad));  // eq. 24
  lim.theta2MaxRad = 2.0 * n * lim.theta2PrimeRad;
  lim.theta2MinRad = 2.0 * n * design.betaRad;
  const auto phi2At = [&](double theta2) {
    return ssmLinksFromZxz({0.0, theta2, 0.0}, design)->phi2Rad;
  };
  lim.phi2AtMaxRad = phi2At(lim.theta2MaxRad);
  lim.phi2AtMinRad = phi2At(lim.theta2MinRad);
  return lim;
}

std::vector<SsmSingularity> ssmSingularities(const SsmLimits& lim) {
  std::vector<SsmSingularity> out;
  out.push_back({"folded", 0.0, kPi, lim.theta2MinRad <= 0.0, lim.theta2MinRad,
                 "scissors folded (theta2 = 0, phi2 = 180°): first and last axes align; [C19] "
                 "reads it as ~90° shoulder external rotation"});
  out.push_back({"stretched", lim.theta2StretchedRad, 0.0,
                 lim.theta2MaxRad >= lim.theta2StretchedRad,
                 lim.theta2StretchedRad - lim.theta2MaxRad,
                 "scissors fully stretched (phi2 = 0, theta2 = 2·alpha·n): the end of the travel, "
                 "where d theta2 / d phi2 = 0"});
  const bool reachable = lim.theta2StretchedRad >= kPi;
  out.push_back({"gimbal_lock", kPi, std::nullopt, reachable && lim.theta2MaxRad >= kPi,
                 kPi - lim.theta2MaxRad,
                 reachable ? "theta2 = 180°: ZXZ axes 1 and 3 align"
                           : "theta2 = 180°: ZXZ axes 1 and 3 align; out of reach because "
                             "2·alpha·n < 180° ([C19] eq. 23)"});
  return out;
}

Result<std::vector<SsmLink>> ssmLinkLayout(const ScissorsDesign& design) {
  if (auto s = validateScissorsDesign(design); !s) return std::unexpected(s.error());
  const double a = design.alphaRad;
  const int n = design.rhombi;
  std::vector<SsmLink> links;
  // Two chains of links leave the base vertex, one on each side of the diagonal; each
  // alternates sides at every crossing, and links meeting at a joint sit in different layers.
  for (int chain = 0; chain < 2; ++chain) {
    const std::string side = chain == 0 ? "a" : "b";
    links.push_back({"end_base_" + side, a, {0.0, a}, chain});
    for (int k = 1; k < n; ++k)
      links.push_back({"crossing_" + std::to_string(k) + "_" + side,
                       2.0 * a,
                       {0.0, a, 2.0 * a},
                       (k + chain) % 2});
    links.push_back({"end_tip_" + side, a, {0.0, a}, (n + chain) % 2});
  }
  return links;
}

Result<SsmAnalysis> computeSsmAnalysis(const ScissorsDesign& design,
                                       const SsmAnalysisOptions& options) {
  auto limits = computeSsmLimits(design);
  if (!limits) return std::unexpected(limits.error());
  auto links = ssmLinkLayout(design);
  if (!links) return std::unexpected(links.error());
  SsmAnalysis a;
  a.design = design;
  a.limits = *limits;
  a.links = *links;
  const double neutral = kPi / 2.0;  // [C19] §3.1: rotations are quoted about θ2 = 90°
  a.externalRotationRad = neutral - limits->theta2MinRad;
  a.internalRotationRad = limits->theta2MaxRad - neutral;
  const int n = std::max(2, options.samples);
  for (int i = 0; i < n; ++i) {
    const double theta2 =
        limits->theta2MinRad + (limits->theta2MaxRad - limits->theta2MinRad) * i / (n - 1);
    const double phi2 = ssmLinksFromZxz({0.0, theta2, 0.0}, design)->phi2Rad;
    a.samples.push_back(
        {theta2, phi2, ssmManipulabilityZxz(theta2), ssmManipulabilityLinks(phi2, design)});
  }
  a.leastManipulable = *std::ranges::min_element(
      a.samples, {}, [](const SsmRangeSample& s) { return s.manipulabilityLinks; });
  a.singularities = ssmSingularities(*limits);
  return a;
}

}  // namespace exofit::kinematics
