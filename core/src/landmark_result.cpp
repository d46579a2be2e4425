// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/landmark_result.h"

#include <algorithm>
#include <cctype>
#include <string>

namespace exofit {

namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  std::ranges::transform(out, out.begin(), [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  });
  return out;
}

Axis moveAxis(const Axis& a, const Rigid3& t) {
  return Axis{.pointMm = t * a.pointMm, .direction = (t.linear() * a.direction).normalized()};
}

}  // namespace

std::string_view p4ReadingName(P4Reading r) {
  return r == P4Reading::Midpoint ? "midpoint" : "vertical";
}

std::optional<P4Reading> parseP4Reading(std::string_view text) {
  const std::string t = lower(text);
  if (t == "midpoint" || t == "a") return P4Reading::Midpoint;
  if (t == "vertical" || t == "b") return P4Reading::Vertical;
  return std::nullopt;
}

std::string_view l3SenseName(L3Sense s) {
  return s == L3Sense::TowardShoulder ? "toward_shoulder" : "toward_neck";
}

std::optional<L3Sense> parseL3Sense(std::string_view text) {
  const std::string t = lower(text);
  if (t == "toward_shoulder" || t == "shoulder") return L3Sense::TowardShoulder;
  if (t == "toward_neck" || t == "neck") return L3Sense::TowardNeck;
  return std::nullopt;
}

std::string_view axillaProjectionName(AxillaProjection p) {
  return p == AxillaProjection::Anterior ? "anterior" : "full";
}

std::optional<AxillaProjection> parseAxillaProjection(std::string_view text) {
  const std::string t = lower(text);
  if (t == "anterior") return AxillaProjection::Anterior;
  if (t == "full") return AxillaProjection::Full;
  return std::nullopt;
}

std::string_view ghRuleName(GhRule r) {
  return r == GhRule::DeltoidMidpoint ? "deltoid_midpoint" : "humerus_axis";
}

std::optional<GhRule> parseGhRule(std::string_view text) {
  const std::string t = lower(text);
  if (t == "deltoid_midpoint") return GhRule::DeltoidMidpoint;
  if (t == "humerus_axis") return GhRule::HumerusAxis;
  return std::nullopt;
}

std::string_view elbowRuleName(ElbowRule r) {
  return r == ElbowRule::FoldLine ? "fold_line" : "axes_crossing";
}

std::optional<ElbowRule> parseElbowRule(std::string_view text) {
  const std::string t = lower(text);
  if (t == "fold_line") return ElbowRule::FoldLine;
  if (t == "axes_crossing") return ElbowRule::AxesCrossing;
  return std::nullopt;
}

std::string_view wristRuleName(WristRule r) {
  return r == WristRule::SectionCentroid ? "section_centroid" : "forearm_axis";
}

std::optional<WristRule> parseWristRule(std::string_view text) {
  const std::string t = lower(text);
  if (t == "section_centroid") return WristRule::SectionCentroid;
  if (t == "forearm_axis") return WristRule::ForearmAxis;
  return std::nullopt;
}

std::string_view sideRequestName(SideRequest s) {
  switch (s) {
    case SideRequest::Auto:
      return "auto";
    case SideRequest::Left:
      return "left";
    case SideRequest::Right:
      return "right";
  }
  return "auto";
}

std::optional<SideRequest> parseSideRequest(std::string_view text) {
  const std::string t = lower(text);
  if (t == "auto") return SideRequest::Auto;
  if (t == "left") return SideRequest::Left;
  if (t == "right") return SideRequest::Right;
  return std::nullopt;
}

std::string_view detectionStatusName(DetectionStatus s) {
  return s == DetectionStatus::Ok ? "ok" : "low_confidence";
}

double halfThicknessAt(const ParameterMeasures& m, double fraction) {
  const auto& p = m.halfThicknessProfile;
  if (p.empty()) return m.upperArmHalfThicknessMm;
  if (fraction <= p.front().first) return p.front().second;
  if (fraction >= p.back().first) return p.back().second;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (fraction <= p[i].first) {
      const double s = (fraction - p[i - 1].first) / (p[i].first - p[i - 1].first);
      return p[i - 1].second + s * (p[i].second - p[i - 1].second);
    }
  return p.back().second;
}

LandmarkResult transformLandmarkResult(const LandmarkResult& result, const Rigid3& newFromOld) {
  LandmarkResult out = result;
  out.frame.bodyFromScan = result.frame.bodyFromScan * newFromOld.inverse();
  for (auto& [id, l] : out.landmarks) l.positionMm = newFromOld * l.positionMm;
  for (auto& [name, p] : out.auxiliaryMm) p = newFromOld * p;
  if (out.parameterMeasures)
    out.parameterMeasures->backPlateMm = newFromOld * result.parameterMeasures->backPlateMm;
  out.axes = AxisSet{moveAxis(result.axes.a1, newFromOld), moveAxis(result.axes.a2, newFromOld),
                     moveAxis(result.axes.a3, newFromOld), moveAxis(result.axes.a4, newFromOld),
                     moveAxis(result.axes.a5, newFromOld)};
  out.joints = JointCentres{.scMm = newFromOld * result.joints.scMm,
                            .ghMm = newFromOld * result.joints.ghMm,
                            .elbowMm = newFromOld * result.joints.elbowMm,
                            .wristMm = newFromOld * result.joints.wristMm};
  return out;
}

}  // namespace exofit
