// SPDX-License-Identifier: GPL-3.0-or-later
#include "joint_stack.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "exofit/cadgen/offset_shell.h"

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

double axialAtDistance(const SkinSurface& skin, const Station& s, const Vec& offsetMm,
                       double distanceMm, double reachMm) {
  const Vec base = s.pointMm + offsetMm;
  double lo = -reachMm, hi = std::max(4.0, 3.0 * distanceMm + 10.0) + reachMm;
  if (skin.signedDistanceMm(base + lo * s.outward) >= distanceMm) return lo;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (skin.signedDistanceMm(base + mid * s.outward) < distanceMm ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

AxialSpan axialSpanOfLevel(const SkinSurface& skin, const Station& s, double radiusMm,
                           double distanceMm) {
  const Vec u = s.outward.unitOrthogonal(), v = s.outward.cross(u);
  AxialSpan span{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  const double reach = 2.0 * radiusMm + 20.0;
  for (double rho : {0.0, 0.5 * radiusMm, radiusMm}) {
    const int n = rho == 0.0 ? 1 : 16;
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * std::numbers::pi * k / n;
      const double z =
          axialAtDistance(skin, s, rho * (std::cos(a) * u + std::sin(a) * v), distanceMm, reach);
      span.lowest = std::min(span.lowest, z);
      span.highest = std::max(span.highest, z);
    }
  }
  return span;
}

JointStack planJoint(const SkinSurface& skin, const std::string& joint, const Station& station,
                     double proximalLayerMm, const CadgenOptions& o) {
  JointStack j;
  j.joint = joint;
  j.station = station;
  j.pin = o.bearing == "pin";
  // The boss wall around a bore, and every floor, is the part's wall plus the meshing allowance
  // of the shells (offset_shell.h), so that the meshed wall still measures ≥ w.
  const double wall = modelledWallMm(o.thicknessMm, o.voxelMm);
  // Cut edges are rounded by half the modelled wall (part_model.cpp); the round at a bore's rim
  // eats into the wall around it, so the boss is that much wider (the back plate's J1 boss
  // measured 2.97 mm without it).
  const double round = 0.5 * wall;
  double holeRadius = 0.0, holeDepth = 0.0, seatRadius = 0.0, seatDepth = 0.0;
  if (j.pin) {
    j.pinDiameterMm = o.pinDiameterMm;
    j.bossRadiusMm = 0.5 * o.pinDiameterMm + wall + round;
    holeRadius = 0.5 * (o.pinDiameterMm - o.bores.pinPressFitMm);
    holeDepth = std::max(6.0, 1.5 * o.pinDiameterMm);
  } else {
    j.bearing = *findBearing(o.bearing);
    j.pinDiameterMm = j.bearing.boreMm;
    j.bossRadiusMm = 0.5 * j.bearing.outerDiameterMm + wall + round;
    holeRadius = 0.5 * clearanceHoleDiameterMm(j.bearing, o.bores);
    holeDepth = 2.0;  // below the bearing: room for the pin's end
    seatRadius = 0.5 * seatDiameterMm(j.bearing, o.bores);
    seatDepth = j.bearing.widthMm;
  }
  const double R = j.bossRadiusMm;
  j.proximalLayerMm = proximalLayerMm;
  // The proximal boss stands on the layer's inner surface (its underside is that surface, so
  // it never reaches into the clearance) and its bores are blind: a hole through the layer
  // would leave it obliquely wherever the axis is not normal to the skin, with a knife edge on
  // the acute side. Each floor keeps a full wall above the inner surface under it.
  j.proximalFrom = axialSpanOfLevel(skin, station, R, proximalLayerMm).lowest - 1.0;
  // The floor is a wall above the inner surface within a wall's width beyond the hole's edge:
  // where the axis leaves the skin obliquely, the inner surface under the boss is oblique, and
  // the wall from it to the floor's corner is measured along its normal (2.05 mm measured on
  // subject_a's J2 with the floor set over the hole's own radius only).
  const double holeFloor = std::max(
      axialSpanOfLevel(skin, station, holeRadius + wall, proximalLayerMm).highest + wall,
      j.pin ? -std::numeric_limits<double>::infinity()
            : axialSpanOfLevel(skin, station, seatRadius + wall, proximalLayerMm).highest + wall -
                  holeDepth);
  j.throughFrom = holeFloor;
  // The top face stands above the layer's outer surface around the bore's rounded rim, so the
  // bore opens through a face normal to the axis.
  const double mouth = std::min(R, std::max(seatRadius, holeRadius) + round + 1.0);
  const double outerTop =
      axialSpanOfLevel(skin, station, mouth, proximalLayerMm + wall).highest + 0.5;
  j.proximalTo = std::max(outerTop, holeFloor + holeDepth + seatDepth);
  // The distal layer clears the whole top face of the proximal boss by the running gap.
  const Vec u = station.outward.unitOrthogonal(), v = station.outward.cross(u);
  const Vec top = station.pointMm + j.proximalTo * station.outward;
  // It is taken over the strip's width at the joint (R + wall + 1, stripHalfWidth), not the top
  // face alone: where the skin falls away beyond the boss, a layer that clears only the top face
  // dips below the distal boss's underside, and the boss's rim stands out of the strip as a lip
  // (subject_b's shoulder link 2.17 mm → passes; subject_a's 0.57 → 1.61 mm at J2).
  double highest = skin.signedDistanceMm(top);
  for (double rho : {0.5 * R, R, R + wall + 1.0})
    for (int k = 0; k < 16; ++k) {
      const double a = 2.0 * std::numbers::pi * k / 16.0;
      highest =
          std::max(highest, skin.signedDistanceMm(top + rho * (std::cos(a) * u + std::sin(a) * v)));
    }
  j.distalLayerMm = highest + o.runningGapMm;
  j.distalFrom = j.proximalTo + o.runningGapMm;
  // The distal boss's top face stands above its layer's outer surface, so the pin hole opens
  // through faces normal to the axis at both ends.
  j.distalTo = std::max(axialSpanOfLevel(skin, station, R, j.distalLayerMm + wall).highest + 0.5,
                        j.distalFrom + wall + 1.0);
  return j;
}

namespace {

KeyedDistance cylinderAlong(const Station& s, double radius, double from, double to) {
  const Vec p = s.pointMm, d = s.outward;
  return {[=](const Vec& x) { return cappedCylinderDistance(x, p, d, radius, from, to); },
          Recipe("capped cylinder").add(p, d, radius, from, to).str()};
}

Axis axisOf(const Station& s) {
  Axis a;
  a.pointMm = s.pointMm;
  a.direction = s.outward;
  return a;
}

}  // namespace

namespace {

std::string stackNote(const JointStack& j, const char* which) {
  const Vec& p = j.station.pointMm;
  return fmt::format(
      "{} {} boss: axis leaves the skin at ({:.1f}, {:.1f}, {:.1f}) mm; proximal layer {:.1f} "
      "mm, boss {:.1f}–{:.1f} mm along the axis; distal layer {:.1f} mm, boss {:.1f}–{:.1f} mm",
      j.joint, which, p.x(), p.y(), p.z(), j.proximalLayerMm, j.proximalFrom, j.proximalTo,
      j.distalLayerMm, j.distalFrom, j.distalTo);
}

}  // namespace

void addProximalBoss(PartModel& part, const JointStack& j, const CadgenOptions& o) {
  part.notes.push_back(stackNote(j, "proximal"));
  const Vec p = j.station.pointMm, dir = j.station.outward;
  // The boss's underside is the middle of its layer: buried in the layer's wall, it never
  // meets the layer's inner surface at the acute angle an oblique axis would give.
  const double radius = j.bossRadiusMm, from = j.proximalFrom, to = j.proximalTo,
               floor = j.proximalLayerMm + 0.5 * modelledWallMm(o.thicknessMm, o.voxelMm);
  part.skinSolids.push_back(
      {[=](const Vec& x, double d) {
         return intersect(cappedCylinderDistance(x, p, dir, radius, from, to), floor - d);
       },
       Recipe("boss on its layer").add(p, dir, radius, from, to, floor).str()});
  const double top = j.proximalTo + 1.0;
  if (j.pin) {
    const double d = j.pinDiameterMm - o.bores.pinPressFitMm;
    part.cuts.push_back({cylinderAlong(j.station, 0.5 * d, j.throughFrom, top)});
    part.bores.push_back({j.joint, "pin", "", d, j.proximalTo - j.throughFrom, axisOf(j.station)});
    return;
  }
  const double seat = seatDiameterMm(j.bearing, o.bores);
  const double shaft = clearanceHoleDiameterMm(j.bearing, o.bores);
  // The seat's mouth is in the boss's top face, normal to the axis: no knife edge to round off,
  // and the part's border round (w/2) would take 1.8 mm of a 5 mm bearing's land.
  part.cuts.push_back({cylinderAlong(j.station, 0.5 * seat, j.proximalTo - j.bearing.widthMm, top),
                       o.bores.seatLeadInMm});
  part.cuts.push_back({cylinderAlong(j.station, 0.5 * shaft, j.throughFrom, top)});
  part.bores.push_back({j.joint, "bearing_seat", std::string(j.bearing.name), seat,
                        j.bearing.widthMm, axisOf(j.station)});
  part.bores.push_back({j.joint, "shaft_clearance", std::string(j.bearing.name), shaft,
                        j.proximalTo - j.throughFrom, axisOf(j.station)});
}

void addDistalBoss(PartModel& part, const JointStack& j, const CadgenOptions& o) {
  part.notes.push_back(stackNote(j, "distal"));
  part.solids.push_back(cylinderAlong(j.station, j.bossRadiusMm, j.distalFrom, j.distalTo));
  const double d =
      j.pin ? j.pinDiameterMm + o.bores.clearanceMm : pinHoleDiameterMm(j.bearing, o.bores);
  // Both ends of the hole are the boss's faces, normal to the axis, so it takes the seat's
  // small lead-in too: the part's border round would shorten the pin's grip by 3.6 mm.
  part.cuts.push_back({cylinderAlong(j.station, 0.5 * d, j.distalFrom - 1.0, j.distalTo + 1.0),
                       o.bores.seatLeadInMm});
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

double smooth01(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}
double smooth01Slope(double t) { return t <= 0.0 || t >= 1.0 ? 0.0 : 6.0 * t * (1.0 - t); }

static_assert(sizeof(LinkProfile) == 11 * sizeof(double),
              "LinkProfile changed: put the new field in pathLayer's recipe");

KeyedLayer pathLayer(std::vector<Vec> path, double halfWidthMm, const LinkProfile& profile,
                     const KeyedFloor& keyedFloor) {
  Recipe recipe("path strip");
  recipe.add(path, halfWidthMm, profile.startMm, profile.endMm, profile.startBaseMm,
             profile.endBaseMm, profile.holdStartMm, profile.holdEndMm);
  recipe.add(profile.startHalfWidthMm, profile.startNarrowMm, profile.endHalfWidthMm,
             profile.endNarrowMm, profile.maxSlope, keyedFloor.recipe);
  const LayerFloor floor = keyedFloor.fn;
  std::vector<double> along(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i)
    along[i] = along[i - 1] + (path[i] - path[i - 1]).norm();
  const double total = std::max(along.back(), 1e-9);
  // Ramp lengths for the slope limit (a smoothstep's steepest slope is 1.5 × rise / length),
  // shortened together when the link is too short for both; the wall stays w on steeper ramps
  // (slopedShellValue), they are only less smooth.
  const double riseStart = std::max(0.0, profile.startMm - profile.startBaseMm);
  const double riseEnd = std::max(0.0, profile.endMm - profile.endBaseMm);
  double lengthStart = 1.5 * riseStart / profile.maxSlope;
  double lengthEnd = 1.5 * riseEnd / profile.maxSlope;
  const double room = total - profile.holdStartMm - profile.holdEndMm;
  if (lengthStart + lengthEnd > room && lengthStart + lengthEnd > 0.0) {
    const double k = std::max(room, 0.25 * (lengthStart + lengthEnd)) / (lengthStart + lengthEnd);
    lengthStart *= k;
    lengthEnd *= k;
  }
  // The strip's coordinates are the point's own, not its footprint's: the arc (which drives the
  // ramps) measured between planes through the path's vertices, and the width. Taken at
  // the footprint, both jump where neighbouring points have distant footprints (over a hollow
  // of the skin, at the heights a ramp or a joint stack reaches): a ramp that follows the jump
  // has a step across the strip (2.2 mm walls on subject_a's upper-arm link, 3.3 mm modelled),
  // a rim that follows it a fin. By projection on the nearest segment, the arc also jumps on the
  // inner side of each bend of the path.
  // The planes' normals are the path's chord over ±kPlaneWindowMm of arc, not the bisectors of
  // neighbouring segments: where the skin path zigzags over a bump, neighbouring bisector planes
  // cross a few mm above the skin and the arc jumps there, a crease across the strip (subject_c's
  // upper-arm link at the climb to the ring: 1.01 mm with bisectors, 2.46 with a ±20 mm chord,
  // 2.89 with ±40 mm; its inner ring 2.07 → 2.97).
  constexpr double kPlaneWindowMm = 40.0;
  std::vector<Vec> plane(path.size(), Vec::Zero());
  for (std::size_t i = 0, lo = 0, hi = 0; i < path.size(); ++i) {
    while (along[lo] < along[i] - kPlaneWindowMm) ++lo;
    while (hi + 1 < path.size() && along[hi + 1] <= along[i] + kPlaneWindowMm) ++hi;
    const std::size_t a = std::min(lo, i > 0 ? i - 1 : i);
    const std::size_t b = std::max(hi, std::min(i + 1, path.size() - 1));
    const Vec chord = path[b] - path[a];
    plane[i] = chord.norm() > 1e-9 ? Vec(chord.normalized()) : Vec::Zero();
  }
  LayerFunction layer = [path = std::move(path), along = std::move(along), plane = std::move(plane),
                         halfWidthMm, profile, floor, total, riseStart, riseEnd, lengthStart,
                         lengthEnd](const Vec& q, const Vec& point) {
    // nearest: the point's distance to the path; at: its arc, from the segment nearest to it
    // whose slab between two of those planes holds it (the fraction between the planes is
    // continuous across each plane, where both neighbouring segments give the vertex's arc).
    double nearest = std::numeric_limits<double>::infinity(), at = 0.0;
    double nearestInSlab = std::numeric_limits<double>::infinity(), atInSlab = 0.0;
    const std::size_t last = path.size() - 2;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const Vec e = path[i + 1] - path[i];
      const double len2 = e.squaredNorm();
      auto onSegment = [&](const Vec& x) {
        return len2 > 0.0 ? std::clamp((x - path[i]).dot(e) / len2, 0.0, 1.0) : 0.0;
      };
      const double t = onSegment(point);
      const double d = (point - path[i] - t * e).norm();
      const double s0 = (point - path[i]).dot(plane[i]);
      const double s1 = (point - path[i + 1]).dot(plane[i + 1]);
      const double f = s0 - s1 > 1e-12 ? std::clamp(s0 / (s0 - s1), 0.0, 1.0) : t;
      const double arc = along[i] + f * (along[i + 1] - along[i]);
      if (d < nearest) nearest = d, at = arc;
      const bool inSlab = (s0 >= 0.0 || i == 0) && (s1 <= 0.0 || i == last);
      if (inSlab && d < nearestInSlab) nearestInSlab = d, atInSlab = arc;
    }
    if (std::isfinite(nearestInSlab)) at = atInSlab;
    // The strip's half-width is measured across the skin below the point: its distance to the
    // path (which lies on the skin) with its height above the skin taken out, √(distance² −
    // height²) (on flat skin the horizontal distance, of gradient 1).
    const double height = (point - q).norm();
    const double lateral = std::sqrt(std::max(0.0, nearest * nearest - height * height));
    // Narrowed at an end: `narrow` up to `hold` of arc from that end, widening over kWidenMm.
    constexpr double kWidenMm = 10.0;
    auto atEnd = [&](double narrow, double hold, double arcFromEnd) {
      return narrow > 0.0
                 ? narrow + (halfWidthMm - narrow) * smooth01((arcFromEnd - hold) / kWidenMm)
                 : halfWidthMm;
    };
    const double width = std::min(atEnd(profile.startHalfWidthMm, profile.startNarrowMm, at),
                                  atEnd(profile.endHalfWidthMm, profile.endNarrowMm, total - at));
    LayerSample out{lateral - width, std::max(profile.startBaseMm, profile.endBaseMm), 0.0};
    if (floor) {
      const auto [inner, slope] = floor(q);
      out.innerMm = inner, out.slope = slope;
    }
    // Each ramp rises over the floor under the point (the larger base where there is no floor
    // function) by its joint's rise above the floor at the joint: a ramp taken from its joint's
    // floor alone held a link at that floor all along (the clavicle link kept the back plate's
    // lift, 4.6 mm over g, all the way to J2, where the J2 boss, planned on g, stood apart from
    // the strip: the thin J2 walls of every subject).
    double extra = 0.0, extraSlope = 0.0;
    auto ramp = [&](double rise, double t, double length) {
      const double e = rise * (1.0 - smooth01(t));
      if (e > extra) extra = e, extraSlope = length > 0.0 ? rise * smooth01Slope(t) / length : 0.0;
    };
    if (riseStart > 0.0)
      ramp(riseStart, lengthStart > 0.0 ? (at - profile.holdStartMm) / lengthStart : 1.0,
           lengthStart);
    if (riseEnd > 0.0)
      ramp(riseEnd, lengthEnd > 0.0 ? (total - at - profile.holdEndMm) / lengthEnd : 1.0,
           lengthEnd);
    if (extra > 0.0) out.innerMm += extra, out.slope = std::abs(out.slope) + extraSlope;
    return out;
  };
  return {std::move(layer), recipe.str()};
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
