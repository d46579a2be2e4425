// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/workspace/analytical_workspace.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "exofit/kinematics/batch_fk.h"

namespace exofit::workspace {

namespace {

double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace

Result<AnalyticalWorkspace> computeAnalyticalWorkspace(const kinematics::ExoskeletonModel& base,
                                                       const SweepOptions& o) {
  kinematics::ModelSpec spec = base.spec();
  if (o.elbowRangeRad) {
    if (!(o.elbowRangeRad->minRad <= o.elbowRangeRad->maxRad))
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("the elbow range {:.1f}…{:.1f}° has min > max",
                              degrees(o.elbowRangeRad->minRad), degrees(o.elbowRangeRad->maxRad)));
    spec.jointRanges[kJointCount - 1] = *o.elbowRangeRad;
  }
  Result<kinematics::ExoskeletonModel> model = kinematics::ExoskeletonModel::create(spec);
  if (!model) return std::unexpected(model.error());
  const bool fixedClavicle = model->variant() == kinematics::Variant::NoClavicle;

  AnalyticalWorkspace w;
  w.rangesRad = model->jointRanges();
  if (o.sampling == SweepSampling::Grid) {
    if (!(o.gridStepRad > 0.0 && o.gridStepRad <= std::numbers::pi + 1e-12))
      return fail(
          ErrorCode::InvalidArgument,
          fmt::format("the grid step must lie in (0°, 180°], got {:.3g}°", degrees(o.gridStepRad)));
    long poses = 1;
    std::string product;
    for (int j = 0; j < kJointCount; ++j) {
      const double span = w.rangesRad[j].maxRad - w.rangesRad[j].minRad;
      int n = span > 0.0 ? static_cast<int>(std::ceil(span / o.gridStepRad - 1e-9)) + 1 : 1;
      if (j == 0 && fixedClavicle) n = 1;  // γ1 is held fixed: one sample, no duplicates
      w.gridSamples[j] = n;
      poses *= n;
      product += (j ? "×" : "") + std::to_string(n);
      if (poses > o.maxPoses)
        return fail(ErrorCode::InvalidArgument,
                    fmt::format("a {:.3g}° grid needs more than {} poses; use a larger step or "
                                "quasi-random samples",
                                degrees(o.gridStepRad), o.maxPoses));
    }
    const kinematics::JointGrid grid = kinematics::gridOverRanges(*model, w.gridSamples);
    w.cloud.points = kinematics::computeGridFk(*model, grid, {.threads = o.threads});
    w.poses = poses;
    w.sampling =
        fmt::format("grid {:.4g}° ({} = {} poses)", degrees(o.gridStepRad), product, poses);
  } else {
    if (o.samples < 4 || o.samples > o.maxPoses)
      return fail(
          ErrorCode::InvalidArgument,
          fmt::format("the number of samples must lie in [4, {}], got {}", o.maxPoses, o.samples));
    // Quasi-random points of the unit cube mapped onto the box of joint ranges.
    const Eigen::MatrixXd u = quasiRandomPoints(o.sequence, o.samples, kJointCount);
    kinematics::PoseList poses(o.samples, kJointCount);
    for (int j = 0; j < kJointCount; ++j)
      poses.col(j) = (w.rangesRad[j].minRad +
                      u.col(j).array() * (w.rangesRad[j].maxRad - w.rangesRad[j].minRad))
                         .matrix();
    w.cloud.points = kinematics::computeBatchFk(*model, poses, {.threads = o.threads});
    w.poses = o.samples;
    w.sampling = fmt::format("{} {} poses", sequenceName(o.sequence), o.samples);
  }
  return w;
}

}  // namespace exofit::workspace
