// SPDX-License-Identifier: GPL-3.0-or-later
// What the per-user parameter derivation needs from a subject (spec §3.1), whatever found it:
// a ground-truth file or detected landmarks (issue 4). Each source gets one converter function
// producing this struct.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "exofit/core/anatomy.h"
#include "exofit/core/error.h"
#include "exofit/core/landmark_result.h"
#include "exofit/core/quality_flag.h"
#include "exofit/core/subject_truth.h"

namespace exofit {

struct ParameterInputs {
  std::string subjectId;
  std::string sourceScanSha256;  // 64 hex digits of the scan the landmarks came from, or empty
  std::string inputKind;         // "truth" or "landmarks"
  Side side = Side::Right;
  Rigid3 bodyFromSource = Rigid3::Identity();  // source frame (mm) → body frame
  JointCentres joints;                         // SC (P1), GH (P4′), elbow (P11), wrist (P8)
  AxisSet axes;                                // A1–A5, source frame
  Eigen::Vector3d backPlateMm = Eigen::Vector3d::Zero();  // where A1 leaves the back, source
  double upperArmHalfThicknessMm = 0.0;                   // t, measured at the A3 ring
  std::map<LandmarkId, Landmark> landmarks;  // source frame; recorded, not used for geometry
  std::vector<QualityFlag> qualityFlags;     // carried into params.json
};

// The inputs a ground-truth file provides: joints, axes, points_mm["back_plate"], t from
// dimensions (or parameters["upper_arm_half_thickness_mm"]), scan SHA-256 from
// provenance["scan_sha256"] when present. Errors: MissingData naming what the truth lacks
// (axes, back plate point, t).
Result<ParameterInputs> parameterInputsFromTruth(const SubjectTruth& truth);

// The inputs detected landmarks provide (exofit landmarks): joints, axes, the body frame, the
// back plate and t from `result.parameterMeasures` (t interpolated at `ringFraction` of GH →
// elbow, the device's b1 / d3), every landmark with its confidence, and one quality flag per
// detection warning. `scanSha256` is the scan the landmarks were found on (may be empty).
// Errors: MissingData when the result has no parameter measures (a file written before they
// existed: re-run exofit landmarks), InvalidParameters for a ring fraction outside (0, 1).
Result<ParameterInputs> parameterInputsFromLandmarks(const LandmarkResult& result,
                                                     const std::string& scanSha256,
                                                     double ringFraction = 0.5);

}  // namespace exofit
