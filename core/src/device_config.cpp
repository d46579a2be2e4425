// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/device_config.h"

#include <fmt/format.h>

#include <cmath>

namespace exofit {

namespace {

constexpr std::array<std::string_view, kJointCount> kJointNames{"sc", "abduction", "flexion",
                                                                "humeral_rotation", "elbow"};

Status checkLength(double valueMm, double limitMm, std::string_view field) {
  if (!std::isfinite(valueMm) || std::abs(valueMm) > limitMm)
    return fail(ErrorCode::InvalidParameters,
                fmt::format("{} = {} mm is outside ±{} mm; give the offset in mm", field, valueMm,
                            limitMm));
  return {};
}

}  // namespace

std::string_view jointName(int index) {
  return index >= 0 && index < kJointCount ? kJointNames[static_cast<size_t>(index)] : "?";
}

std::optional<int> parseJointName(std::string_view name) {
  for (int i = 0; i < kJointCount; ++i)
    if (kJointNames[static_cast<size_t>(i)] == name) return i;
  return std::nullopt;
}

JointRanges table4JointRanges() {
  return {JointRange{radians(-5.0), radians(15.0)}, JointRange{radians(-40.0), radians(160.0)},
          JointRange{radians(-60.0), radians(180.0)}, JointRange{radians(-100.0), radians(20.0)},
          JointRange{radians(0.0), radians(145.0)}};
}

std::string_view clavicleLockName(ClavicleLock lock) {
  return lock == ClavicleLock::AtRestAngle ? "rest" : "zero";
}

std::optional<ClavicleLock> parseClavicleLock(std::string_view text) {
  if (text == "rest") return ClavicleLock::AtRestAngle;
  if (text == "zero") return ClavicleLock::AtZero;
  return std::nullopt;
}

Status validateScissorsDesign(const ScissorsDesign& d) {
  const double alphaDeg = degrees(d.alphaRad);
  const double betaDeg = degrees(d.betaRad);
  if (!std::isfinite(d.alphaRad) || !std::isfinite(d.betaRad) || !std::isfinite(d.sphereRadiusMm))
    return fail(ErrorCode::InvalidParameters, "SSM: alpha, beta and radius must be finite numbers");
  if (d.rhombi < 1)
    return fail(ErrorCode::InvalidParameters,
                fmt::format("SSM: rhombi = {}; the mechanism needs n >= 1 rhombus", d.rhombi));
  if (d.alphaRad <= 0.0)
    return fail(ErrorCode::InvalidParameters,
                fmt::format("SSM: alpha = {}°; the link curvature angle must be > 0", alphaDeg));
  // [C19] eq. 23: the fully stretched scissors must stay short of the θ2 = 180° singularity.
  if (2.0 * d.alphaRad * d.rhombi >= kPi)
    return fail(ErrorCode::InvalidParameters,
                fmt::format("SSM: 2·alpha·n = 2·{}°·{} = {}° must be < 180° ([C19] eq. 23); use a "
                            "smaller alpha (< {}°) or fewer rhombi",
                            alphaDeg, d.rhombi, 2.0 * alphaDeg * d.rhombi, 90.0 / d.rhombi));
  if (d.betaRad < 0.0)
    return fail(ErrorCode::InvalidParameters,
                fmt::format("SSM: beta = {}°; the intrusive angle cannot be negative", betaDeg));
  // [C19] eq. 24 needs cos α / cos β ≤ 1.
  if (d.betaRad >= d.alphaRad)
    return fail(ErrorCode::InvalidParameters,
                fmt::format("SSM: beta = {}° must be < alpha = {}°: the bearings would fill the "
                            "whole link ([C19] eq. 24)",
                            betaDeg, alphaDeg));
  if (d.sphereRadiusMm <= 0.0)
    return fail(ErrorCode::InvalidParameters,
                fmt::format("SSM: sphere radius = {} mm must be > 0", d.sphereRadiusMm));
  return {};
}

Status validateDeviceConfig(const DeviceConfig& c) {
  constexpr double kOffsetLimitMm = 500.0;
  const DesignOffsets& o = c.offsets;
  const std::pair<double, const char*> offsets[] = {{o.y1Mm, "offsets.y1"}, {o.c2Mm, "offsets.c2"},
                                                    {o.h1Mm, "offsets.h1"}, {o.e1Mm, "offsets.e1"},
                                                    {o.a1Mm, "offsets.a1"}, {o.a2Mm, "offsets.a2"}};
  for (const auto& [v, name] : offsets)
    if (auto s = checkLength(v, kOffsetLimitMm, name); !s) return s;
  if (!(c.ringPositionFraction > 0.0 && c.ringPositionFraction < 1.0))
    return fail(ErrorCode::InvalidParameters,
                fmt::format("ring.position_fraction = {} must lie in (0, 1): the A3 ring sits "
                            "between the GH centre (0) and the elbow (1)",
                            c.ringPositionFraction));
  if (!(c.ringClearanceMm >= 0.0 && c.ringClearanceMm <= 50.0))
    return fail(ErrorCode::InvalidParameters,
                fmt::format("ring.clearance_mm = {} must lie in [0, 50] mm", c.ringClearanceMm));
  for (int i = 0; i < kJointCount; ++i) {
    const JointRange& r = c.jointRanges[static_cast<size_t>(i)];
    if (!std::isfinite(r.minRad) || !std::isfinite(r.maxRad) || r.minRad >= r.maxRad ||
        std::abs(r.minRad) > 2.0 * kPi || std::abs(r.maxRad) > 2.0 * kPi)
      return fail(ErrorCode::InvalidParameters,
                  fmt::format("joint_ranges.{} = [{}, {}]° must have min < max within ±360°",
                              jointName(i), degrees(r.minRad), degrees(r.maxRad)));
  }
  return validateScissorsDesign(c.ssm);
}

}  // namespace exofit
