// SPDX-License-Identifier: GPL-3.0-or-later
// The scissors shoulder mechanism ([C19] §2.2) as parts: n rhombi of curved links whose joint
// axes all pass through one centre, each link a great-circle arc band on a spherical layer,
// bearing housings of angular radius β (the intrusive angle) on the joint axes. Geometry of the
// joints for any pose, the layer and housing layout that makes the first contacts fall where
// [C19] eq. 24 and θ2min = 2nβ say, the exact (angular) interference check and the link solids.
// Angles in radians, lengths in mm, all in the mechanism frame (origin = the centre, z = the
// base joint axis A) unless named otherwise.
#pragma once

#include <Eigen/Geometry>
#include <numbers>
#include <string>
#include <vector>

#include "exofit/cadgen/bearing_catalogue.h"
#include "exofit/cadgen/sdf_primitives.h"
#include "exofit/core/error.h"
#include "exofit/core/part_report.h"

namespace exofit::cadgen {

struct ScissorsDesign {
  int rhombi = 2;  // n
  double alphaRad =
      35.0 * std::numbers::pi / 180;  // link curvature α: arc of a rhombus side (short links)
  double betaRad =
      8.0 * std::numbers::pi / 180;  // intrusive angle β: angular radius of a bearing housing
  double innerRadiusMm = 60.0;       // inner radius of the innermost layer (layer 0)
  double layerThicknessMm = 5.0;     // radial thickness of each of the four layers
  double layerGapMm = 0.5;           // radial running gap between neighbouring layers
  double bandHalfWidthRad = 0.0;     // half-width of a link band; 0: 0.5 β (see docs)
  double pinEndRad = 0.0;            // angular radius of a link end around a pin; 0: = band
  std::string bearing = "auto";      // catalogue name, or "auto": largest that fits
  double minWallMm = 2.0;            // wall the bearing choice keeps around bores
  BoreAllowances bores = {};
};

// A configuration: ZXZ Euler angles of the end joint in the mechanism frame ([C19] eq. 6).
struct ScissorsPose {
  double theta1Rad = 0.0;
  double theta2Rad =
      0.5 * std::numbers::pi;  // pitch: the angle between the base and the end joint axes
  double theta3Rad = 0.0;
};

// Joints: the spine P0 (= base A) … Pn (= end effector), the side joints B1…Bn and D1…Dn.
struct ScissorsJoint {
  std::string name = {};  // "P0", "B1", "D2", …
};

// A part of the mechanism: a link (or a mount) on one layer through two or three joints.
struct ScissorsLink {
  std::string name = {};         // "ssm_link_P0_B1", …, "ssm_base_mount", "ssm_end_mount"
  int layer = 1;                 // 0 end mount, 1 and 2 links, 3 base mount
  std::vector<int> joints = {};  // joint indices along the arc, first to last
  std::vector<bool> housing;     // per joint: carries the bearing housing (else a pin end)
  bool mount = false;            // a mount: base (fixed) or end (moves with the end effector)
};

// The resolved design: derived angles, radii and the bearing.
struct ScissorsLayout {
  ScissorsDesign design = {};
  Bearing bearing = {};
  double bandHalfWidthRad = 0.0;
  double pinEndRad = 0.0;
  std::vector<ScissorsJoint> joints = {};
  std::vector<ScissorsLink> links = {};  // links first, then the two mounts
  double layerInnerRadiusMm(int layer) const;
};

// Checks the design ([C19] eq. 23: 2αn < 180°; β < α/2 so housings on one link do not meet;
// radii and thicknesses positive; a bearing fits) and resolves it.
// Errors: InvalidParameters naming the violated condition.
Result<ScissorsLayout> layoutScissors(const ScissorsDesign& design);

// θ2 limits from [C19] §2.2.4: θ2min = 2nβ, θ2max = 2n·θ2′ with cos θ2′ = cos α / cos β.
double theta2MinFormulaRad(const ScissorsDesign& design);
double theta2MaxFormulaRad(const ScissorsDesign& design);

// Unit direction of every joint axis for `pose`, indexed as layout.joints.
std::vector<Eigen::Vector3d> jointDirections(const ScissorsLayout& layout,
                                             const ScissorsPose& pose);

// Rotation that carries link `linkIndex` from pose `from` to pose `to` (about the centre).
Eigen::Matrix3d linkMotion(const ScissorsLayout& layout, int linkIndex, const ScissorsPose& from,
                           const ScissorsPose& to);

// Smallest angular clearance between any two parts on the same layer at `pose` (negative when
// they overlap), and which parts and features are the closest.
struct ScissorsClearance {
  double clearanceRad = 0.0;
  std::string pair;  // "ssm_link_P0_B1 housing P0 / ssm_link_D1_B2 housing P1"
};
ScissorsClearance angularClearance(const ScissorsLayout& layout, const ScissorsPose& pose);

// Angular distance from the unit direction `u` to the nearest material of any part at `pose`
// (≤ 0 when `u` points into a part), radians.
double angularDistanceToParts(const ScissorsLayout& layout, const ScissorsPose& pose,
                              const Eigen::Vector3d& u);

// First contacts across θ2 from `pose.theta2Rad` down (folding) and up (stretching), by the
// angular model, to `toleranceRad`. Fills the report's contact fields and formulas.
ScissorsReport analyticContacts(const ScissorsLayout& layout, const ScissorsPose& pose,
                                double toleranceRad = 1e-6);

// Signed distance of link `linkIndex` at `pose` (mechanism frame), with its bores.
DistanceFunction linkDistance(const ScissorsLayout& layout, int linkIndex,
                              const ScissorsPose& pose);

// Bounding box of link `linkIndex` at `pose`, mm.
Eigen::AlignedBox3d linkBounds(const ScissorsLayout& layout, int linkIndex,
                               const ScissorsPose& pose);

// The bores of link `linkIndex` at `pose` (axes in the mechanism frame).
std::vector<BoreRecord> linkBores(const ScissorsLayout& layout, int linkIndex,
                                  const ScissorsPose& pose);

}  // namespace exofit::cadgen
