// SPDX-License-Identifier: GPL-3.0-or-later
// The whole part set of the exoskeleton for one subject (spec §6, §6.1): skin-fitted link shells
// with joint bosses on A1, A2, A4 and A5, the A3 sliding ring, the forearm cuff and the wrist
// bracelet; or, with the scissors shoulder, the SSM's curved links centred on the GH centre.
// Every part is meshed, repaired, gated and (when skin-fitted) fit-checked here; writing the
// files is the caller's business.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "exofit/cadgen/bearing_catalogue.h"
#include "exofit/cadgen/scissors_mechanism.h"
#include "exofit/cadgen/skin_surface.h"
#include "exofit/core/anatomy.h"
#include "exofit/core/part_report.h"
#include "exofit/core/progress.h"
#include "exofit/core/subject_parameters.h"
#include "exofit/core/subject_truth.h"

namespace exofit::cadgen {

// Where the device goes on this subject: axes and joint centres in the scan frame (mm), from
// params.json or, for development, a truth file.
struct PartLayout {
  std::string subjectId = {};
  Side side = Side::Right;
  Rigid3 bodyFromScan = Rigid3::Identity();  // orientation only is used (lateral, anterior, up)
  AxisSet axes = {};                         // A1–A5
  JointCentres joints = {};                  // SC, GH (P4′), elbow, wrist (P8)
  double upperArmHalfThicknessMm = 0.0;      // t at the ring
  double ringPositionMm = 0.0;               // b1: GH → ring centre along A3; 0: mid-arm
  double ringClearanceMm = 3.0;              // inner ring bore = t + this
};

// The layout from params.json (issue 5): axes and joint centres carried from the body frame into
// the scan frame (parameters.bodyFromSource), the ring at b1 along A3 with bore
// ringInnerRadiusMm (= t + clearance). Errors: InvalidParameters (t ≤ 0, a ring bore below t).
Result<PartLayout> layoutFromParameters(const SubjectParameters& parameters);

// The layout from a truth file (development and tests): its axes, joint centres and t, ring
// at mid-arm with `ringClearanceMm`. Errors: MissingData (no axes or no t).
Result<PartLayout> layoutFromTruth(const SubjectTruth& truth, double ringClearanceMm = 3.0);

// Which shoulder the device has (spec §6.1).
enum class ShoulderKind { Serial, Scissors };

// Sizes of the parts that the method leaves open (docs/cadgen.md lists each with its reason).
struct DeviceDimensions {
  double backPlateWidthMm = 140.0;  // medio-lateral
  double backPlateHeightMm = 120.0;
  double backPlateCornerMm = 20.0;
  double forearmCuffWidthMm = 40.0;
  double forearmCuffAtFraction = 0.55;  // of the elbow → wrist distance
  double wristBandWidthMm = 25.0;
  double cuffCoverageDeg = 240.0;  // C-shaped cuffs: the opening is medial
  double slotLengthMm = 24.0;      // strap slots
  double slotWidthMm = 5.0;
  double ringWidthMm = 16.0;  // outer ring, axial
};

struct CadgenOptions {
  double clearanceMm = 2.0;  // g: skin to every skin-fitted inner surface
  double thicknessMm = 3.0;  // w: wall of shells and links
  double voxelMm = 0.5;      // level-set resolution of skin-fitted parts
  double printerResolutionMm = 0.4;
  double runningGapMm = 1.0;    // axial play between parts stacked on a joint
  std::string bearing = "688";  // catalogue bearing at J1, J2, J4, J5, or "pin"
  double pinDiameterMm = 5.0;   // when bearing == "pin"
  BoreAllowances bores = {};
  ShoulderKind shoulder = ShoulderKind::Serial;
  ScissorsDesign scissors = {};  // innerRadiusMm ≤ 0: chosen from the scan
  double scissorsVoxelMm = 0.3;
  Material material = {};
  DeviceDimensions dimensions = {};
  bool gapMaps = false;  // also colour each fitted part's gap map
  // Build only these parts (by name, e.g. "shoulder_link"); empty: all of them.
  std::vector<std::string> onlyParts = {};
};

// One part: its mesh (scan frame, mm), its record for parts.json, optionally its gap map.
struct GeneratedPart {
  PartRecord record = {};
  Mesh mesh = {};
  std::optional<Mesh> gapMap = {};
};

struct PartSet {
  std::vector<GeneratedPart> parts = {};
  PartsManifest manifest = {};  // everything but file names (the writer fills them)
};

// A part as kept between runs: what realising it made and measured (its name, role, bores and
// notes come from its model).
struct KeptPart {
  Mesh mesh = {};
  GateReport gate = {};
  std::optional<FitStatistics> fit = {};
};

// Parts built before, found by their recipe: everything a part is made from but the skin (the
// kind and every captured value of each of its terms, its box, its records and the options
// that realise it), so one memo serves one skin. generateParts asks it before building a part
// and gives it each part it builds (not when gap maps are asked for); it calls it from several
// threads at once, for different parts. `exofit design` keeps the parts in its cache, so a
// re-run after an override rebuilds only the parts the override reaches.
class PartMemo {
 public:
  virtual ~PartMemo() = default;
  virtual std::optional<KeptPart> find(const std::string& name, const std::string& recipe) = 0;
  virtual Status keep(const std::string& name, const std::string& recipe, const KeptPart& part) = 0;
};

// The names of the serial device's parts, in the order generateParts builds them.
const std::vector<std::string>& serialPartNames();

// Builds, gates and fit-checks every part. A part that fails its gate or fit is still returned
// (with its report) so the caller can report it, and is listed in manifest.failures.
// Errors: InvalidParameters (a bearing that does not fit, no ring position), InvalidArgument (a
// name in options.onlyParts that is not a part of the set), LandmarkNotFound
// (an axis that does not meet the skin where its joint must sit), meshing errors, and the
// memo's when it cannot keep a part.
Result<PartSet> generateParts(const SkinSurface& skin, const PartLayout& layout,
                              const CadgenOptions& options = {},
                              const ProgressCallback& progress = {}, PartMemo* memo = nullptr);

// The scissors mechanism's links and mounts alone (`exofit ssm --out`): meshed at `voxelMm` in
// the mechanism frame at `pose`, gated (wall = design.minWallMm), and checked for interference
// across θ2 both by the angular model and on the meshes (manifest.scissors holds the mesh
// result, the notes the angular one). Errors: InvalidParameters (the design), meshing errors.
struct ScissorsPartsOptions {
  double voxelMm = 0.3;
  double printerResolutionMm = 0.4;
  Material material = {};
  bool meshInterference = true;  // also find the first contacts on the meshes (slower)
};
Result<PartSet> generateScissorsParts(const ScissorsDesign& design, const ScissorsPose& pose,
                                      const ScissorsPartsOptions& options = {},
                                      const ProgressCallback& progress = {});

// The scissors mechanism for this subject: centred on the GH centre, base axis posterior, end
// axis at rest perpendicular to A3 toward lateral; sphere radius from the skin when
// `design.innerRadiusMm` ≤ 0 (the innermost layer clears the shoulder skin by `clearanceMm`).
struct SubjectScissors {
  ScissorsLayout layout = {};
  Rigid3 scanFromMechanism = Rigid3::Identity();
  ScissorsPose rest = {};
  double skinClearanceMm = 0.0;  // measured: innermost layer to the skin it sweeps over
};
Result<SubjectScissors> fitScissors(const SkinSurface& skin, const PartLayout& layout,
                                    const ScissorsDesign& design, double clearanceMm);

}  // namespace exofit::cadgen
