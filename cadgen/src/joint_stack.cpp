// SPDX-License-Identifier: GPL-3.0-or-later
#include "joint_stack.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace exofit::cadgen::detail {

BodyDirections bodyDirections(const PartLayout& l) {
  const Eigen::Matrix3d scanFromBody = l.bodyFromScan.linear().transpose();
  return {scanFromBody * Vec(lateralSign(l.side), 0, 0), scanFromBody * Vec::UnitY(),
          scanFromBody * Vec::UnitZ()};
}

Result<Station> stationOnAxis(const SkinSurface& skin, const Axis& axis, const Vec& hint,
                              const std::string& name) {
  const Vec dir = axis.direction.dot(hint) >= 0.0 ? axis.direction.normalized()
                                                  : Vec(-axis.direction.normalized());
  const double far = 600.0;
  const Vec origin = axis.pointMm + far * dir;
  const std::optional<double> hit = skin.rayHitMm(origin, -dir);
  if (!hit || *hit > 2.0 * far)
    return fail(ErrorCode::LandmarkNotFound,
                fmt::format("axis {} does not meet the skin on the side its joint sits; check the "
                            "axis (landmarks) or the scan coverage",
                            name));
  return Station{origin - *hit * dir, dir};
}

double axialAtDistance(const SkinSurface& skin, const Station& s, double distanceMm) {
  double lo = 0.0, hi = std::max(4.0, 3.0 * distanceMm + 10.0);
  for (int i = 0; i < 48; ++i) {
    const double mid = 0.5 * (lo + hi);
    (skin.signedDistanceMm(s.pointMm + mid * s.outward) < distanceMm ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

JointStack planJoint(const SkinSurface& skin, const std::string& joint, const Station& station,
                     double proximalLayerMm, const CadgenOptions& o) {
  JointStack j;
  j.joint = joint;
  j.station = station;
  j.pin = o.bearing == "pin";
  double seatDepth = 0.0;
  // The boss wall around the bore is the part's wall plus the meshing allowance of the shells
  // (offset_shell.h), so that the meshed wall still measures ≥ w.
  const double wall = o.thicknessMm + 0.3 * o.voxelMm;
  if (j.pin) {
    j.pinDiameterMm = o.pinDiameterMm;
    j.bossRadiusMm = 0.5 * o.pinDiameterMm + wall;
  } else {
    j.bearing = *findBearing(o.bearing);
    j.pinDiameterMm = j.bearing.boreMm;
    j.bossRadiusMm = 0.5 * j.bearing.outerDiameterMm + wall;
    seatDepth = j.bearing.widthMm;
  }
  const double w = o.thicknessMm;
  j.proximalLayerMm = proximalLayerMm;
  j.proximalFrom = axialAtDistance(skin, station, proximalLayerMm + 0.5 * w);
  j.throughFrom = axialAtDistance(skin, station, std::max(0.0, proximalLayerMm - 1.0)) - 0.5;
  // The boss holds the bearing over its width above a 1 mm floor, and stands at least as high
  // as the layer's outer surface.
  j.proximalTo = std::max(axialAtDistance(skin, station, proximalLayerMm + w + 0.5),
                          j.proximalFrom + seatDepth + 1.0 + 0.5 * w);
  // The distal layer clears the whole top face of the proximal boss by the running gap.
  const Vec u = station.outward.unitOrthogonal(), v = station.outward.cross(u);
  const Vec top = station.pointMm + j.proximalTo * station.outward;
  double highest = skin.signedDistanceMm(top);
  for (int k = 0; k < 16; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 16.0;
    highest = std::max(
        highest, skin.signedDistanceMm(top + j.bossRadiusMm * (std::cos(a) * u + std::sin(a) * v)));
  }
  j.distalLayerMm = highest + o.runningGapMm;
  j.distalFrom = j.proximalTo + o.runningGapMm;
  j.distalTo =
      std::max(axialAtDistance(skin, station, j.distalLayerMm + w + 0.5), j.distalFrom + w + 1.0);
  return j;
}

namespace {

DistanceFunction cylinderAlong(const Station& s, double radius, double from, double to) {
  const Vec p = s.pointMm, d = s.outward;
  return [=](const Vec& x) { return cappedCylinderDistance(x, p, d, radius, from, to); };
}

Axis axisOf(const Station& s) {
  Axis a;
  a.pointMm = s.pointMm;
  a.direction = s.outward;
  return a;
}

}  // namespace

void addProximalBoss(PartModel& part, const JointStack& j, const CadgenOptions& o) {
  part.solids.push_back(cylinderAlong(j.station, j.bossRadiusMm, j.proximalFrom, j.proximalTo));
  const double top = j.proximalTo + 1.0;
  if (j.pin) {
    const double d = j.pinDiameterMm - o.bores.pinPressFitMm;
    part.cuts.push_back(cylinderAlong(j.station, 0.5 * d, j.throughFrom, top));
    part.bores.push_back({j.joint, "pin", "", d, j.proximalTo - j.throughFrom, axisOf(j.station)});
    return;
  }
  const double seat = seatDiameterMm(j.bearing, o.bores);
  const double shaft = clearanceHoleDiameterMm(j.bearing, o.bores);
  part.cuts.push_back(cylinderAlong(j.station, 0.5 * seat, j.proximalTo - j.bearing.widthMm, top));
  part.cuts.push_back(cylinderAlong(j.station, 0.5 * shaft, j.throughFrom, top));
  part.bores.push_back({j.joint, "bearing_seat", std::string(j.bearing.name), seat,
                        j.bearing.widthMm, axisOf(j.station)});
  part.bores.push_back({j.joint, "shaft_clearance", std::string(j.bearing.name), shaft,
                        j.proximalTo - j.throughFrom, axisOf(j.station)});
}

void addDistalBoss(PartModel& part, const JointStack& j, const CadgenOptions& o) {
  part.solids.push_back(cylinderAlong(j.station, j.bossRadiusMm, j.distalFrom, j.distalTo));
  const double d =
      j.pin ? j.pinDiameterMm + o.bores.clearanceMm : pinHoleDiameterMm(j.bearing, o.bores);
  part.cuts.push_back(cylinderAlong(j.station, 0.5 * d, j.distalFrom - 1.0, j.distalTo + 1.0));
  part.bores.push_back({j.joint, j.pin ? "shaft_clearance" : "pin", std::string(j.bearing.name), d,
                        j.distalTo - j.distalFrom, axisOf(j.station)});
}

std::vector<Vec> skinPath(const SkinSurface& skin, const Vec& a, const Vec& b, const Vec& centre,
                          int samples) {
  const Vec da = (a - centre).normalized(), db = (b - centre).normalized();
  const double theta = std::atan2(da.cross(db).norm(), da.dot(db));
  std::vector<Vec> path;
  path.push_back(a);
  for (int i = 1; i < samples; ++i) {
    const double t = double(i) / samples;
    const Vec dir =
        theta < 1e-9
            ? da
            : Vec((std::sin((1 - t) * theta) * da + std::sin(t * theta) * db) / std::sin(theta))
                  .normalized();
    const Vec origin = centre + 600.0 * dir;
    const std::optional<double> hit = skin.rayHitMm(origin, -dir);
    if (hit) path.push_back(origin - *hit * dir);
  }
  path.push_back(b);
  return path;
}

LayerFunction pathLayer(std::vector<Vec> path, double halfWidthMm, double innerStartMm,
                        double innerEndMm) {
  std::vector<double> along(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i)
    along[i] = along[i - 1] + (path[i] - path[i - 1]).norm();
  const double total = std::max(along.back(), 1e-9);
  return [path = std::move(path), along = std::move(along), halfWidthMm, innerStartMm, innerEndMm,
          total](const Vec& q) {
    double best = std::numeric_limits<double>::infinity(), at = 0.0;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const Vec e = path[i + 1] - path[i];
      const double len2 = e.squaredNorm();
      const double t = len2 > 0.0 ? std::clamp((q - path[i]).dot(e) / len2, 0.0, 1.0) : 0.0;
      const double d = (q - path[i] - t * e).norm();
      if (d < best) best = d, at = along[i] + t * (along[i + 1] - along[i]);
    }
    const double s = at / total;
    return LayerSample{best - halfWidthMm, innerStartMm + s * (innerEndMm - innerStartMm)};
  };
}

double wedgeDistance(const Vec& p, const Vec& axisPoint, const Vec& axisDir, const Vec& centreDir,
                     double halfAngle) {
  const Vec v = p - axisPoint;
  const Vec radial = v - v.dot(axisDir) * axisDir;
  const double rho = radial.norm();
  if (rho < 1e-9) return 0.0;
  const Vec side = axisDir.cross(centreDir);
  const double psi = std::atan2(std::abs(radial.dot(side)), radial.dot(centreDir));
  const double over = psi - halfAngle;
  return std::abs(over) >= 0.5 * std::numbers::pi ? (over > 0 ? rho : -rho) : rho * std::sin(over);
}

Eigen::AlignedBox3d boxAround(const std::vector<Vec>& points, double margin) {
  Eigen::AlignedBox3d box;
  for (const Vec& p : points) box.extend(p);
  box.min().array() -= margin;
  box.max().array() += margin;
  return box;
}

}  // namespace exofit::cadgen::detail
