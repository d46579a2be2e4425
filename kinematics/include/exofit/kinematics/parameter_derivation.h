// SPDX-License-Identifier: GPL-3.0-or-later
// Per-user parameters (spec §3.1, [PM18] Table 3): from the subject's joint centres, axes,
// back plate and arm thickness plus a device configuration, every Table 1 length, the
// kinematic base frame, the joint ranges and the rest angles of the scan pose.
#pragma once

#include "exofit/core/parameter_inputs.h"
#include "exofit/core/subject_parameters.h"
#include "exofit/kinematics/exoskeleton_model.h"

namespace exofit::kinematics {

// Tolerances of the geometric checks that become quality flags (the parameters are still
// derived; the flags travel to params.json).
struct ParameterCheckOptions {
  double axisAngleToleranceRad = radians(3.0);  // A1/A2 off the coronal normal, A3 off GH→elbow, …
  double pointOffAxisToleranceMm = 2.0;         // SC off A1, GH off A2/A3, elbow off A3/A5
  double straightElbowRad = radians(10.0);      // below: humeral rotation undetermined
};

// Derives SubjectParameters (body-frame landmarks and axes, d1–d4, t, Table 1, rest angles,
// absolute ranges, quality flags). `exofitVersion` and `inputFile` are left for the caller.
// Errors: InvalidParameters (the device configuration), NonFiniteValue (a non-finite input),
// NotABody when the geometry cannot carry the chain (GH not lateral of SC, a segment shorter
// than 20 mm, t outside 5–150 mm), naming the joints and distances.
Result<SubjectParameters> computeSubjectParameters(const ParameterInputs& inputs,
                                                   const DeviceConfig& device,
                                                   const ParameterCheckOptions& checks = {});

// The chain angles γ1…γ5 that put the chain's GH, elbow and wrist on the given base-frame
// points (the inverse of the arm part of [PM18] eqs. 6–8). γ4 is set to 0 when the elbow is
// within `straightElbowRad` of straight (then undetermined).
JointAngles restAnglesFromJoints(const Eigen::Vector3d& scBase, const Eigen::Vector3d& ghBase,
                                 const Eigen::Vector3d& elbowBase, const Eigen::Vector3d& wristBase,
                                 double straightElbowRad = radians(10.0));

// The model of a parameter set in `variant`: its chain, ranges and no-clavicle angle.
// Errors: InvalidParameters (ExoskeletonModel::create).
Result<ExoskeletonModel> modelFromParameters(const SubjectParameters& parameters, Variant variant);

}  // namespace exofit::kinematics
