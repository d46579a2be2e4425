// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/subject_parameters.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>

namespace exofit {

namespace {

constexpr double kMaxBodyLengthMm = 1500.0;
constexpr double kIdentityToleranceMm = 1e-6;

Eigen::Vector3d mirrorFor(Side side) { return {lateralSign(side), 1.0, 1.0}; }

Status checkPositive(double valueMm, std::string_view field) {
  if (!std::isfinite(valueMm) || valueMm <= 0.0 || valueMm > kMaxBodyLengthMm)
    return fail(ErrorCode::InvalidParameters,
                fmt::format("{} = {} mm must lie in (0, {}] mm (lengths are in mm)", field, valueMm,
                            kMaxBodyLengthMm));
  return {};
}

Status checkFinite(double valueMm, std::string_view field) {
  if (!std::isfinite(valueMm) || std::abs(valueMm) > kMaxBodyLengthMm)
    return fail(ErrorCode::InvalidParameters,
                fmt::format("{} = {} mm must be finite and within ±{} mm", field, valueMm,
                            kMaxBodyLengthMm));
  return {};
}

Status checkIdentity(double lhs, double rhs, std::string_view what) {
  if (std::abs(lhs - rhs) > kIdentityToleranceMm)
    return fail(ErrorCode::InvalidParameters,
                fmt::format("{} does not hold ({} vs {} mm): the parameters are inconsistent; "
                            "re-derive them with 'exofit params'",
                            what, lhs, rhs));
  return {};
}

bool isSha256(const std::string& text) {
  if (text.empty()) return true;
  if (text.size() != 64) return false;
  for (char c : text)
    if (!std::isxdigit(static_cast<unsigned char>(c)) ||
        std::isupper(static_cast<unsigned char>(c)))
      return false;
  return true;
}

}  // namespace

ChainDimensions table2Dimensions() {
  return ChainDimensions{.x1Mm = 0.0,
                         .y1Mm = -14.0,
                         .z1Mm = 0.0,
                         .c1Mm = 172.55,
                         .c2Mm = 21.89,
                         .h2Mm = 101.23,
                         .b1Mm = 161.29,
                         .b2Mm = 91.79,
                         .mMm = 200.0};
}

SubjectDimensions dimensionsOfChain(const ChainDimensions& c) {
  return SubjectDimensions{.d1Mm = c.c1Mm,
                           .d2Mm = c.h2Mm - c.c2Mm + c.y1Mm,
                           .d3Mm = c.b1Mm + c.b2Mm,
                           .d4Mm = c.mMm,
                           .tMm = c.tMm};
}

Eigen::Vector3d toBaseFrame(const KinematicBaseFrame& frame, const Eigen::Vector3d& pointBodyMm) {
  return (pointBodyMm - frame.originBodyMm).cwiseProduct(mirrorFor(frame.side));
}

Eigen::Vector3d toBodyFrame(const KinematicBaseFrame& frame, const Eigen::Vector3d& pointBaseMm) {
  return pointBaseMm.cwiseProduct(mirrorFor(frame.side)) + frame.originBodyMm;
}

Eigen::Vector3d directionToBaseFrame(const KinematicBaseFrame& frame,
                                     const Eigen::Vector3d& directionBody) {
  return directionBody.cwiseProduct(mirrorFor(frame.side));
}

Eigen::Matrix4d bodyFromBaseMatrix(const KinematicBaseFrame& frame) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = lateralSign(frame.side);
  m.topRightCorner<3, 1>() = frame.originBodyMm;
  return m;
}

Status validateSubjectParameters(const SubjectParameters& p) {
  const SubjectDimensions& d = p.dimensions;
  const ChainDimensions& c = p.chain;
  const std::pair<double, const char*> positive[] = {
      {d.d1Mm, "dimensions.d1"}, {d.d3Mm, "dimensions.d3"}, {d.d4Mm, "dimensions.d4"},
      {d.tMm, "dimensions.t"},   {c.c1Mm, "chain.c1"},      {c.b1Mm, "chain.b1"},
      {c.b2Mm, "chain.b2"},      {c.mMm, "chain.m"},        {c.tMm, "chain.t"}};
  for (const auto& [v, name] : positive)
    if (auto s = checkPositive(v, name); !s) return s;
  const std::pair<double, const char*> finite[] = {{d.d2Mm, "dimensions.d2"},
                                                   {c.x1Mm, "chain.x1"},
                                                   {c.y1Mm, "chain.y1"},
                                                   {c.z1Mm, "chain.z1"},
                                                   {c.c2Mm, "chain.c2"},
                                                   {c.h1Mm, "chain.h1"},
                                                   {c.h2Mm, "chain.h2"},
                                                   {c.e1Mm, "chain.e1"},
                                                   {c.a1Mm, "chain.a1"},
                                                   {c.a2Mm, "chain.a2"},
                                                   {p.ringInnerRadiusMm, "ring_inner_radius"}};
  for (const auto& [v, name] : finite)
    if (auto s = checkFinite(v, name); !s) return s;
  // [PM18] Table 3.
  if (auto s = checkIdentity(d.d1Mm, c.c1Mm, "d1 = c1"); !s) return s;
  if (auto s = checkIdentity(d.d2Mm, c.h2Mm - c.c2Mm + c.y1Mm, "d2 = h2 - c2 + y1"); !s) return s;
  if (auto s = checkIdentity(d.d3Mm, c.b1Mm + c.b2Mm, "d3 = b1 + b2"); !s) return s;
  if (auto s = checkIdentity(d.d4Mm, c.mMm, "d4 = m"); !s) return s;
  if (auto s = checkIdentity(d.tMm, c.tMm, "t (dimensions) = t (chain)"); !s) return s;
  if (p.ringInnerRadiusMm < d.tMm)
    return fail(ErrorCode::InvalidParameters,
                fmt::format("ring_inner_radius = {} mm is below the arm half-thickness t = {} mm",
                            p.ringInnerRadiusMm, d.tMm));
  for (int i = 0; i < kJointCount; ++i) {
    const JointRange& r = p.jointRanges[static_cast<size_t>(i)];
    if (!std::isfinite(r.minRad) || !std::isfinite(r.maxRad) || r.minRad >= r.maxRad ||
        std::abs(r.minRad) > 2.0 * kPi || std::abs(r.maxRad) > 2.0 * kPi)
      return fail(ErrorCode::InvalidParameters,
                  fmt::format("joint_ranges.{} = [{}, {}]° must have min < max within ±360°",
                              jointName(i), degrees(r.minRad), degrees(r.maxRad)));
    const double rest = p.restAnglesRad[i];
    if (!std::isfinite(rest) || std::abs(rest) > kPi + 1e-12)
      return fail(
          ErrorCode::InvalidParameters,
          fmt::format("rest_angles.{} = {}° must lie within ±180°", jointName(i), degrees(rest)));
  }
  if (!std::isfinite(p.noClavicleAngleRad) || std::abs(p.noClavicleAngleRad) > kPi / 2.0)
    return fail(
        ErrorCode::InvalidParameters,
        fmt::format("no_clavicle_angle = {}° must lie within ±90°", degrees(p.noClavicleAngleRad)));
  if (!p.baseFrame.originBodyMm.allFinite() || !p.backPlateBodyMm.allFinite())
    return fail(ErrorCode::InvalidParameters, "base frame origin and back plate must be finite");
  if (!isSha256(p.sourceScanSha256))
    return fail(ErrorCode::InvalidParameters,
                fmt::format("source_scan_sha256 '{}' must be 64 lowercase hex digits or empty",
                            p.sourceScanSha256));
  return validateDeviceConfig(p.device);
}

}  // namespace exofit
