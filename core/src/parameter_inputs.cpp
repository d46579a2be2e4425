// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/parameter_inputs.h"

#include <fmt/format.h>

namespace exofit {

Result<ParameterInputs> parameterInputsFromTruth(const SubjectTruth& truth) {
  const std::string who = truth.subjectId.empty() ? "truth" : "truth of " + truth.subjectId;
  if (!truth.axes)
    return fail(ErrorCode::MissingData,
                fmt::format("{} has no axes A1–A5; the parameters need them", who));
  const auto plate = truth.pointsMm.find("back_plate");
  if (plate == truth.pointsMm.end())
    return fail(ErrorCode::MissingData,
                fmt::format("{} has no points_mm.back_plate (where A1 leaves the back); the "
                            "kinematic base frame sits there",
                            who));
  double t = 0.0;
  if (truth.dimensions && truth.dimensions->tMm > 0.0) {
    t = truth.dimensions->tMm;
  } else if (const auto it = truth.parameters.find("upper_arm_half_thickness_mm");
             it != truth.parameters.end()) {
    t = it->second;
  } else {
    return fail(ErrorCode::MissingData,
                fmt::format("{} gives no upper-arm half-thickness t (dimensions_mm.t or "
                            "parameters.upper_arm_half_thickness_mm)",
                            who));
  }
  ParameterInputs in;
  in.subjectId = truth.subjectId;
  in.inputKind = "truth";
  if (const auto it = truth.provenance.find("scan_sha256"); it != truth.provenance.end())
    in.sourceScanSha256 = it->second;
  in.side = truth.side;
  in.bodyFromSource = truth.bodyFromMesh;
  in.joints = truth.joints;
  in.axes = *truth.axes;
  in.backPlateMm = plate->second;
  in.upperArmHalfThicknessMm = t;
  for (const auto& [id, p] : truth.landmarksMm)
    in.landmarks[id] = Landmark{.positionMm = p,
                                .source = LandmarkSource::Truth,
                                .confidence = 1.0,
                                .measure = "ground truth"};
  return in;
}

Result<ParameterInputs> parameterInputsFromLandmarks(const LandmarkResult& result,
                                                     const std::string& scanSha256,
                                                     double ringFraction) {
  if (!(ringFraction > 0.0 && ringFraction < 1.0))
    return fail(ErrorCode::InvalidParameters,
                fmt::format("the A3 ring position {} is not inside the upper arm (0 < b1/d3 < 1)",
                            ringFraction));
  if (!result.parameterMeasures)
    return fail(ErrorCode::MissingData,
                "the landmarks carry no parameter measures (back plate, upper-arm half-thickness "
                "t): the file predates them; re-run exofit landmarks on the scan");
  const ParameterMeasures& m = *result.parameterMeasures;
  ParameterInputs in;
  in.inputKind = "landmarks";
  in.sourceScanSha256 = scanSha256;
  in.side = result.frame.side;
  in.bodyFromSource = result.frame.bodyFromScan;
  in.joints = result.joints;
  in.axes = result.axes;
  in.backPlateMm = m.backPlateMm;
  in.upperArmHalfThicknessMm = halfThicknessAt(m, ringFraction);
  in.landmarks = result.landmarks;
  for (const auto& [id, l] : result.landmarks)
    if (l.confidence < result.options.minConfidence)
      in.qualityFlags.push_back(QualityFlag{
          .code = fmt::format("landmark_low_confidence_{}", landmarkName(id)),
          .severity = FlagSeverity::Warning,
          .message = fmt::format("{} was found with confidence {:.2f} ({}); check it in the "
                                 "debug pictures or override it",
                                 landmarkName(id), l.confidence, l.measure)});
  if (result.frame.confidence < result.options.minConfidence)
    in.qualityFlags.push_back(
        QualityFlag{.code = "body_frame_low_confidence",
                    .severity = FlagSeverity::Warning,
                    .message = fmt::format("the body frame was found with confidence {:.2f}",
                                           result.frame.confidence)});
  return in;
}

}  // namespace exofit
