// SPDX-License-Identifier: GPL-3.0-or-later
// Where the joint hardware sits on a subject and what it is: the point where an axis leaves the
// skin on the side its joint must be (spec §6.1), and the stack of two bosses along the axis —
// the proximal part's boss with the bearing seat, the distal part's boss with the pin — that the
// two parts' layers are planned around. Also the skin paths links follow.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "exofit/cadgen/bearing_catalogue.h"
#include "part_model.h"

namespace exofit::cadgen::detail {

// Lateral (toward the scanned arm), anterior and superior in the scan frame.
struct BodyDirections {
  Vec lateral, anterior, superior;
};
BodyDirections bodyDirections(const PartLayout& layout);

// Where an axis leaves the body: the skin point and the axis direction pointing outward.
struct Station {
  Vec pointMm = {};
  Vec outward = {};
};
// The outermost skin crossing of the axis on the side of `hint`. Error: LandmarkNotFound.
Result<Station> stationOnAxis(const SkinSurface& skin, const Axis& axis, const Vec& hint,
                              const std::string& name);

// Axial coordinate τ from the station, on the line parallel to the axis through
// station + `offsetMm` (⟂ the axis), where the skin distance reaches δ (searched over
// [−reach, 3δ + 10 + reach] mm).
double axialAtDistance(const SkinSurface& skin, const Station& s, const Vec& offsetMm,
                       double distanceMm, double reachMm);

// Lowest and highest axial coordinates at which the surface {skin distance = δ} crosses the
// lines parallel to the axis within `radiusMm` of it (sampled on the axis and two circles).
struct AxialSpan {
  double lowest, highest;
};
AxialSpan axialSpanOfLevel(const SkinSurface& skin, const Station& s, double radiusMm,
                           double distanceMm);

// The two bosses of a joint along its axis.
struct JointStack {
  std::string joint = {};  // "J1", …
  Station station = {};
  bool pin = false;      // a plain pin instead of a bearing
  Bearing bearing = {};  // when !pin
  double pinDiameterMm = 0.0;
  double bossRadiusMm = 0.0;
  double proximalLayerMm = 0.0;  // inner surface of the proximal part's layer at the joint
  double distalLayerMm = 0.0;    // … of the distal part, clearing the proximal boss
  double throughFrom = 0.0;      // axial start of the through hole
  double proximalFrom = 0.0, proximalTo = 0.0;  // axial extent of the proximal boss
  double distalFrom = 0.0, distalTo = 0.0;      // … of the distal boss
};

// Plans the stack of `joint` on `station` for a proximal layer at `proximalLayerMm`.
JointStack planJoint(const SkinSurface& skin, const std::string& joint, const Station& station,
                     double proximalLayerMm, const CadgenOptions& options);

// The proximal part's boss, its cuts (bearing seat and shaft clearance) and bore records.
void addProximalBoss(PartModel& part, const JointStack& j, const CadgenOptions& o);
// The distal part's boss, its pin hole and bore record.
void addDistalBoss(PartModel& part, const JointStack& j, const CadgenOptions& o);

// Points on the skin from `a` to `b`: directions from `centre` interpolated on the sphere, each
// pushed out to the outermost skin crossing.
std::vector<Vec> skinPath(const SkinSurface& skin, const Vec& a, const Vec& b, const Vec& centre,
                          int samples = 24);

// How a link's inner surface runs along its path (skin distances, mm): at `startMm` over the
// first `holdStartMm` of arc (over the joint it leaves), at the floor (the floor function, else
// the larger base) in between, at `endMm` over the last `holdEndMm`; joined by smoothstep ramps
// whose slope stays ≤ maxSlope where the link is long enough.
struct LinkProfile {
  double startMm = 0.0, endMm = 0.0;
  double startBaseMm = 0.0, endBaseMm = 0.0;  // the floor each ramp descends to (tangentially)
  double holdStartMm = 0.0, holdEndMm = 0.0;
  // The strip's half-width at its start when > 0, held up to `startNarrowMm` of arc and widened
  // to the full half-width over the next kWidenMm: a strip that leaves a distal boss needs no
  // flange around the boss (the boss is whole), and a flange that follows steep skin beside the
  // boss stands up along the boss's side as a fin.
  double startHalfWidthMm = 0.0, startNarrowMm = 0.0;
  // The same at the strip's end (a proximal boss, whose underside lies in the strip's wall and
  // needs the strip around it, but no wider than its rim's round beyond it).
  double endHalfWidthMm = 0.0, endNarrowMm = 0.0;
  // Steepest ramp slope. A smoothstep of slope k over rise Δ bends with radius L²/(6Δ); at 0.8
  // that was ~7 mm on the synthetic subject and the ramps measured 2.6–2.8 mm against 3 mm
  // (the √(1+k²) stretch is exact only for plane ramps); 0.5 bends ≥ 2.6 × farther.
  double maxSlope = 0.5;
};
// The floor a link keeps at a footprint (inner surface, its slope): the clearance g, raised
// where the link passes over another part.
using LayerFloor = std::function<std::pair<double, double>(const Vec& footprintMm)>;
using KeyedFloor = Keyed<LayerFloor>;

// A strip along `path` of half-width `halfWidthMm` whose inner surface follows `profile`: the
// skin at the floor between the joints, climbing only where a joint stack needs it.
// (An empty floor function: the larger base; its recipe must then say so too.)
KeyedLayer pathLayer(std::vector<Vec> path, double halfWidthMm, const LinkProfile& profile,
                     const KeyedFloor& floor = {{}, "no floor"});

// Signed distance to the wedge of half-angle `halfAngleRad` about `axisDir` through `axisPoint`,
// centred on the direction `centreDir` (⟂ axisDir).
double wedgeDistance(const Vec& p, const Vec& axisPoint, const Vec& axisDir, const Vec& centreDir,
                     double halfAngleRad);

// Smoothstep 3t² − 2t³ of t clamped to [0, 1], and its derivative.
double smooth01(double t);
double smooth01Slope(double t);

// Bounding box of points, grown by `marginMm`.
Eigen::AlignedBox3d boxAround(const std::vector<Vec>& points, double marginMm);

}  // namespace exofit::cadgen::detail
