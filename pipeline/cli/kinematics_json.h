// SPDX-License-Identifier: GPL-3.0-or-later
// JSON forms of kinematics results, shared by the params, fk and ssm commands. Lengths mm,
// angles degrees.
#pragma once

#include <nlohmann/json.hpp>

#include "exofit/core/subject_parameters.h"
#include "exofit/kinematics/scissors_mechanism.h"

namespace exofit::cli {

// [x, y, z].
nlohmann::json vec3Json(const Eigen::Vector3d& v);

// {"sc": v0, "abduction": v1, …} of five angles, degrees.
nlohmann::json jointAnglesJson(const JointAngles& anglesRad);

// {"sc": {"min", "max"}, …}, degrees.
nlohmann::json jointRangesJson(const JointRanges& ranges);

// [{"code", "severity", "message"}, …].
nlohmann::json qualityFlagsJson(const std::vector<QualityFlag>& flags);

// subject_id, side, dimensions_mm, chain_mm, ring_inner_radius_mm, rest_angles_deg,
// joint_ranges_deg, no_clavicle_angle_deg, quality_flags.
nlohmann::json parametersSummaryJson(const SubjectParameters& parameters);

// design, theta2 limits, rotations about the neutral 90°, manipulability samples,
// singularities and the link layout (arcs in degrees and mm on the sphere).
nlohmann::json ssmAnalysisJson(const kinematics::SsmAnalysis& analysis);

}  // namespace exofit::cli
