// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/exoskeleton_parts.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <numbers>
#include <optional>

#include "exofit/cadgen/offset_shell.h"
#include "exofit/cadgen/scissors_parts.h"
#include "exofit/cadgen/sliding_ring.h"
#include "joint_stack.h"
#include "part_model.h"

namespace exofit::cadgen {

namespace {

using namespace detail;
using std::numbers::pi;

Vec perpendicular(const Vec& v, const Vec& axis) { return (v - v.dot(axis) * axis).normalized(); }

// Distance of `p` from the line through `axisPoint` along the unit `axisDir`.
double radialDistance(const Vec& p, const Vec& axisPoint, const Vec& axisDir) {
  const Vec v = p - axisPoint;
  return (v - v.dot(axisDir) * axisDir).norm();
}

// The outermost skin point on the ray from far along `out` back toward `p`.
std::optional<Vec> skinAlong(const SkinSurface& skin, const Vec& p, const Vec& out) {
  const Vec origin = p + 400.0 * out;
  const std::optional<double> hit = skin.rayHitMm(origin, -out);
  if (!hit) return std::nullopt;
  return origin - *hit * out;
}

// The skin nearest to `p` on the line through it along `out`: from a point inside the skin the
// first crossing outward, from one outside the first crossing inward. On a limb this is the
// limb's own skin: skinAlong's outermost point from 400 mm out is the torso's wherever the torso
// lies beyond the limb along `out` (subject_c's flexed forearm points back at its chest, and its
// forearm cuff came out with a second band, on the chest).
std::optional<Vec> limbSkinAlong(const SkinSurface& skin, const Vec& p, const Vec& out) {
  if (skin.signedDistanceMm(p) < 0.0) {
    if (const std::optional<double> hit = skin.rayHitMm(p, out)) return p + *hit * out;
  } else if (const std::optional<double> hit = skin.rayHitMm(p, -out)) {
    return p - *hit * out;
  }
  return skinAlong(skin, p, out);
}

using SkinAlongFn = std::optional<Vec> (*)(const SkinSurface&, const Vec&, const Vec&);

// Points on the skin along the straight line a → b, each pushed out along `out`.
std::vector<Vec> straightSkinPath(const SkinSurface& skin, const Vec& a, const Vec& b,
                                  const Vec& out, SkinAlongFn onSkin = skinAlong,
                                  int samples = 20) {
  std::vector<Vec> path{a};
  for (int i = 1; i < samples; ++i) {
    const Vec q = a + (b - a) * (double(i) / samples);
    if (const auto s = onSkin(skin, q, out)) path.push_back(*s);
  }
  path.push_back(b);
  return path;
}

// 2-D rounded rectangle of half sizes (hx, hy) and corner radius rc.
double roundedRect(double x, double y, double hx, double hy, double rc) {
  const double qx = std::abs(x) - (hx - rc), qy = std::abs(y) - (hy - rc);
  return std::hypot(std::max(qx, 0.0), std::max(qy, 0.0)) + std::min(std::max(qx, qy), 0.0) - rc;
}

KeyedDistance boxCut(const Vec& centre, const Vec& a, const Vec& b, const Vec& c, const Vec& half) {
  Eigen::Matrix3d axes;
  axes.col(0) = a;
  axes.col(1) = b;
  axes.col(2) = c;
  return {[=](const Vec& p) { return boxDistance(p, centre, axes, half); },
          Recipe("box").add(centre, a, b, c, half).str()};
}

// A piece of the A3 ring, with every field of the ring's design in its recipe (a field added to
// the design must be added here: the size tells).
static_assert(sizeof(SlidingRingDesign) == 3 * sizeof(Vec) + 12 * sizeof(double),
              "SlidingRingDesign changed: put the new field in ringPiece's recipe");
KeyedDistance ringPiece(const SlidingRingDesign& d, RingPiece piece) {
  Recipe recipe("ring piece");
  recipe.add(double(static_cast<int>(piece)), d.centreMm, d.axis, d.splitNormal, d.innerRadiusMm,
             d.innerThicknessMm, d.outerThicknessMm, d.runningClearanceMm, d.outerWidthMm);
  recipe.add(d.lugLengthMm, d.lugThicknessMm, d.ribHeightMm, d.ribWidthMm, d.splitGapMm,
             d.boltHoleMm, d.edgeRadiusMm);
  return {ringPieceDistance(d, piece), recipe.str()};
}

// The outward skin normal at skin point `p` (central differences of the signed distance just
// outside the skin); `fallback` where the difference vanishes.
Vec skinNormal(const SkinSurface& skin, const Vec& p, const Vec& fallback) {
  const Vec q = p + 1.0 * fallback;
  const double h = 0.5;
  Vec g;
  for (int k = 0; k < 3; ++k)
    g[k] =
        skin.signedDistanceMm(q + h * Vec::Unit(k)) - skin.signedDistanceMm(q - h * Vec::Unit(k));
  return g.norm() > 1e-9 ? Vec(g.normalized()) : fallback;
}

// A C-shaped band around a limb axis, drawn on the skin: axial window, angular coverage
// centred on `centreDir`, corners rounded; only on skin within `limbRadiusMm` of the axis, so
// that the slab and wedge do not also take in another body part that crosses them (the chest,
// for a forearm flexed toward it).
KeyedLayer bandLayer(const Vec& axisPoint, const Vec& axisDir, const Vec& centreDir, double widthMm,
                     double coverageRad, double innerMm, double limbRadiusMm) {
  return {[=](const Vec& q, const Vec&) {
            const double axial = std::abs((q - axisPoint).dot(axisDir)) - 0.5 * widthMm;
            const double around =
                wedgeDistance(q, axisPoint, axisDir, centreDir, 0.5 * coverageRad);
            const double radial = radialDistance(q, axisPoint, axisDir) - limbRadiusMm;
            return LayerSample{std::max(intersectRound(axial, around, 6.0), radial), innerMm};
          },
          Recipe("band")
              .add(axisPoint, axisDir, centreDir, widthMm, coverageRad, innerMm, limbRadiusMm)
              .str()};
}

// Strap slots near both ends of a C-band: through the band, along the limb axis. The web between
// a slot and the band's end is `webMm` of skin arc: a fixed angle from the end left 1.25 mm on
// the flat side of subject_a's wrist, where the skin is 20 mm from the axis.
// Each side wall of a slot contains the limb axis's direction and the skin's normal at that
// wall's own rim, so it is square to the band there; one box along the normal at the slot's
// middle met the band obliquely wherever the band curves under the slot (the corner of a
// wrist's cross-section: 2.62 mm at a slot's rim on subject_b's bracelet). A hole in the band's
// outline taken at the footprint, tried, distorts where the skin's curvature radius is below the
// band's height (2.78 mm on subject_a's bracelet, at a corner of the wrist).
void addBandSlots(PartModel& part, const SkinSurface& skin, const Vec& axisPoint,
                  const Vec& axisDir, const Vec& centreDir, double widthMm, double coverageRad,
                  const DeviceDimensions& dims, double webMm) {
  const Vec side = axisDir.cross(centreDir);
  const double end = 0.5 * coverageRad;
  const double length = std::min(dims.slotLengthMm, widthMm - 2.0 * webMm);
  if (length <= 4.0) return;
  auto towards = [&](double angle) {
    return Vec(std::cos(angle) * centreDir + std::sin(angle) * side);
  };
  for (double s : {-1.0, 1.0}) {
    const char* which = s < 0 ? "first" : "second";
    const std::optional<Vec> rim = limbSkinAlong(skin, axisPoint, towards(s * end));
    if (!rim) {
      part.notes.push_back(fmt::format("no {} strap slot: no skin at the band's end", which));
      continue;
    }
    const double rho = radialDistance(*rim, axisPoint, axisDir);
    const double at = rho > 1.0 ? end - (webMm + 0.5 * dims.slotWidthMm) / rho : 0.0;
    if (at <= 0.0) {
      part.notes.push_back(fmt::format(
          "no {} strap slot: the skin at the band's end is {:.1f} mm from the axis, too "
          "little arc for a slot and its web",
          which, rho));
      continue;
    }
    const std::optional<Vec> p = limbSkinAlong(skin, axisPoint, towards(s * at));
    if (!p) {
      part.notes.push_back(fmt::format("no {} strap slot: no skin under it", which));
      continue;
    }
    const Vec normal = skinNormal(skin, *p, towards(s * at));
    const double rhoP = std::max(1.0, radialDistance(*p, axisPoint, axisDir));
    // The two walls: planes through the rim points half a slot's width either side.
    std::vector<std::pair<Vec, Vec>> walls;  // point on the wall, normal into the slot
    for (double e : {-1.0, 1.0}) {
      const double angle = s * at + e * 0.5 * dims.slotWidthMm / rhoP;
      const std::optional<Vec> w = limbSkinAlong(skin, axisPoint, towards(angle));
      if (!w) break;
      Vec m = axisDir.cross(skinNormal(skin, *w, towards(angle))).normalized();
      if ((*p - *w).dot(m) < 0.0) m = -m;
      walls.emplace_back(*w, m);
    }
    if (walls.size() != 2) {
      part.notes.push_back(fmt::format("no {} strap slot: no skin under one of its walls", which));
      continue;
    }
    part.notes.push_back(fmt::format(
        "{} strap slot {:.0f} × {:.0f} mm at ({:.1f}, {:.1f}, {:.1f}) mm, {:.0f}° from the band's "
        "middle",
        which, length, dims.slotWidthMm, p->x(), p->y(), p->z(), s * at * 180.0 / pi));
    const Vec along = (axisDir - axisDir.dot(normal) * normal).normalized();
    const Vec centre = *p;
    const double halfLength = 0.5 * length, reach = 20.0;
    Recipe recipe("strap slot");
    recipe.add(centre, along, normal, halfLength, reach);
    for (const auto& [w, m] : walls) recipe.add(w, m);
    part.cuts.push_back({{[=](const Vec& x) {
                            const Vec v = x - centre;
                            double inside = std::max(std::abs(v.dot(along)) - halfLength,
                                                     std::abs(v.dot(normal)) - reach);
                            for (const auto& [w, m] : walls)
                              inside = std::max(inside, -(x - w).dot(m));
                            return inside;
                          },
                          recipe.str()}});
  }
}

std::vector<Vec> bandSkinPoints(const SkinSurface& skin, const Vec& axisPoint, const Vec& axisDir,
                                const Vec& centreDir, double widthMm) {
  std::vector<Vec> pts;
  const Vec side = axisDir.cross(centreDir);
  for (double z : {-0.5 * widthMm, 0.0, 0.5 * widthMm})
    for (int k = 0; k < 24; ++k) {
      const double a = 2.0 * pi * k / 24.0;
      const Vec dir = std::cos(a) * centreDir + std::sin(a) * side;
      if (const auto p = limbSkinAlong(skin, axisPoint + z * axisDir, dir)) pts.push_back(*p);
    }
  return pts;
}

// A band goes round its limb only if its axis runs inside the limb: a note (a failure, "FIT:")
// when the axis point lies less than a third of the limb's mean radius inside the skin, where a
// landmark on the axis (P8 for the wrist) is off the limb's centre.
std::optional<std::string> offCentreNote(const SkinSurface& skin, const std::string& what,
                                         const std::vector<Vec>& skinPoints, const Vec& axisPoint,
                                         const Vec& axisDir, const std::string& landmarks) {
  if (skinPoints.empty())
    return fmt::format("FIT: no skin around the {}'s axis; check {}", what, landmarks);
  double mean = 0.0;
  for (const Vec& p : skinPoints) mean += radialDistance(p, axisPoint, axisDir);
  mean /= double(skinPoints.size());
  const double depth = -skin.signedDistanceMm(axisPoint);
  if (depth >= mean / 3.0) return std::nullopt;
  return fmt::format(
      "FIT: the {}'s axis runs {:.1f} mm {} the skin where the limb is {:.0f} mm in mean radius: "
      "{} off the limb's centre, so the {} does not go round the limb; check them (exofit "
      "landmarks --debug) or override them",
      what, std::abs(depth), depth >= 0.0 ? "inside" : "outside", mean, landmarks, what);
}

// The band's reach from its axis: the farthest of its skin points, plus a margin for the skin
// between the sampled directions.
double limbRadiusOf(const std::vector<Vec>& skinPoints, const Vec& axisPoint, const Vec& axisDir) {
  double r = 0.0;
  for (const Vec& p : skinPoints) r = std::max(r, radialDistance(p, axisPoint, axisDir));
  return r + 15.0;
}

// The centre of the limb's cross-section in the plane through `p` normal to `axisDir`: the area
// centroid of the polygon of first skin crossings of 48 rays in that plane from a point inside
// the limb, repeated until it settles. A cuff is a passive band (the spec's "bracelet cuff
// around the forearm at P8", no joint axis): it goes round the limb where the limb is. The
// point from the landmarks can lie off the limb's centre, or outside the limb, where the scan
// lost part of the wrist (subject_a: 6.2 mm inside a 22 mm forearm, subject_c: 6.1 mm outside
// it), and a band coaxial with it then covers one side of the limb only. Empty when no point
// inside the limb is found near `p`, a ray finds no skin, the centre does not settle in 8
// rounds or the settled section runs into another body part.
std::optional<Vec> limbSectionCentre(const SkinSurface& skin, const Vec& p, const Vec& axisDir,
                                     const Vec& ref) {
  const Vec u = perpendicular(ref, axisDir), v = axisDir.cross(u);
  Vec c = p;
  if (skin.signedDistanceMm(c) > -2.0) {
    // Step over the nearest skin, in the section's plane, to a few mm inside it.
    const Vec q = skin.closestPointMm(c);
    Vec in = skin.signedDistanceMm(c) > 0.0 ? Vec(q - c) : Vec(c - q);
    in -= in.dot(axisDir) * axisDir;
    if (in.norm() < 1e-9) return std::nullopt;
    c = q + 5.0 * in.normalized();
    if (skin.signedDistanceMm(c) > -1.0) return std::nullopt;
  }
  constexpr int kRays = 48;
  bool leftTheLimb = false;
  for (int round = 0; round < 8; ++round) {
    std::array<Eigen::Vector2d, kRays> ring;
    for (int k = 0; k < kRays; ++k) {
      const double a = 2.0 * pi * k / kRays;
      const Vec dir = std::cos(a) * u + std::sin(a) * v;
      const std::optional<double> hit = skin.rayHitMm(c, dir);
      if (!hit) return std::nullopt;
      ring[std::size_t(k)] = *hit * Eigen::Vector2d(std::cos(a), std::sin(a));
    }
    // A ray from the settled centre that runs far beyond the others has left the limb (into
    // another body part where the skin of the two meets): no section of this limb alone here.
    // (From the first, off-centre points the rays of one limb differ by more: 32 against a
    // median of 12 mm on a female_p95 wrist.)
    std::array<double, kRays> reach;
    for (int k = 0; k < kRays; ++k) reach[std::size_t(k)] = ring[std::size_t(k)].norm();
    std::nth_element(reach.begin(), reach.begin() + kRays / 2, reach.end());
    const double median = reach[kRays / 2];
    leftTheLimb = std::any_of(ring.begin(), ring.end(),
                              [&](const Eigen::Vector2d& s) { return s.norm() > 2.5 * median; });
    double area = 0.0;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (int k = 0; k < kRays; ++k) {
      const Eigen::Vector2d& s = ring[std::size_t(k)];
      const Eigen::Vector2d& t = ring[std::size_t((k + 1) % kRays)];
      const double cross = s.x() * t.y() - s.y() * t.x();
      area += cross;
      centroid += cross * (s + t);
    }
    if (area <= 1e-9) return std::nullopt;
    centroid /= 3.0 * area;
    const Vec next = c + centroid.x() * u + centroid.y() * v;
    if (skin.signedDistanceMm(next) >= 0.0) return std::nullopt;
    if (centroid.norm() < 0.25) return leftTheLimb ? std::nullopt : std::optional<Vec>(c);
    c = next;
  }
  return std::nullopt;  // not settled
}

// A cuff's centre: the limb's section centre near `nominal` (see limbSectionCentre), with a
// note when it moves the cuff off the landmarks' line by more than a few mm.
Vec centreOnLimb(const SkinSurface& skin, const Vec& nominal, const Vec& axisDir, const Vec& ref,
                 const std::string& what, std::vector<std::string>& notes) {
  const std::optional<Vec> c = limbSectionCentre(skin, nominal, axisDir, ref);
  if (!c) return nominal;
  const double shift = (*c - nominal).norm();
  if (shift > 3.0)
    notes.push_back(fmt::format(
        "the {} is centred on the limb's cross-section, {:.1f} mm from the line of the landmarks "
        "(elbow and wrist centres), which runs off the limb's centre there",
        what, shift));
  return *c;
}

struct Context {
  const SkinSurface& skin;
  const PartLayout& layout;
  const CadgenOptions& o;
  BodyDirections body;
  double g, w;
};

// The wall as modelled: w plus the meshing allowance.
double modelledWall(const Context& c) { return modelledWallMm(c.w, c.o.voxelMm); }

// The back plate's outline at a footprint (mm, < 0 on the plate): a rounded rectangle in the
// lateral–superior plane around where A1 leaves the back, on the back only.
KeyedDistance backPlateRegion(const Context& c, const Vec& b0) {
  const DeviceDimensions& d = c.o.dimensions;
  const Vec L = c.body.lateral, S = c.body.superior, A = c.body.anterior;
  const double hx = 0.5 * d.backPlateWidthMm, hy = 0.5 * d.backPlateHeightMm,
               rc = d.backPlateCornerMm;
  return {[=](const Vec& q) {
            const Vec v = q - b0;
            return std::max(roundedRect(v.dot(L), v.dot(S), hx, hy, rc), v.dot(A) - 60.0);
          },
          Recipe("back plate outline").add(b0, L, S, A, hx, hy, rc).str()};
}

// The floor of a link: the skin at g, raised over the back plate to clear its outer surface by
// the running gap, with a smooth step of slope ≤ 0.8 off the plate's outline.
KeyedFloor linkFloor(const Context& c, const KeyedDistance& keyedPlate) {
  const double g = c.g;
  const double lift = modelledWall(c) + c.o.runningGapMm;
  const double margin = 1.0, length = 1.5 * lift / 0.8;
  const DistanceFunction plate = keyedPlate.fn;
  return {[=](const Vec& q) {
            const double t = (plate(q) - margin) / length;
            return std::pair<double, double>{g + lift * (1.0 - smooth01(t)),
                                             lift * smooth01Slope(t) / length};
          },
          Recipe("link floor").add(keyedPlate.recipe, g, lift, margin, length).str()};
}

// Half-width of a link's strip: wider than the bosses, so that a proximal boss's underside (at
// mid-layer) lies within the strip even where its axis leaves the skin obliquely.
double stripHalfWidth(const JointStack& j, const CadgenOptions& o) {
  return j.bossRadiusMm + modelledWallMm(o.thicknessMm, o.voxelMm) + 1.0;
}

// Arc the distal part's strip keeps at its joint's height before it may descend: beyond the
// proximal boss, its fillet and the running gap.
double holdOver(const JointStack& j, const CadgenOptions& o) {
  return j.bossRadiusMm + 2.0 + o.runningGapMm + 2.0;
}

// A strip that leaves a distal boss starts inside the boss (R − 1) and widens beyond it: the
// boss is whole, and a flange R + w + 1 wide around it followed the skin; where the skin rises
// beside the boss (the back beside subject_a's J2) the flange stood up along the boss's side as
// a fin, 2.13 mm at its crest.
LinkProfile leavingDistalBoss(LinkProfile p, const JointStack& j) {
  p.startHalfWidthMm = j.bossRadiusMm - 1.0;
  p.startNarrowMm = j.bossRadiusMm;
  return p;
}

// A strip that reaches a proximal boss holds the boss's underside (in the strip's wall) and its
// rim's round beyond it, no more: the wider flange curled up with the skin beyond the boss (a
// crest of 1.93 mm beyond J2 on the clavicle link of a female_p5 mannequin's simulated scan).
LinkProfile reachingProximalBoss(LinkProfile p, const JointStack& j, const Context& c) {
  p.endHalfWidthMm = j.bossRadiusMm + 0.5 * modelledWall(c) + 0.5;
  p.endNarrowMm = j.bossRadiusMm;
  return p;
}

Result<PartModel> backPlate(const Context& c, const JointStack& j1) {
  PartModel part{.name = "back_plate", .role = "back_plate"};
  const DeviceDimensions& d = c.o.dimensions;
  const Vec b0 = j1.station.pointMm, L = c.body.lateral, S = c.body.superior, A = c.body.anterior;
  const double hx = 0.5 * d.backPlateWidthMm, hy = 0.5 * d.backPlateHeightMm;
  const double g = c.g;
  const KeyedDistance keyedRegion = backPlateRegion(c, b0);
  const DistanceFunction region = keyedRegion.fn;
  part.layers.push_back({[=](const Vec& q, const Vec&) {
                           return LayerSample{region(q), g};
                         },
                         Recipe("outline at g").add(keyedRegion.recipe, g).str()});
  addProximalBoss(part, j1, c.o);
  for (double s : {-1.0, 1.0}) {
    const Vec at = b0 + s * (hx - 14.0) * L;
    const auto p = skinAlong(c.skin, at + 100.0 * A, -A);
    if (!p) continue;
    // Through the plate along the skin's normal there (as the band slots): cut along A where the
    // back curves away, the slot's walls met the plate obliquely (2.25 mm at its ends, 0.5 mm
    // voxel, subject_a).
    const Vec normal = skinNormal(c.skin, *p, -A);
    const Vec across = (L - L.dot(normal) * normal).normalized();
    part.cuts.push_back({boxCut(*p, across, normal.cross(across), normal,
                                Vec(0.5 * d.slotWidthMm, 0.5 * d.slotLengthMm, 25.0))});
  }
  part.boundsMm = boxAround({b0 + hx * L + hy * S, b0 - hx * L - hy * S, b0 + hx * L - hy * S,
                             b0 - hx * L + hy * S, b0 + (j1.proximalTo + 3.0) * j1.station.outward},
                            70.0);
  part.skinFitted = true;
  part.notes.push_back(
      fmt::format("J1 boss on A1 where it leaves the back at ({:.1f}, {:.1f}, "
                  "{:.1f}) mm",
                  b0.x(), b0.y(), b0.z()));
  return part;
}

PartModel linkBetween(const Context& c, std::string name, const JointStack& from,
                      const JointStack& to, std::vector<Vec> path, const KeyedFloor& floor) {
  PartModel part{.name = name, .role = name};
  const double layer = from.distalLayerMm;
  const LinkProfile profile{.startMm = layer,
                            .endMm = to.proximalLayerMm,
                            .startBaseMm = floor.fn(from.station.pointMm).first,
                            .endBaseMm = floor.fn(to.station.pointMm).first,
                            .holdStartMm = holdOver(from, c.o)};
  part.layers.push_back(
      pathLayer(path, std::max(stripHalfWidth(from, c.o), stripHalfWidth(to, c.o)),
                reachingProximalBoss(leavingDistalBoss(profile, from), to, c), floor));
  addDistalBoss(part, from, c.o);
  addProximalBoss(part, to, c.o);
  std::vector<Vec> ext = path;
  ext.push_back(from.station.pointMm + from.distalTo * from.station.outward);
  ext.push_back(to.station.pointMm + to.proximalTo * to.station.outward);
  part.boundsMm =
      boxAround(ext, from.bossRadiusMm + std::max(layer, to.proximalLayerMm) + c.w + 6.0);
  part.skinFitted = true;
  return part;
}

Result<std::vector<PartModel>> serialParts(const Context& c) {
  const PartLayout& l = c.layout;
  const Vec A = c.body.anterior, L = c.body.lateral;
  const Vec gh = l.joints.ghMm, elbow = l.joints.elbowMm, wrist = l.joints.wristMm;
  const Vec a3 = (elbow - gh).dot(l.axes.a3.direction) >= 0
                     ? l.axes.a3.direction.normalized()
                     : Vec(-l.axes.a3.direction.normalized());
  if (!(l.upperArmHalfThicknessMm > 0.0))
    return fail(ErrorCode::InvalidParameters,
                "the upper-arm half-thickness t is missing or zero; the A3 ring needs it");

  auto station = [&](const Axis& axis, const Vec& hint, const char* name) {
    return stationOnAxis(c.skin, axis, hint, name);
  };
  Result<Station> s1 = station(l.axes.a1, -A, "A1");
  Result<Station> s2 = station(l.axes.a2, -A, "A2");
  Result<Station> s4 = station(l.axes.a4, L, "A4");
  Result<Station> s5 = station(l.axes.a5, L, "A5");
  for (const Result<Station>* s : {&s1, &s2, &s4, &s5})
    if (!*s) return std::unexpected(s->error());

  // Every link follows the skin at g between its joints (raised only where it passes over the
  // back plate); the proximal part's boss of each joint stands on that floor and the distal
  // part climbs over it.
  const KeyedFloor floor = linkFloor(c, backPlateRegion(c, s1->pointMm));
  const JointStack j1 = planJoint(c.skin, "J1", *s1, c.g, c.o);
  const JointStack j2 = planJoint(c.skin, "J2", *s2, floor.fn(s2->pointMm).first, c.o);
  const JointStack j4 = planJoint(c.skin, "J4", *s4, floor.fn(s4->pointMm).first, c.o);
  const JointStack j5 = planJoint(c.skin, "J5", *s5, floor.fn(s5->pointMm).first, c.o);

  std::vector<PartModel> parts;
  Result<PartModel> plate = backPlate(c, j1);
  if (!plate) return std::unexpected(plate.error());
  parts.push_back(std::move(*plate));

  parts.push_back(linkBetween(c, "clavicle_link", j1, j2,
                              straightSkinPath(c.skin, s1->pointMm, s2->pointMm, -A), floor));
  parts.push_back(linkBetween(c, "shoulder_link", j2, j4,
                              skinPath(c.skin, s2->pointMm, s4->pointMm, gh), floor));

  // The A3 ring at b1 from the GH centre.
  const double b1 = l.ringPositionMm > 0.0 ? l.ringPositionMm : 0.5 * (elbow - gh).norm();
  const Vec side4 = perpendicular(s4->pointMm - gh, a3);
  const Vec side5 = perpendicular(s5->pointMm - gh, a3);
  SlidingRingDesign ring;
  ring.centreMm = gh + b1 * a3;
  ring.axis = a3;
  ring.splitNormal = side4;
  ring.innerRadiusMm = l.upperArmHalfThicknessMm + l.ringClearanceMm;
  ring.outerWidthMm = c.o.dimensions.ringWidthMm;
  // The lug's end beyond its bolt hole is a wall like any other: (lug − hole) / 2 ≥ w plus the
  // meshing allowance plus the rounding of the hole's edges (the default 9 mm lug left 2.8 mm
  // around an M3 hole).
  ring.lugLengthMm = std::max(
      ring.lugLengthMm, ring.boltHoleMm + 2.0 * (modelledWall(c) + ring.edgeRadiusMm));
  const double zOuter = 0.5 * ring.outerWidthMm, zInner = 0.5 * innerRingWidthMm(ring);
  double ringSkinClearance = std::numeric_limits<double>::infinity();
  for (double z : {-zInner, -zOuter, 0.0, zOuter, zInner})
    for (int k = 0; k < 36; ++k) {
      const double a = 2.0 * pi * k / 36.0;
      const Vec u = side4 * std::cos(a) + a3.cross(side4) * std::sin(a);
      ringSkinClearance =
          std::min(ringSkinClearance,
                   c.skin.signedDistanceMm(ring.centreMm + z * a3 + ring.innerRadiusMm * u));
    }
  const std::string ringNote = fmt::format(
      "A3 ring at b1 = {:.1f} mm: inner ring bore {:.1f} mm (t + clearance), outer ring Ø{:.1f} "
      "mm; the bore clears the skin by {:.1f} mm at least",
      b1, 2.0 * ring.innerRadiusMm, 2.0 * outerRingOuterRadiusMm(ring), ringSkinClearance);

  {  // upper-arm link: J4 → outer ring, joined to half A of the outer ring
    const Vec ringTop = ring.centreMm - (zOuter + 2.0) * a3;
    const std::optional<Vec> end = limbSkinAlong(c.skin, ringTop, side4);
    if (!end)
      return fail(ErrorCode::LandmarkNotFound, "no skin under the upper-arm link at the ring");
    const double radiusThere = (*end - ringTop).norm();
    const double endLayer = std::max(c.g, outerRingOuterRadiusMm(ring) - c.w - radiusThere);
    PartModel part{.name = "upper_arm_link", .role = "upper_arm_link"};
    part.layers.push_back(pathLayer(
        straightSkinPath(c.skin, s4->pointMm, *end, side4, limbSkinAlong), stripHalfWidth(j4, c.o),
        leavingDistalBoss({.startMm = j4.distalLayerMm,
                           .endMm = endLayer,
                           .startBaseMm = floor.fn(s4->pointMm).first,
                           .endBaseMm = floor.fn(*end).first,
                           .holdStartMm = holdOver(j4, c.o),
                           .holdEndMm = 4.0},
                          j4),
        floor));
    addDistalBoss(part, j4, c.o);
    part.solids.push_back(ringPiece(ring, RingPiece::OuterA));
    part.boundsMm = boxAround({s4->pointMm, *end, s4->pointMm + j4.distalTo * s4->outward},
                              j4.bossRadiusMm + std::max(j4.distalLayerMm, endLayer) + c.w + 6.0)
                        .extend(ringBounds(ring));
    part.skinFitted = true;
    part.notes.push_back(ringNote);
    parts.push_back(std::move(part));
  }
  {
    PartModel part{.name = "outer_ring_clamp", .role = "sliding_ring_outer_clamp"};
    part.solids.push_back(ringPiece(ring, RingPiece::OuterB));
    part.boundsMm = ringBounds(ring);
    parts.push_back(std::move(part));
  }
  {  // inner cuff ring half A with the cuff link down to J5
    const Vec ringBottom = ring.centreMm + (zInner - 3.0) * a3;
    const std::optional<Vec> start = limbSkinAlong(c.skin, ringBottom, side5);
    if (!start) return fail(ErrorCode::LandmarkNotFound, "no skin under the cuff link at the ring");
    const double startLayer =
        std::max(c.g, ring.innerRadiusMm + 0.5 - (*start - ringBottom).norm());
    PartModel part{.name = "inner_ring", .role = "sliding_ring_inner_cuff"};
    part.layers.push_back(
        pathLayer(straightSkinPath(c.skin, *start, s5->pointMm, side5, limbSkinAlong),
                  stripHalfWidth(j5, c.o),
                  reachingProximalBoss({.startMm = startLayer,
                                        .endMm = j5.proximalLayerMm,
                                        .startBaseMm = floor.fn(*start).first,
                                        .endBaseMm = floor.fn(s5->pointMm).first,
                                        .holdStartMm = 4.0},
                                       j5, c),
                  floor));
    part.solids.push_back(ringPiece(ring, RingPiece::InnerA));
    addProximalBoss(part, j5, c.o);
    part.boundsMm = boxAround({*start, s5->pointMm, s5->pointMm + j5.proximalTo * s5->outward},
                              j5.bossRadiusMm + startLayer + c.w + 6.0)
                        .extend(ringBounds(ring));
    part.skinFitted = true;
    part.notes.push_back(ringNote);
    if (ringSkinClearance < 0.0)
      part.notes.push_back(
          fmt::format("FIT: the inner ring cuts into the arm by {:.1f} mm; raise "
                      "the ring clearance or check t",
                      -ringSkinClearance));
    parts.push_back(std::move(part));
  }
  {
    PartModel part{.name = "inner_ring_clamp", .role = "sliding_ring_inner_clamp"};
    part.solids.push_back(ringPiece(ring, RingPiece::InnerB));
    part.boundsMm = ringBounds(ring);
    parts.push_back(std::move(part));
  }

  // Forearm: J5 → forearm cuff, and the wrist bracelet at P8.
  const Vec fa = (wrist - elbow).normalized();
  const double forearmLength = (wrist - elbow).norm();
  const Vec sideF = perpendicular(s5->pointMm - elbow, fa);
  const DeviceDimensions& d = c.o.dimensions;
  const double coverage = d.cuffCoverageDeg * pi / 180.0;
  // Twice the modelled wall: both edges of the web are rounded by half a wall.
  const double slotWeb = 2.0 * modelledWall(c);
  {
    PartModel part{.name = "forearm_link", .role = "forearm_link_and_cuff"};
    const Vec cuffCentre =
        centreOnLimb(c.skin, elbow + d.forearmCuffAtFraction * forearmLength * fa, fa, sideF,
                     "forearm cuff", part.notes);
    const Vec cuffTop = cuffCentre - (0.5 * d.forearmCuffWidthMm - 2.0) * fa;
    const std::optional<Vec> end = limbSkinAlong(c.skin, cuffTop, sideF);
    if (!end)
      return fail(ErrorCode::LandmarkNotFound, "no skin under the forearm link at the cuff");
    part.layers.push_back(pathLayer(
        straightSkinPath(c.skin, s5->pointMm, *end, sideF, limbSkinAlong), stripHalfWidth(j5, c.o),
        leavingDistalBoss({.startMm = j5.distalLayerMm,
                           .endMm = c.g,
                           .startBaseMm = floor.fn(s5->pointMm).first,
                           .endBaseMm = floor.fn(*end).first,
                           .holdStartMm = holdOver(j5, c.o)},
                          j5),
        floor));
    std::vector<Vec> pts = bandSkinPoints(c.skin, cuffCentre, fa, sideF, d.forearmCuffWidthMm);
    part.layers.push_back(bandLayer(cuffCentre, fa, sideF, d.forearmCuffWidthMm, coverage, c.g,
                                    limbRadiusOf(pts, cuffCentre, fa)));
    addDistalBoss(part, j5, c.o);
    addBandSlots(part, c.skin, cuffCentre, fa, sideF, d.forearmCuffWidthMm, coverage, d,
                 slotWeb);
    if (auto note = offCentreNote(c.skin, "forearm cuff", pts, cuffCentre, fa,
                                  "the elbow and wrist centres are"))
      part.notes.push_back(*note);
    pts.push_back(s5->pointMm + j5.distalTo * s5->outward);
    pts.push_back(s5->pointMm);
    part.boundsMm = boxAround(pts, j5.bossRadiusMm + j5.distalLayerMm + c.w + 6.0);
    part.skinFitted = true;
    parts.push_back(std::move(part));
  }
  {
    // The bracelet sits on the forearm just proximal to P8, its distal edge at the wrist
    // joint: centred on P8 it would reach over the wrist crease onto the hand (and on the
    // synthetic subject over the arm's end cap, where its rim measured 2.59 mm), and block
    // wrist flexion.
    PartModel part{.name = "wrist_bracelet", .role = "wrist_bracelet"};
    const Vec centre = centreOnLimb(c.skin, wrist - 0.5 * d.wristBandWidthMm * fa, fa, sideF,
                                    "wrist bracelet", part.notes);
    const std::vector<Vec> pts = bandSkinPoints(c.skin, centre, fa, sideF, d.wristBandWidthMm);
    part.layers.push_back(bandLayer(centre, fa, sideF, d.wristBandWidthMm, coverage, c.g,
                                    limbRadiusOf(pts, centre, fa)));
    addBandSlots(part, c.skin, centre, fa, sideF, d.wristBandWidthMm, coverage, d, slotWeb);
    if (auto note = offCentreNote(c.skin, "wrist bracelet", pts, centre, fa,
                                  "the wrist centre P8 (and the elbow) are"))
      part.notes.push_back(*note);
    part.boundsMm = boxAround(pts, c.g + c.w + 8.0);
    part.skinFitted = true;
    parts.push_back(std::move(part));
  }
  return parts;
}

}  // namespace

const std::vector<std::string>& serialPartNames() {
  static const std::vector<std::string> names{
      "back_plate", "clavicle_link",    "shoulder_link", "upper_arm_link", "outer_ring_clamp",
      "inner_ring", "inner_ring_clamp", "forearm_link",  "wrist_bracelet"};
  return names;
}

Result<PartSet> generateParts(const SkinSurface& skin, const PartLayout& layout,
                              const CadgenOptions& o, const ProgressCallback& progress,
                              PartMemo* memo) {
  if (o.bearing != "pin") {
    const Result<Bearing> b = findBearing(o.bearing);
    if (!b) return std::unexpected(b.error());
  }
  if (!(o.clearanceMm >= 0.0) || !(o.thicknessMm > 0.0) || !(o.voxelMm > 0.0))
    return fail(ErrorCode::InvalidArgument,
                "clearance must be ≥ 0 mm and thickness and voxel size > 0 mm");
  const Context c{skin, layout, o, bodyDirections(layout), o.clearanceMm, o.thicknessMm};
  Result<std::vector<PartModel>> models = serialParts(c);
  if (!models) return std::unexpected(models.error());
  if (!o.onlyParts.empty()) {
    std::vector<std::string> names;
    for (const PartModel& m : *models) names.push_back(m.name);
    for (const std::string& want : o.onlyParts)
      if (std::find(names.begin(), names.end(), want) == names.end())
        return fail(ErrorCode::InvalidArgument,
                    fmt::format("no part named '{}'; the parts are {}", want,
                                fmt::join(names, ", ")));
    std::erase_if(*models, [&](const PartModel& m) {
      return std::find(o.onlyParts.begin(), o.onlyParts.end(), m.name) == o.onlyParts.end();
    });
  }

  PartSet set;
  PartsManifest& m = set.manifest;
  m.subjectId = layout.subjectId;
  m.shoulder = o.shoulder == ShoulderKind::Serial ? "serial" : "scissors";
  m.side = layout.side;
  m.material = o.material;
  m.clearanceMm = o.clearanceMm;
  m.thicknessMm = o.thicknessMm;
  m.voxelMm = o.voxelMm;
  m.printerResolutionMm = o.printerResolutionMm;
  m.skinMethod = skin.report().method;
  m.skinDeviationP95Mm = skin.report().deviationP95Mm;
  m.skinDeviationMaxMm = skin.report().deviationMaxMm;
  // The parts are independent (each its own lattice, mesh and checks; the skin and its node
  // store are shared and thread-safe), so they are built side by side: each part's own loops
  // leave a core idle in its serial steps (CGAL tree builds, repair, the gate's checks). Every
  // part comes out as when built alone; the first error in part order is reported.
  const std::size_t n = models->size();
  std::vector<std::optional<Result<GeneratedPart>>> built(n);
  std::mutex progressMutex;
  std::size_t done = 0;
  if (progress) progress("parts", 0.0);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, 1),
      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          built[i] = realisePart((*models)[i], skin, o, o.voxelMm, 0.0, memo);
          const std::lock_guard lock(progressMutex);
          ++done;
          if (progress) progress("parts", double(done) / double(n + 1));
        }
      },
      tbb::simple_partitioner());
  for (std::size_t i = 0; i < n; ++i) {
    Result<GeneratedPart>& part = *built[i];
    if (!part) return std::unexpected(part.error());
    const PartRecord& r = part->record;
    if (const GateCheck* f = r.gate.firstFailure())
      m.failures.push_back(fmt::format("{}: {} {}: {}", r.name, gateCriterionName(f->criterion),
                                       checkOutcomeName(f->outcome), f->detail));
    else if (r.fit && !r.fit->passed)
      m.failures.push_back(
          fmt::format("{}: fit: {:.0f} % of the inner surface within {:.1f} ± "
                      "{:.1f} mm (needs {:.0f} %)",
                      r.name, 100.0 * r.fit->fractionWithinTolerance, r.fit->targetGapMm,
                      r.fit->toleranceMm, 100.0 * r.fit->requiredFraction));
    for (const std::string& note : r.notes)
      if (note.rfind("FIT:", 0) == 0) m.failures.push_back(r.name + ": " + note.substr(5));
    m.parts.push_back(r);
    set.parts.push_back(std::move(*part));
  }
  if (progress) progress("parts", 1.0);
  return set;
}

}  // namespace exofit::cadgen
