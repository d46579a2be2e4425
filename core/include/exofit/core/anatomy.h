// SPDX-License-Identifier: GPL-3.0-or-later
// Anatomical data that travels between stages: sides, the body frame, landmarks P1–P11,
// axes A1–A5 and joint centres (spec §1–2). Positions in mm, directions unit length.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "exofit/core/transform.h"

namespace exofit {

// The scanned arm.
enum class Side { Left, Right };

std::string_view sideName(Side side);                  // "left" / "right"
std::optional<Side> parseSide(std::string_view text);  // "left" / "right", case-insensitive

// +1 for the right arm, −1 for the left: the sign that turns the body frame's +x (subject's
// right) into "lateral toward the scanned arm".
inline double lateralSign(Side side) { return side == Side::Right ? 1.0 : -1.0; }

// The body frame (spec §1) is right-handed: +x toward the subject's right, +y anterior (the
// normal of the coronal plane, pointing forward), +z superior. The kinematic base frame of
// spec §3 (x lateral toward the scanned arm) is this frame for a right arm and its mirror
// image x → −x for a left arm.
struct BodyFrame {
  Rigid3 bodyFromScan = Rigid3::Identity();  // scan coordinates in mm → body frame, mm
  Side side = Side::Right;                   // the scanned arm
  double confidence = 0.0;                   // 0–1: how sure the frame detection is
};

// The method's points (spec §2). P4Prime is the glenohumeral centre P4′.
enum class LandmarkId { P1, P2, P3, P4, P4Prime, P5, P6, P7, P8, P9, P10, P11 };
inline constexpr std::array kAllLandmarks{LandmarkId::P1, LandmarkId::P2,      LandmarkId::P3,
                                          LandmarkId::P4, LandmarkId::P4Prime, LandmarkId::P5,
                                          LandmarkId::P6, LandmarkId::P7,      LandmarkId::P8,
                                          LandmarkId::P9, LandmarkId::P10,     LandmarkId::P11};

std::string_view landmarkName(LandmarkId id);                    // "P1" … "P11", "P4prime"
std::optional<LandmarkId> parseLandmark(std::string_view name);  // inverse of landmarkName

// Where a landmark's position came from.
enum class LandmarkSource { Detected, Override, Truth };
std::string_view landmarkSourceName(LandmarkSource source);  // "detected" / "override" / "truth"

// One located landmark.
struct Landmark {
  Eigen::Vector3d positionMm = Eigen::Vector3d::Zero();
  LandmarkSource source = LandmarkSource::Detected;
  double confidence = 1.0;  // 0–1; 1 for overrides and truth
  std::string measure;      // what the confidence rests on, e.g. "bulge symmetry residual 1.4 mm"
};

using LandmarkSet = std::map<LandmarkId, Landmark>;

// A joint axis: a line through pointMm along the unit vector direction.
struct Axis {
  Eigen::Vector3d pointMm = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();
};

// The five mechanical joint axes (spec §2): A1 SC, A2 abduction, A3 humeral rotation,
// A4 flexion, A5 elbow.
struct AxisSet {
  Axis a1, a2, a3, a4, a5;
};

// Joint centres: sternoclavicular, glenohumeral (P4′), elbow (on A5) and wrist (P8).
struct JointCentres {
  Eigen::Vector3d scMm = Eigen::Vector3d::Zero();
  Eigen::Vector3d ghMm = Eigen::Vector3d::Zero();
  Eigen::Vector3d elbowMm = Eigen::Vector3d::Zero();
  Eigen::Vector3d wristMm = Eigen::Vector3d::Zero();
};

// The subject's dimensional quantities ([PM18] Table 3 and §2), mm.
struct SubjectDimensions {
  double d1Mm = 0.0;  // SC → GH distance in the coronal plane (= c1)
  double d2Mm = 0.0;  // back plate → GH, antero-posterior (= h2 − c2 + y1)
  double d3Mm = 0.0;  // GH → elbow joint (= b1 + b2)
  double d4Mm = 0.0;  // elbow joint → wrist point (= m)
  double tMm = 0.0;   // upper-arm half-thickness at the A3 ring
};

// Shortest distance from `pointMm` to the line `axis`, mm.
double distanceToAxis(const Axis& axis, const Eigen::Vector3d& pointMm);

// Angle between two axis directions, radians in [0, π/2] (lines, so the sign is ignored).
double angleBetweenLines(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace exofit
