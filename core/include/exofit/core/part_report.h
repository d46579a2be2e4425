// SPDX-License-Identifier: GPL-3.0-or-later
// What is known about a generated part: its printability gate, its fit to the skin, its bores,
// and the manifest of a whole part set (parts.json, docs/formats.md). Plain data: cadgen fills
// it, io writes it, the CLI prints it. Lengths mm, areas mm², volumes as named.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "exofit/core/anatomy.h"

namespace exofit {

// The criteria of the printability gate (docs/cadgen.md, "The gate"), in the order checked.
enum class GateCriterion {
  Closed,                 // no boundary edge
  EdgeManifold,           // every edge has exactly two faces, every vertex one fan
  ConsistentOrientation,  // neighbouring faces traverse their shared edge in opposite ways
  NoSelfIntersections,    // no two non-adjacent faces meet (CGAL, exact predicates)
  SingleComponent,        // one connected solid
  PositiveVolume,         // outward-oriented and encloses a volume
  MinimumWall,            // measured wall thickness ≥ the requested wall
  PrinterResolution,      // no feature thinner than the printer can make
};
inline constexpr GateCriterion kAllGateCriteria[] = {GateCriterion::Closed,
                                                     GateCriterion::EdgeManifold,
                                                     GateCriterion::ConsistentOrientation,
                                                     GateCriterion::NoSelfIntersections,
                                                     GateCriterion::SingleComponent,
                                                     GateCriterion::PositiveVolume,
                                                     GateCriterion::MinimumWall,
                                                     GateCriterion::PrinterResolution};

// Stable snake_case name ("closed", "edge_manifold", "minimum_wall", …).
std::string_view gateCriterionName(GateCriterion criterion);

// Outcome of one criterion. Skipped: it could not be evaluated because an earlier one failed
// (a wall cannot be measured on an open surface); a skipped criterion does not pass.
enum class CheckOutcome { Passed, Failed, Skipped };
std::string_view checkOutcomeName(CheckOutcome outcome);  // "passed" / "failed" / "skipped"

struct GateCheck {
  GateCriterion criterion = GateCriterion::Closed;
  CheckOutcome outcome = CheckOutcome::Skipped;
  std::string detail = {};              // the measured fact in words, and the fix when it failed
  std::optional<double> measured = {};  // the number the criterion compares (count, mm, mm³)
  std::optional<double> required = {};  // the bound it is compared with
};

// Everything the gate measured on one mesh.
struct GateReport {
  std::vector<GateCheck> checks = {};  // one per criterion, in kAllGateCriteria order
  long long vertexCount = 0;
  long long faceCount = 0;
  long long boundaryEdges = 0;
  long long nonManifoldEdges = 0;
  long long nonManifoldVertices = 0;
  long long inconsistentEdges = 0;
  long long selfIntersectingPairs = 0;
  int components = 0;
  double areaMm2 = 0.0;
  std::optional<double> volumeMm3 = {};   // when closed and oriented
  std::optional<double> minWallMm = {};   // the gate's wall figure (see MinimumWall), when measured
  std::optional<double> thinnestMm = {};  // the absolute thinnest sample, when measured
  long long thinFaces = 0;                // faces thinner than the printer resolution
  Eigen::AlignedBox3d boundsMm = {};      // bounding box

  bool passed() const;                    // every criterion passed
  const GateCheck* firstFailure() const;  // nullptr when passed()
  const GateCheck* check(GateCriterion criterion) const;
};

// Distance from a shell's inner surface to the skin, area-weighted over that surface.
struct FitStatistics {
  double targetGapMm = 0.0;        // the intended clearance g at this surface
  double toleranceMm = 0.3;        // accepted deviation from the target
  double requiredFraction = 0.95;  // share of the area that must lie within tolerance
  double innerAreaMm2 = 0.0;       // area classified as inner surface
  double meanMm = 0.0, p5Mm = 0.0, p95Mm = 0.0, minMm = 0.0, maxMm = 0.0;
  double fractionWithinTolerance = 0.0;  // area share with |gap − target| ≤ tolerance
  bool passed = false;                   // fractionWithinTolerance ≥ requiredFraction
};

// A bore for a bearing or a pin, on a joint axis.
struct BoreRecord {
  std::string joint = {};    // "J1", "J2", "J4", "J5", "A3", "ssm_B1", …
  std::string kind = {};     // "bearing_seat", "shaft_clearance", "pin"
  std::string bearing = {};  // catalogue name ("608", …) or "" for a plain pin
  double diameterMm = 0.0;   // as modelled (press-fit allowance applied)
  double depthMm = 0.0;
  Axis axis = {};  // the joint axis the bore is built on (part frame, mm)
};

// One generated part as listed in parts.json.
struct PartRecord {
  std::string name = {};      // file stem: parts/NAME.stl
  std::string role = {};      // what it is in the device ("back_plate", "scissors_link", …)
  std::string file = {};      // path relative to the output folder, "" when not written
  std::string stepFile = {};  // STEP file relative to the output folder, "" when none
  double volumeCm3 = 0.0;
  double massG = 0.0;  // volume × material density
  GateReport gate = {};
  std::optional<FitStatistics> fit = {};  // skin-fitted parts only
  std::vector<BoreRecord> bores = {};
  std::vector<std::string> notes = {};  // design facts worth knowing (clearances, choices)
};

// A printing material for the mass estimate.
struct Material {
  std::string name = "pa12";     // catalogue name
  double densityGPerCm3 = 1.01;  // g/cm³
};

// The first contacts of the scissors mechanism across its θ2 range ([C19] §2.2.4).
struct ScissorsReport {
  int rhombi = 0;
  double alphaDeg = 0.0, betaDeg = 0.0;
  double sphereRadiusMm = 0.0;                     // inner radius of the innermost layer
  double skinClearanceMm = 0.0;                    // measured: innermost layer to the shoulder skin
  double theta2MinFormulaDeg = 0.0;                // 2nβ
  double theta2MaxFormulaDeg = 0.0;                // 2n·θ2′, cos θ2′ = cos α / cos β
  std::optional<double> theta2MinContactDeg = {};  // first contact found folding
  std::optional<double> theta2MaxContactDeg = {};  // first contact found stretching
  std::string minContactPair = {};                 // which parts touch first, folding
  std::string maxContactPair = {};                 // … and stretching
  std::string method = {};                         // "analytic" or "mesh"
};

// The whole output of one cadgen run (parts.json).
struct PartsManifest {
  std::string subjectId = {};
  std::string shoulder = {};  // "serial" or "scissors"
  Side side = Side::Right;
  Material material = {};
  double clearanceMm = 0.0;  // g
  double thicknessMm = 0.0;  // w
  double voxelMm = 0.0;      // level-set resolution
  double printerResolutionMm = 0.0;
  std::string skinMethod = {};      // how the closed skin was made
  double skinDeviationP95Mm = 0.0;  // scan → closed skin
  double skinDeviationMaxMm = 0.0;
  std::optional<ScissorsReport> scissors = {};
  std::vector<PartRecord> parts = {};
  std::vector<std::string> failures = {};  // parts that failed the gate: name and cause
};

}  // namespace exofit
