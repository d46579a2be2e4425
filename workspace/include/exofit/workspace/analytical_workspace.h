// SPDX-License-Identifier: GPL-3.0-or-later
// The device's analytical workspace ([PM18] §4): sweep every joint over its range and collect
// the tracked point ⁰P, through the batch forward kinematics of `kinematics`. The sampling is
// part of the result: a volume means nothing without it (spec §4). Lengths mm, angles radians.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "exofit/core/device_config.h"
#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/kinematics/exoskeleton_model.h"
#include "exofit/workspace/low_discrepancy.h"

namespace exofit::workspace {

enum class SweepSampling {
  Grid,         // evenly spaced samples, ends included, at most `gridStepRad` apart per joint
  QuasiRandom,  // `samples` poses of a Sobol or Halton sequence over the joint-range box
};

struct SweepOptions {
  SweepSampling sampling = SweepSampling::Grid;
  double gridStepRad = 0.17453292519943295;  // grid: largest step between samples (10°)
  long samples = 200000;                     // quasi-random: number of poses
  QuasiRandomSequence sequence = QuasiRandomSequence::Sobol;  // quasi-random: which sequence
  std::optional<JointRange> elbowRangeRad = std::nullopt;     // replaces γ5's range when set
  long maxPoses = 50000000;                                   // refuse larger sweeps
  int threads = 0;                                            // FK threads; 0 = all
};

// The swept cloud and how it was sampled.
struct AnalyticalWorkspace {
  PointCloud cloud;                            // tracked points, base frame, mm
  long poses = 0;                              // poses evaluated (= cloud size)
  std::array<int, kJointCount> gridSamples{};  // grid: samples per joint (γ1 … γ5)
  JointRanges rangesRad{};                     // the ranges swept (after the elbow override)
  std::string sampling;  // for people and reports, e.g. "grid 10° (3×21×25×13×16 = 327600 poses)"
};

// Sweeps `model` (its variant, dimensions and ranges). Errors: InvalidArgument (step not in
// (0°, 180°], fewer than 4 samples, an elbow range with min > max, more poses than maxPoses),
// InvalidParameters (the model with the new elbow range is invalid).
Result<AnalyticalWorkspace> computeAnalyticalWorkspace(const kinematics::ExoskeletonModel& model,
                                                       const SweepOptions& options = {});

}  // namespace exofit::workspace
