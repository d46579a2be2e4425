// SPDX-License-Identifier: GPL-3.0-or-later
// Internal: body frame detection and segmentation of a scan (spec §1). Eigen only.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "exofit/core/anatomy.h"
#include "exofit/core/error.h"
#include "exofit/core/landmark_result.h"
#include "surface_sample.h"

namespace exofit::landmarks::detail {

// Body part of a surface sample.
enum class Part : std::uint8_t { Trunk, Arm, OtherLimb };

// The centre line of one limb from its root at the trunk to its tip, and its two straight parts.
struct ArmSkeleton {
  std::vector<int> samples;                 // sample indices of the limb
  std::vector<Eigen::Vector3d> centreline;  // ring centroids, root → tip, every ~10 mm
  std::vector<double> centrelineArc;        // geodesic distance of each ring from the root, mm
  Eigen::Vector3d root = Eigen::Vector3d::Zero();        // centroid of the junction with the trunk
  Eigen::Vector3d upperDir = Eigen::Vector3d::Zero();    // humerus, root → elbow (unit)
  Eigen::Vector3d upperPoint = Eigen::Vector3d::Zero();  // a point on the humerus line
  Eigen::Vector3d foreDir = Eigen::Vector3d::Zero();     // forearm, elbow → hand (unit)
  Eigen::Vector3d forePoint = Eigen::Vector3d::Zero();   // a point on the forearm line
  Eigen::Vector3d elbow = Eigen::Vector3d::Zero();       // where the two lines come closest
  double upperLengthMm = 0.0;                            // root → elbow along the centre line
  double lengthMm = 0.0;                                 // root → tip along the centre line
  double flexionRad = 0.0;                               // angle between the two parts
  double areaMm2 = 0.0;
};

// Everything frame detection found, in the frame of the scan it was given (mm).
struct BodyAnalysis {
  SurfaceSample sample;
  std::vector<Part> part;  // per sample
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d anterior = Eigen::Vector3d::UnitY();
  Eigen::Vector3d right = Eigen::Vector3d::UnitX();
  Eigen::Vector3d originMm = Eigen::Vector3d::Zero();  // on the mid-sagittal plane
  Side side = Side::Right;
  double confidence = 0.0;
  double postureScore = 0.0;       // how well the scanned arm fits the scan posture, 0–1
  std::vector<std::string> notes;  // what each confidence factor was
  ArmSkeleton arm;                 // the scanned arm
  double symmetryResidualMm = 0.0;
  double trunkTopMm = 0.0;     // highest trunk level along `up`, relative to originMm
  double trunkBottomMm = 0.0;  // lowest trunk level along `up`
  bool hasNeck = false;
};

// Finds the body frame, the scanned arm and the part of every sample. `given` (optional) fixes
// the frame instead. Errors: NotABody, LandmarkNotFound (no arm in the scan posture),
// SideMismatch (the forced side is not the posed arm).
Result<BodyAnalysis> analyseBody(const Mesh& scanMm, const LandmarkOptions& options);

// `body` as bytes to keep between runs, but its surface sample, which is made again from the scan
// (sampleSurface, milliseconds) and checked against a checksum of the one it had.
std::string encodeBodyAnalysis(const BodyAnalysis& body);

// The analysis in `bytes` for `scanMm` sampled as `options` says; nullopt when the bytes are not
// an encoding of this format, or the scan's sample is not the one the analysis was made on.
std::optional<BodyAnalysis> decodeBodyAnalysis(std::string_view bytes, const Mesh& scanMm,
                                               const LandmarkOptions& options);

}  // namespace exofit::landmarks::detail
