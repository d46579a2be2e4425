// SPDX-License-Identifier: GPL-3.0-or-later
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "exofit/cadgen/exoskeleton_parts.h"
#include "joint_stack.h"

namespace exofit::cadgen {

Result<SubjectScissors> fitScissors(const SkinSurface& skin, const PartLayout& layout,
                                    const ScissorsDesign& design, double clearanceMm) {
  using detail::Vec;
  const detail::BodyDirections body = detail::bodyDirections(layout);
  const Vec c = layout.joints.ghMm;
  const Vec toElbow = layout.joints.elbowMm - c;
  const Vec a3 = toElbow.dot(layout.axes.a3.direction) >= 0
                     ? layout.axes.a3.direction.normalized()
                     : Vec(-layout.axes.a3.direction.normalized());
  // Base axis posterior through the GH centre (the base link rides on the clavicle link behind
  // the shoulder); end axis at rest perpendicular to the humerus toward lateral, so that humeral
  // rotation changes θ2 ([C19] §3.1: θ2 spans external to internal rotation about 90°).
  const Vec z = -body.anterior.normalized();
  const Vec e = (body.lateral - body.lateral.dot(a3) * a3).normalized();
  const Vec eOrtho = e - e.dot(z) * z;
  if (eOrtho.norm() < 1e-6)
    return fail(ErrorCode::InvalidParameters, "the humeral axis is parallel to the base axis");
  const Vec y = -eOrtho.normalized();
  const Vec x = y.cross(z);
  SubjectScissors out;
  out.scanFromMechanism = Rigid3::Identity();
  out.scanFromMechanism.linear().col(0) = x;
  out.scanFromMechanism.linear().col(1) = y;
  out.scanFromMechanism.linear().col(2) = z;
  out.scanFromMechanism.translation() = c;
  out.rest = {0.0, std::acos(std::clamp(e.dot(z), -1.0, 1.0)), 0.0};

  ScissorsDesign d = design;
  if (!(d.innerRadiusMm > 0.0)) {
    // The radius: the farthest skin point in any direction the parts sweep over θ2 (at the rest
    // θ1 and θ3), plus the clearance.
    ScissorsDesign probe = design;
    probe.innerRadiusMm = 200.0;
    Result<ScissorsLayout> provisional = layoutScissors(probe);
    if (!provisional) return std::unexpected(provisional.error());
    const double lo = theta2MinFormulaRad(d), hi = theta2MaxFormulaRad(d);
    const Eigen::Matrix3d mechFromScan = out.scanFromMechanism.linear().transpose();
    double farthest = 0.0;
    const Mesh& m = skin.mesh();
    for (Eigen::Index i = 0; i < m.vertexCount(); ++i) {
      const Vec v = mechFromScan * (Vec(m.vertices.row(i)) - c);
      const double r = v.norm();
      if (r > 250.0 || r <= farthest || r < 1e-6) continue;
      const Vec u = v / r;
      for (double t = lo; t <= hi + 1e-9; t += 2.0 * std::numbers::pi / 180.0) {
        if (angularDistanceToParts(*provisional, {0.0, t, 0.0}, u) <= 0.0) {
          farthest = r;
          break;
        }
      }
    }
    if (farthest <= 0.0)
      return fail(ErrorCode::ProcessingFailed,
                  "no skin lies under the scissors mechanism; check the GH centre");
    d.innerRadiusMm = std::ceil(farthest + clearanceMm);
    out.skinClearanceMm = d.innerRadiusMm - farthest;
  }
  Result<ScissorsLayout> layoutResult = layoutScissors(d);
  if (!layoutResult) return std::unexpected(layoutResult.error());
  out.layout = std::move(*layoutResult);
  return out;
}

}  // namespace exofit::cadgen
