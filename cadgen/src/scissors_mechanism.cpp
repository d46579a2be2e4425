// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/scissors_mechanism.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace exofit::cadgen {

namespace {

using std::numbers::pi;
using Vec = Eigen::Vector3d;

double deg(double rad) { return rad * 180.0 / pi; }

double angleBetween(const Vec& a, const Vec& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

int spine(int n, int k) {
  (void)n;
  return k;
}
int sideB(int n, int k) { return n + k; }      // k = 1..n
int sideD(int n, int k) { return 2 * n + k; }  // k = 1..n

// Rz(θ1)·Rx(θ2)·Rz(θ3) ([C19] eq. 6).
Eigen::Matrix3d endFrame(const ScissorsPose& p) {
  return (Eigen::AngleAxisd(p.theta1Rad, Vec::UnitZ()) *
          Eigen::AngleAxisd(p.theta2Rad, Vec::UnitX()) *
          Eigen::AngleAxisd(p.theta3Rad, Vec::UnitZ()))
      .toRotationMatrix();
}

// The point at arc `s` along the spine great circle of azimuth θ1 (the circle through the base
// axis z and the end axis).
Vec spinePoint(double theta1, double s) {
  return {std::sin(theta1) * std::sin(s), -std::cos(theta1) * std::sin(s), std::cos(s)};
}

// An orthonormal frame carried by a rigid link: from two of its (fixed-angle) directions.
Eigen::Matrix3d linkFrame(const Vec& a, const Vec& b) {
  const Vec n = a.cross(b).normalized();
  Eigen::Matrix3d f;
  f.col(0) = a;
  f.col(1) = n;
  f.col(2) = a.cross(n);
  return f;
}

// The angular features of one part at a pose: cones around joint axes, arcs with a half-width.
struct Cone {
  Vec axis;
  double radius;
  std::string label;
};
struct Arc {
  Vec from, to;
  double halfWidth;
};
struct Features {
  std::vector<Cone> cones;
  std::vector<Arc> arcs;
};

// Angular distance from unit `u` to the great-circle arc from `a` to `b` (< π).
double pointArcDistance(const Vec& u, const Vec& a, const Vec& b) {
  const Vec m = a.cross(b).normalized();
  const Vec p = u - u.dot(m) * m;
  if (p.norm() > 1e-12 && a.cross(p).dot(m) >= 0.0 && p.cross(b).dot(m) >= 0.0)
    return std::asin(std::clamp(std::abs(u.dot(m)), 0.0, 1.0));
  return std::min(angleBetween(u, a), angleBetween(u, b));
}

bool onArc(const Vec& u, const Vec& a, const Vec& b) {
  return angleBetween(a, u) + angleBetween(u, b) <= angleBetween(a, b) + 1e-12;
}

double arcArcDistance(const Arc& x, const Arc& y) {
  const Vec mx = x.from.cross(x.to), my = y.from.cross(y.to);
  const Vec line = mx.cross(my);
  if (line.norm() > 1e-12) {
    const Vec c = line.normalized();
    for (const Vec& q : {c, Vec(-c)})
      if (onArc(q, x.from, x.to) && onArc(q, y.from, y.to)) return 0.0;
  }
  return std::min({pointArcDistance(x.from, y.from, y.to), pointArcDistance(x.to, y.from, y.to),
                   pointArcDistance(y.from, x.from, x.to), pointArcDistance(y.to, x.from, x.to)});
}

// Where a mount's tab sits: half a rhombus side beyond its joint, away from the rhombi. The base
// mount is fixed in the mechanism frame (whose rest θ1 is 0); the end mount moves with the end
// frame Rz(θ1)·Rx(θ2)·Rz(θ3).
Vec mountTab(const ScissorsLayout& l, const ScissorsLink& link, const ScissorsPose& pose) {
  const double a = l.design.alphaRad;
  if (link.layer == 3) return spinePoint(0.0, -0.5 * a);
  return endFrame(pose) * (Eigen::AngleAxisd(0.5 * a, Vec::UnitX()) * Vec::UnitZ());
}

Features featuresOf(const ScissorsLayout& l, int index, const std::vector<Vec>& dirs,
                    const ScissorsPose& pose) {
  const ScissorsLink& link = l.links[std::size_t(index)];
  Features f;
  for (std::size_t k = 0; k < link.joints.size(); ++k) {
    const int j = link.joints[k];
    const bool housing = link.housing[k];
    f.cones.push_back(
        {dirs[std::size_t(j)], housing ? l.design.betaRad : l.pinEndRad,
         fmt::format("{} {}", housing ? "housing" : "pin end", l.joints[std::size_t(j)].name)});
  }
  if (link.mount) {
    const Vec tab = mountTab(l, link, pose);
    f.cones.push_back({tab, l.pinEndRad, "tab"});
    f.arcs.push_back({dirs[std::size_t(link.joints.front())], tab, l.bandHalfWidthRad});
  } else {
    f.arcs.push_back({dirs[std::size_t(link.joints.front())], dirs[std::size_t(link.joints.back())],
                      l.bandHalfWidthRad});
  }
  return f;
}

struct PairClearance {
  double value = std::numeric_limits<double>::infinity();
  std::string what;
};

PairClearance clearanceBetween(const Features& x, const Features& y) {
  PairClearance best;
  auto consider = [&](double v, const std::string& what) {
    if (v < best.value) best = {v, what};
  };
  for (const Cone& a : x.cones) {
    for (const Cone& b : y.cones)
      consider(angleBetween(a.axis, b.axis) - a.radius - b.radius, a.label + " / " + b.label);
    for (const Arc& b : y.arcs)
      consider(pointArcDistance(a.axis, b.from, b.to) - a.radius - b.halfWidth,
               a.label + " / band");
  }
  for (const Arc& a : x.arcs) {
    for (const Cone& b : y.cones)
      consider(pointArcDistance(b.axis, a.from, a.to) - b.radius - a.halfWidth,
               "band / " + b.label);
    for (const Arc& b : y.arcs)
      consider(arcArcDistance(a, b) - a.halfWidth - b.halfWidth, "band / band");
  }
  return best;
}

}  // namespace

double ScissorsLayout::layerInnerRadiusMm(int layer) const {
  return design.innerRadiusMm + layer * (design.layerThicknessMm + design.layerGapMm);
}

double theta2MinFormulaRad(const ScissorsDesign& d) { return 2.0 * d.rhombi * d.betaRad; }

double theta2MaxFormulaRad(const ScissorsDesign& d) {
  // [C19] eq. 24: cos θ2′ = cos α / cos β; θ2max = 2n·θ2′.
  return 2.0 * d.rhombi * std::acos(std::cos(d.alphaRad) / std::cos(d.betaRad));
}

Result<ScissorsLayout> layoutScissors(const ScissorsDesign& d) {
  auto bad = [](std::string m) { return fail(ErrorCode::InvalidParameters, std::move(m)); };
  if (d.rhombi < 1 || d.rhombi > 8) return bad(fmt::format("rhombi n = {} must be 1–8", d.rhombi));
  if (!(d.alphaRad > 0.0)) return bad("link curvature α must be > 0");
  if (!(2.0 * d.alphaRad * d.rhombi < pi))
    return bad(
        fmt::format("2αn = {:.1f}° must stay below 180° ([C19] eq. 23): use a smaller α "
                    "or fewer rhombi",
                    deg(2.0 * d.alphaRad * d.rhombi)));
  if (!(d.betaRad > 0.0)) return bad("intrusive angle β must be > 0");
  if (!(2.0 * d.betaRad < d.alphaRad))
    return bad(
        fmt::format("intrusive angle β = {:.1f}° must be below α/2 = {:.1f}°: housings "
                    "one rhombus side apart would touch in every pose",
                    deg(d.betaRad), deg(0.5 * d.alphaRad)));
  if (!(d.innerRadiusMm > 0.0) || !(d.layerThicknessMm > 0.0) || d.layerGapMm < 0.0)
    return bad("sphere radius and layer thickness must be > 0 and the layer gap ≥ 0");
  ScissorsLayout l;
  l.design = d;
  l.bandHalfWidthRad = d.bandHalfWidthRad > 0.0 ? d.bandHalfWidthRad : 0.5 * d.betaRad;
  l.pinEndRad = d.pinEndRad > 0.0 ? d.pinEndRad : l.bandHalfWidthRad;
  if (l.pinEndRad < l.bandHalfWidthRad || l.bandHalfWidthRad >= d.betaRad)
    return bad("the band half-width must be below β and no wider than the pin end");

  // The bearing: its outer ring in a housing of angular radius β at the smallest housing radius
  // (layer 0), a pin of its bore in a pin end at the smallest pin-end radius (layer 1), its
  // width within a layer less a floor of the requested wall: the seat's floor is a wall of the
  // part (a 1 mm floor failed the 2 mm wall on every link with a housing, 1.01 mm measured).
  const double housingR = l.layerInnerRadiusMm(0) * std::sin(d.betaRad);
  const double pinR = l.layerInnerRadiusMm(1) * std::sin(l.pinEndRad);
  const double maxWidth = d.layerThicknessMm - d.minWallMm;
  if (d.bearing == "auto") {
    const std::optional<Bearing> b = largestFitting(housingR, pinR, maxWidth, d.minWallMm);
    if (!b)
      return bad(
          fmt::format("no catalogue bearing fits a housing of radius {:.1f} mm with a "
                      "{:.1f} mm wall (pin end {:.1f} mm, layer {:.1f} mm): raise the "
                      "sphere radius, β or the layer thickness",
                      housingR, d.minWallMm, pinR, d.layerThicknessMm));
    l.bearing = *b;
  } else {
    Result<Bearing> b = findBearing(d.bearing);
    if (!b) return std::unexpected(b.error());
    if (0.5 * b->outerDiameterMm + d.minWallMm > housingR || 0.5 * b->boreMm + d.minWallMm > pinR ||
        b->widthMm > maxWidth)
      return bad(
          fmt::format("bearing {} ({}×{}×{} mm) does not fit: housing radius {:.1f} mm, "
                      "pin end {:.1f} mm, layer {:.1f} mm, wall {:.1f} mm",
                      b->name, b->boreMm, b->outerDiameterMm, b->widthMm, housingR, pinR,
                      d.layerThicknessMm, d.minWallMm));
    l.bearing = *b;
  }

  const int n = d.rhombi;
  for (int k = 0; k <= n; ++k) l.joints.push_back({fmt::format("P{}", k)});
  for (int k = 1; k <= n; ++k) l.joints.push_back({fmt::format("B{}", k)});
  for (int k = 1; k <= n; ++k) l.joints.push_back({fmt::format("D{}", k)});
  // Links of the "up" family (A→B1, Dk→Pk→Bk+1, Dn→Pn) lie on layer 1, the "down" family
  // (A→D1, Bk→Pk→Dk+1, Bn→Pn) on layer 2, so crossing links never touch. Housings: every spine
  // joint on layer 1 (the folding contact Pk−1/Pk, θ2min = 2nβ), side joints of odd rhombi on
  // layer 1 and of even rhombi on layer 2 (the stretching contact Bk/Dk, eq. 24), so that side
  // joints of neighbouring rhombi, which come closer than the spine joints when folding, never
  // share a layer.
  auto sideLayer = [](int k) { return k % 2 == 1 ? 1 : 2; };
  auto add = [&](int layer, std::vector<int> joints) {
    ScissorsLink link;
    link.layer = layer;
    link.joints = joints;
    std::string name = "ssm_link";
    for (int j : joints) {
      const std::string& jn = l.joints[std::size_t(j)].name;
      const bool isSpine = jn[0] == 'P';
      const int k = std::stoi(jn.substr(1));
      link.housing.push_back(isSpine ? layer == 1 : sideLayer(k) == layer);
    }
    name += "_" + l.joints[std::size_t(joints.front())].name + "_" +
            l.joints[std::size_t(joints.back())].name;
    link.name = name;
    l.links.push_back(link);
  };
  add(1, {spine(n, 0), sideB(n, 1)});
  add(2, {spine(n, 0), sideD(n, 1)});
  for (int k = 1; k < n; ++k) {
    add(2, {sideB(n, k), spine(n, k), sideD(n, k + 1)});
    add(1, {sideD(n, k), spine(n, k), sideB(n, k + 1)});
  }
  add(2, {sideB(n, n), spine(n, n)});
  add(1, {sideD(n, n), spine(n, n)});
  ScissorsLink base{"ssm_base_mount", 3, {spine(n, 0)}, {true}, true};
  ScissorsLink end{"ssm_end_mount", 0, {spine(n, n)}, {true}, true};
  l.links.push_back(base);
  l.links.push_back(end);
  return l;
}

std::vector<Vec> jointDirections(const ScissorsLayout& l, const ScissorsPose& pose) {
  const int n = l.design.rhombi;
  const double delta = pose.theta2Rad / n;
  // Half the rhombus's other diagonal from the spherical right triangle: cos α = cos(δ/2)·cos h.
  const double h =
      std::acos(std::clamp(std::cos(l.design.alphaRad) / std::cos(0.5 * delta), -1.0, 1.0));
  const Vec m(std::cos(pose.theta1Rad), std::sin(pose.theta1Rad), 0.0);
  std::vector<Vec> dirs(std::size_t(3 * n + 1));
  for (int k = 0; k <= n; ++k)
    dirs[std::size_t(spine(n, k))] = spinePoint(pose.theta1Rad, k * delta);
  for (int k = 1; k <= n; ++k) {
    const Vec c = spinePoint(pose.theta1Rad, (k - 0.5) * delta);
    dirs[std::size_t(sideB(n, k))] = (std::cos(h) * c + std::sin(h) * m).normalized();
    dirs[std::size_t(sideD(n, k))] = (std::cos(h) * c - std::sin(h) * m).normalized();
  }
  return dirs;
}

Eigen::Matrix3d linkMotion(const ScissorsLayout& l, int index, const ScissorsPose& from,
                           const ScissorsPose& to) {
  const ScissorsLink& link = l.links[std::size_t(index)];
  if (link.mount)
    return link.layer == 3 ? Eigen::Matrix3d::Identity()
                           : Eigen::Matrix3d(endFrame(to) * endFrame(from).transpose());
  const std::vector<Vec> a = jointDirections(l, from), b = jointDirections(l, to);
  const std::size_t first = std::size_t(link.joints.front()),
                    last = std::size_t(link.joints.back());
  return linkFrame(b[first], b[last]) * linkFrame(a[first], a[last]).transpose();
}

ScissorsClearance angularClearance(const ScissorsLayout& l, const ScissorsPose& pose) {
  const std::vector<Vec> dirs = jointDirections(l, pose);
  std::vector<Features> features;
  for (std::size_t i = 0; i < l.links.size(); ++i)
    features.push_back(featuresOf(l, int(i), dirs, pose));
  ScissorsClearance out{std::numeric_limits<double>::infinity(), ""};
  for (std::size_t i = 0; i < l.links.size(); ++i)
    for (std::size_t j = i + 1; j < l.links.size(); ++j) {
      if (l.links[i].layer != l.links[j].layer) continue;
      const PairClearance c = clearanceBetween(features[i], features[j]);
      if (c.value < out.clearanceRad)
        out = {c.value, fmt::format("{} / {} ({})", l.links[i].name, l.links[j].name, c.what)};
    }
  return out;
}

double angularDistanceToParts(const ScissorsLayout& l, const ScissorsPose& pose, const Vec& u) {
  const std::vector<Vec> dirs = jointDirections(l, pose);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < l.links.size(); ++i) {
    const Features f = featuresOf(l, int(i), dirs, pose);
    for (const Cone& c : f.cones) best = std::min(best, angleBetween(u, c.axis) - c.radius);
    for (const Arc& a : f.arcs)
      best = std::min(best, pointArcDistance(u, a.from, a.to) - a.halfWidth);
  }
  return best;
}

ScissorsReport analyticContacts(const ScissorsLayout& l, const ScissorsPose& start,
                                double tolerance) {
  ScissorsReport r;
  r.rhombi = l.design.rhombi;
  r.alphaDeg = deg(l.design.alphaRad);
  r.betaDeg = deg(l.design.betaRad);
  r.sphereRadiusMm = l.design.innerRadiusMm;
  r.theta2MinFormulaDeg = deg(theta2MinFormulaRad(l.design));
  r.theta2MaxFormulaDeg = deg(theta2MaxFormulaRad(l.design));
  r.method = "analytic";
  auto clearanceAt = [&](double theta2) {
    ScissorsPose p = start;
    p.theta2Rad = theta2;
    return angularClearance(l, p);
  };
  if (clearanceAt(start.theta2Rad).clearanceRad <= 0.0) return r;
  const double step = 0.25 * pi / 180.0;
  const double top = 2.0 * l.design.alphaRad * l.design.rhombi;
  for (int direction : {-1, +1}) {
    double inside = start.theta2Rad, outside = inside;
    bool found = false;
    while (true) {
      outside = inside + direction * step;
      if (outside <= 1e-6 || outside >= top - 1e-9) break;
      if (clearanceAt(outside).clearanceRad <= 0.0) {
        found = true;
        break;
      }
      inside = outside;
    }
    if (!found) continue;
    while (std::abs(outside - inside) > tolerance) {
      const double mid = 0.5 * (inside + outside);
      (clearanceAt(mid).clearanceRad <= 0.0 ? outside : inside) = mid;
    }
    const std::string pair = clearanceAt(outside).pair;
    if (direction < 0) {
      r.theta2MinContactDeg = deg(0.5 * (inside + outside));
      r.minContactPair = pair;
    } else {
      r.theta2MaxContactDeg = deg(0.5 * (inside + outside));
      r.maxContactPair = pair;
    }
  }
  return r;
}

DistanceFunction linkDistance(const ScissorsLayout& l, int index, const ScissorsPose& pose) {
  const ScissorsLink& link = l.links[std::size_t(index)];
  const Features f = featuresOf(l, index, jointDirections(l, pose), pose);
  const double inner = l.layerInnerRadiusMm(link.layer);
  const double s = l.design.layerThicknessMm;
  const std::vector<BoreRecord> bores = linkBores(l, index, pose);
  const bool hasTab = link.mount;
  const Vec tab = hasTab ? f.cones.back().axis : Vec::Zero();
  return [f, inner, s, bores, hasTab, tab](const Vec& p) {
    const double rho = p.norm();
    const double shell = layerDistance(rho, inner, s);
    double outline = std::numeric_limits<double>::infinity();
    for (const Cone& c : f.cones)
      outline = uniteRound(outline, coneDistance(p, Vec::Zero(), c.axis, c.radius), 1.0);
    for (const Arc& a : f.arcs) {
      const Vec m = a.from.cross(a.to).normalized();
      const double lat = rho > 1e-9 ? std::asin(std::clamp(m.dot(p) / rho, -1.0, 1.0)) : 0.0;
      const double band =
          rho * std::sin(std::clamp(std::abs(lat) - a.halfWidth, -0.5 * pi, 0.5 * pi));
      const double wedge = std::max(-(m.cross(a.from)).dot(p), -(a.to.cross(m)).dot(p));
      outline = uniteRound(outline, std::max(band, wedge), 1.0);
    }
    double solid = intersectRound(shell, outline, 0.5);
    for (const BoreRecord& b : bores) {
      const double z0 = b.kind == "bearing_seat" ? inner + s - b.depthMm : inner - 1.0;
      solid = subtract(solid, cappedCylinderDistance(p, Vec::Zero(), b.axis.direction,
                                                     0.5 * b.diameterMm, z0, inner + s + 1.0));
    }
    if (hasTab)
      solid = subtract(
          solid, cappedCylinderDistance(p, Vec::Zero(), tab, 1.6, inner - 1.0, inner + s + 1.0));
    return solid;
  };
}

std::vector<BoreRecord> linkBores(const ScissorsLayout& l, int index, const ScissorsPose& pose) {
  const ScissorsLink& link = l.links[std::size_t(index)];
  const std::vector<Vec> dirs = jointDirections(l, pose);
  std::vector<BoreRecord> out;
  for (std::size_t k = 0; k < link.joints.size(); ++k) {
    const std::size_t j = std::size_t(link.joints[k]);
    Axis axis;
    axis.pointMm = Vec::Zero();
    axis.direction = dirs[j];
    const std::string joint = "ssm_" + l.joints[j].name;
    if (link.housing[k]) {
      out.push_back({joint, "bearing_seat", std::string(l.bearing.name),
                     seatDiameterMm(l.bearing, l.design.bores), l.bearing.widthMm, axis});
      out.push_back({joint, "shaft_clearance", std::string(l.bearing.name),
                     clearanceHoleDiameterMm(l.bearing, l.design.bores), l.design.layerThicknessMm,
                     axis});
    } else {
      out.push_back({joint, "pin", std::string(l.bearing.name),
                     pinHoleDiameterMm(l.bearing, l.design.bores), l.design.layerThicknessMm,
                     axis});
    }
  }
  return out;
}

Eigen::AlignedBox3d linkBounds(const ScissorsLayout& l, int index, const ScissorsPose& pose) {
  const ScissorsLink& link = l.links[std::size_t(index)];
  const Features f = featuresOf(l, index, jointDirections(l, pose), pose);
  const double outer = l.layerInnerRadiusMm(link.layer) + l.design.layerThicknessMm;
  double spread = 0.0;
  Eigen::AlignedBox3d box;
  for (const Cone& c : f.cones) {
    spread = std::max(spread, c.radius);
    box.extend(outer * c.axis);
    box.extend(0.9 * l.layerInnerRadiusMm(link.layer) * c.axis);
  }
  for (const Arc& a : f.arcs) {
    const double theta = angleBetween(a.from, a.to);
    for (int i = 0; i <= 16 && theta > 1e-9; ++i) {
      const double t = i / 16.0;
      const Vec u =
          (std::sin((1 - t) * theta) * a.from + std::sin(t * theta) * a.to) / std::sin(theta);
      box.extend(outer * u.normalized());
      box.extend(0.9 * l.layerInnerRadiusMm(link.layer) * u.normalized());
    }
  }
  const double margin = outer * std::sin(spread) + 2.0;
  box.min().array() -= margin;
  box.max().array() += margin;
  return box;
}

}  // namespace exofit::cadgen
