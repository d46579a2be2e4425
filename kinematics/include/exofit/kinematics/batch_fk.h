// SPDX-License-Identifier: GPL-3.0-or-later
// Forward kinematics of many poses at once, for workspaces: a joint grid (the Cartesian
// product of per-joint samples, sines and cosines computed once per sample) or a list of
// poses, written to contiguous N×3 arrays, split over threads. Lengths mm, angles radians.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "exofit/core/mesh.h"
#include "exofit/kinematics/exoskeleton_model.h"

namespace exofit::kinematics {

// Poses = every combination of the five sample lists; pose index
// (((i1·n2 + i2)·n3 + i3)·n4 + i4)·n5 + i5, so γ5 varies fastest.
struct JointGrid {
  std::array<std::vector<double>, kJointCount> samplesRad;  // γ1…γ5 samples, radians

  std::size_t poseCount() const;
  // The angles of pose `index` (< poseCount()).
  JointAngles pose(std::size_t index) const;
};

// `samplesPerJoint[i]` evenly spaced samples over joint i's range, ends included (1 sample:
// the range's middle). For NoClavicle the γ1 list is the single fixed angle.
JointGrid gridOverRanges(const ExoskeletonModel& model,
                         const std::array<int, kJointCount>& samplesPerJoint);

// How each pose is evaluated.
enum class FkMethod {
  ClosedForm,  // [PM18] eqs. 6–8 (or the transverse closed form), the fast path
  Chain,       // the 4×4 products of eqs. 3/11, for checking
};

struct BatchFkOptions {
  FkMethod method = FkMethod::ClosedForm;  // how each pose is evaluated
  int threads = 0;                         // worker threads; 0 = all hardware threads
};

// Row i = tracked point of grid pose i, base frame, mm. For NoClavicle the γ1 samples are
// replaced by the fixed angle (duplicates if there are several).
Vertices computeGridFk(const ExoskeletonModel& model, const JointGrid& grid,
                       const BatchFkOptions& options = {});

// As computeGridFk, into `out` (resized to poseCount × 3 only when its size differs), so
// repeated sweeps reuse one buffer.
void computeGridFkInto(const ExoskeletonModel& model, const JointGrid& grid, Vertices& out,
                       const BatchFkOptions& options = {});

// One pose per row (γ1…γ5, radians).
using PoseList = Eigen::Matrix<double, Eigen::Dynamic, kJointCount, Eigen::RowMajor>;

// Row i = tracked point of pose i, base frame, mm.
Vertices computeBatchFk(const ExoskeletonModel& model, const PoseList& posesRad,
                        const BatchFkOptions& options = {});

}  // namespace exofit::kinematics
