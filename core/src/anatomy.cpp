// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/anatomy.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

namespace exofit {

namespace {
std::string lowerCase(std::string_view text) {
  std::string out(text);
  std::ranges::transform(out, out.begin(), [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  });
  return out;
}
}  // namespace

std::string_view sideName(Side side) { return side == Side::Left ? "left" : "right"; }

std::optional<Side> parseSide(std::string_view text) {
  const std::string lower = lowerCase(text);
  if (lower == "left") return Side::Left;
  if (lower == "right") return Side::Right;
  return std::nullopt;
}

std::string_view landmarkName(LandmarkId id) {
  switch (id) {
    case LandmarkId::P1:
      return "P1";
    case LandmarkId::P2:
      return "P2";
    case LandmarkId::P3:
      return "P3";
    case LandmarkId::P4:
      return "P4";
    case LandmarkId::P4Prime:
      return "P4prime";
    case LandmarkId::P5:
      return "P5";
    case LandmarkId::P6:
      return "P6";
    case LandmarkId::P7:
      return "P7";
    case LandmarkId::P8:
      return "P8";
    case LandmarkId::P9:
      return "P9";
    case LandmarkId::P10:
      return "P10";
    case LandmarkId::P11:
      return "P11";
  }
  return "?";
}

std::optional<LandmarkId> parseLandmark(std::string_view name) {
  const std::string lower = lowerCase(name);
  for (LandmarkId id : kAllLandmarks)
    if (lowerCase(landmarkName(id)) == lower) return id;
  if (lower == "p4'" || lower == "p4_prime") return LandmarkId::P4Prime;
  return std::nullopt;
}

std::string_view landmarkSourceName(LandmarkSource source) {
  switch (source) {
    case LandmarkSource::Detected:
      return "detected";
    case LandmarkSource::Override:
      return "override";
    case LandmarkSource::Truth:
      return "truth";
  }
  return "detected";
}

double distanceToAxis(const Axis& axis, const Eigen::Vector3d& pointMm) {
  const Eigen::Vector3d d = axis.direction.normalized();
  const Eigen::Vector3d v = pointMm - axis.pointMm;
  return (v - v.dot(d) * d).norm();
}

double angleBetweenLines(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::abs(a.normalized().dot(b.normalized()));
  return std::acos(std::clamp(c, 0.0, 1.0));
}

}  // namespace exofit
