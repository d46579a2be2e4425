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

}  // namespace exofit
