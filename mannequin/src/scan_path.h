// SPDX-License-Identifier: GPL-3.0-or-later
// The scanner's path: helical sweeps of viewpoints around the standing subject, each camera set
// back from the surface it looks at by the working distance, as an operator holds it.
#pragma once

#include <vector>

#include "exofit/core/transform.h"
#include "exofit/mannequin/ray_caster.h"
#include "exofit/mannequin/scan_simulator.h"

namespace exofit::mannequin::detail {

// One viewpoint, in the input mesh's frame.
struct CameraPose {
  Eigen::Vector3d centreMm = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns: image right, image up, forward
};

// The body's extent in its own frame, which the path is laid out in.
struct BodyExtent {
  Eigen::Vector2d axisXy = Eigen::Vector2d::Zero();  // the vertical axis the path turns about
  double zLowMm = 0.0;                               // lowest body point, body frame
  double zHighMm = 0.0;                              // highest body point, body frame
  double maxRadiusMm = 0.0;                          // farthest vertex from that axis
};

// The extent of `bodyMm` in the body frame `bodyFromMesh` (axis through the area centroid).
BodyExtent measureBodyExtent(const Mesh& bodyMm, const Rigid3& bodyFromMesh);

// How many viewpoints planScanPath will give for `extent` and `options`.
long long plannedViewCount(const BodyExtent& extent, const ScanSimulatorOptions& options);

// Every viewpoint of the path, sweep after sweep (options.sweepPitchesDeg), each at
// options.standoffMm from the first surface on its line of sight (the caster answers that).
std::vector<CameraPose> planScanPath(const BodyExtent& extent, const Rigid3& bodyFromMesh,
                                     const RayCaster& caster, const ScanSimulatorOptions& options);

// The rings of views round the scanned forearm (options.armRingStepMm > 0): round the segment
// elbow → wrist (+ options.armHandReachMm), aimed square at it, each at options.standoffMm
// from the first surface a ray from 250 mm off the segment meets on the way in. A view is left
// out where that surface is not the arm's (more than 100 mm off the axis) or where something
// stands between the camera and it (the torso, beside the elbow). Empty when armRingStepMm is 0.
// (Rings round the upper arm too were tried: they look into the armpit, whose fused surface
// then webs the arm to the trunk, and the GH centre's p95 error grew from 22 to 38 mm.)
std::vector<CameraPose> planArmPath(const JointCentres& jointsMm, const RayCaster& caster,
                                    const ScanSimulatorOptions& options);

// How many views planArmPath gives at most.
long long plannedArmViewCount(const JointCentres& jointsMm, const ScanSimulatorOptions& options);

}  // namespace exofit::mannequin::detail
