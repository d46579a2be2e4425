// SPDX-License-Identifier: GPL-3.0-or-later
// Where the parts go, from the two documents that carry a subject's axes: params.json (the
// pipeline's) and a truth file (development).
#include <fmt/format.h>

#include <cmath>

#include "exofit/cadgen/exoskeleton_parts.h"

namespace exofit::cadgen {

namespace {

Axis carried(const Rigid3& scanFromBody, const Axis& a) {
  return {scanFromBody * a.pointMm, (scanFromBody.linear() * a.direction).normalized()};
}

}  // namespace

Result<PartLayout> layoutFromParameters(const SubjectParameters& p) {
  const double t = p.dimensions.tMm;
  if (!(t > 0.0) || !std::isfinite(t))
    return fail(ErrorCode::InvalidParameters,
                fmt::format("params: upper-arm half-thickness t = {} mm; cadgen needs t > 0 to "
                            "size the A3 ring (re-derive the parameters with `exofit params`)",
                            t));
  if (!(p.ringInnerRadiusMm >= t))
    return fail(ErrorCode::InvalidParameters,
                fmt::format("params: ring inner radius {:.2f} mm is below t = {:.2f} mm; the "
                            "ring would cut the arm",
                            p.ringInnerRadiusMm, t));
  const Rigid3 scanFromBody = p.bodyFromSource.inverse();
  PartLayout l;
  l.subjectId = p.subjectId;
  l.side = p.side;
  l.bodyFromScan = p.bodyFromSource;
  l.axes = {carried(scanFromBody, p.axesBody.a1), carried(scanFromBody, p.axesBody.a2),
            carried(scanFromBody, p.axesBody.a3), carried(scanFromBody, p.axesBody.a4),
            carried(scanFromBody, p.axesBody.a5)};
  l.joints = {scanFromBody * p.jointsBody.scMm, scanFromBody * p.jointsBody.ghMm,
              scanFromBody * p.jointsBody.elbowMm, scanFromBody * p.jointsBody.wristMm};
  l.upperArmHalfThicknessMm = t;
  l.ringPositionMm = p.chain.b1Mm > 0.0 ? p.chain.b1Mm : 0.0;  // [PM18] Table 1: GH → ring
  l.ringClearanceMm = p.ringInnerRadiusMm - t;
  return l;
}

Result<PartLayout> layoutFromTruth(const SubjectTruth& t, double ringClearanceMm) {
  if (!t.axes)
    return fail(ErrorCode::MissingData, "the truth file has no axes A1–A5; cadgen needs them");
  if (!t.dimensions || !(t.dimensions->tMm > 0.0))
    return fail(ErrorCode::MissingData,
                "the truth file has no upper-arm half-thickness t (dimensions_mm.t)");
  PartLayout l;
  l.subjectId = t.subjectId;
  l.side = t.side;
  l.bodyFromScan = t.bodyFromMesh;
  l.axes = *t.axes;
  l.joints = t.joints;
  l.upperArmHalfThicknessMm = t.dimensions->tMm;
  l.ringClearanceMm = ringClearanceMm;
  return l;
}

}  // namespace exofit::cadgen
