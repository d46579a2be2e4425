// SPDX-License-Identifier: GPL-3.0-or-later
// exofit ssm: limits, rotation ranges, manipulability and singularities of a scissors shoulder
// mechanism design ([C19] §2, spec §5).
#include <fmt/format.h>

#include "cli_support.h"
#include "commands.h"
#include "exofit/kinematics/scissors_mechanism.h"
#include "kinematics_json.h"
#include "ssm_output.h"

namespace exofit::cli {

namespace {

struct SsmOptions {
  double alphaDeg = 0.0;
  double betaDeg = 0.0;
  int rhombi = 0;
  double radiusMm = 60.0;
  int samples = 11;
  std::string out;  // with --out: also build and write the link parts
  SsmOutputOptions parts;
  CommonOptions common;
};

void printAnalysis(const kinematics::SsmAnalysis& a) {
  const auto& l = a.limits;
  const ScissorsDesign& d = a.design;
  fmt::print("SSM: alpha {:.3f}°, beta {:.3f}°, {} rhombi, sphere radius {:.1f} mm\n",
             degrees(d.alphaRad), degrees(d.betaRad), d.rhombi, d.sphereRadiusMm);
  fmt::print("  pitch theta2: {:.3f}° … {:.3f}°  (2n·beta; 2n·theta2' with theta2' = {:.3f}°)\n",
             degrees(l.theta2MinRad), degrees(l.theta2MaxRad), degrees(l.theta2PrimeRad));
  fmt::print("  fully stretched 2·alpha·n = {:.3f}° (< 180°)\n", degrees(l.theta2StretchedRad));
  fmt::print("  about the neutral 90°: {:.2f}° external, {:.2f}° internal rotation\n",
             degrees(a.externalRotationRad), degrees(a.internalRotationRad));
  fmt::print("  manipulability over the travel:\n    theta2°   phi2°   |sin theta2|   w(phi)\n");
  for (const auto& s : a.samples)
    fmt::print("    {:7.2f} {:7.2f}   {:10.4f}   {:7.4f}\n", degrees(s.theta2Rad),
               degrees(s.phi2Rad), s.manipulabilityZxz, s.manipulabilityLinks);
  fmt::print("  least manipulable: w(phi) = {:.4f} at theta2 = {:.2f}°\n",
             a.leastManipulable.manipulabilityLinks, degrees(a.leastManipulable.theta2Rad));
  fmt::print("  singular configurations:\n");
  for (const auto& s : a.singularities)
    fmt::print("  {} {} at theta2 = {:.2f}°: {} (margin {:.2f}°)\n", s.withinLimits ? "!" : " ",
               s.name, degrees(s.theta2Rad), s.withinLimits ? "REACHABLE" : "outside the travel",
               degrees(s.marginRad));
  fmt::print("  links: ");
  for (std::size_t i = 0; i < a.links.size(); ++i)
    fmt::print("{}{} {:.1f}° ({:.1f} mm, layer {})", i ? ", " : "", a.links[i].name,
               degrees(a.links[i].arcRad), a.links[i].arcRad * d.sphereRadiusMm, a.links[i].layer);
  fmt::print("\n");
}

int runSsm(const SsmOptions& o) {
  const ScissorsDesign design{.alphaRad = radians(o.alphaDeg),
                              .betaRad = radians(o.betaDeg),
                              .rhombi = o.rhombi,
                              .sphereRadiusMm = o.radiusMm};
  auto analysis = kinematics::computeSsmAnalysis(design, {.samples = o.samples});
  if (!analysis) return reportError(analysis.error(), o.common);
  if (!o.out.empty()) {
    // The links as printable parts: cadgen's layout puts the innermost layer on the sphere.
    cadgen::ScissorsDesign parts;
    parts.rhombi = design.rhombi;
    parts.alphaRad = design.alphaRad;
    parts.betaRad = design.betaRad;
    parts.innerRadiusMm = design.sphereRadiusMm;
    if (!o.common.json) printAnalysis(*analysis);
    return writeSsmParts(parts, o.out, o.parts, o.common, ssmAnalysisJson(*analysis));
  }
  if (o.common.json) {
    nlohmann::json doc = ssmAnalysisJson(*analysis);
    doc["status"] = "ok";
    printJson(doc);
  } else {
    printAnalysis(*analysis);
  }
  return kExitOk;
}

}  // namespace

void addSsmCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<SsmOptions>();
  CLI::App* cmd = app.add_subcommand(
      "ssm", "Analyse a scissors shoulder mechanism design ([C19]): limits, ranges, singularities");
  cmd->footer(
      "The SSM is n rhombi of curved links on a sphere; alpha is the arc of the short links,\n"
      "beta the intrusive angle the bearings take around each joint axis. Reported: the pitch\n"
      "limits theta2min = 2n·beta and theta2max = 2n·theta2' with cos theta2' = cos alpha /\n"
      "cos beta ([C19] eq. 24), the shoulder rotations they allow about the neutral 90°,\n"
      "manipulability |sin theta2| ([C19] eq. 17) and in link angles (eq. 22, generalised to n\n"
      "rhombi) over the travel, the singular configurations and the link arcs. Angles degrees,\n"
      "lengths mm. Refused: alpha <= 0, 2·alpha·n >= 180°, beta >= alpha, n < 1 (exit 3).\n"
      "With --out DIR the links are also built as printable parts (innermost layer at --radius,\n"
      "four layers of 5 mm, bearing housings of angular radius beta, largest catalogue bearing\n"
      "that fits), each gated like 'exofit check', and checked for interference on the meshes\n"
      "across theta2: the first contacts are reported next to the formulas. Writes\n"
      "DIR/parts/NAME.stl, DIR/assembly.3mf (mm) and DIR/parts.json; exit 4 if a part fails.\n"
      "Example (the [C19] prototype): exofit ssm --alpha 35 --beta 8 --rhombi 2 --radius 60\n"
      "         -> theta2 32° … 136.75°: 58° external, 46.75° internal rotation\n"
      "         exofit ssm --alpha 35 --beta 8 --rhombi 2 --radius 60 --out out/ssm");
  cmd->add_option("--alpha", o->alphaDeg, "Link curvature angle alpha, degrees")->required();
  cmd->add_option("--beta", o->betaDeg, "Intrusive angle beta of the bearings, degrees")
      ->required();
  cmd->add_option("--rhombi", o->rhombi, "Number of rhombi n (>= 1)")->required();
  cmd->add_option("--radius", o->radiusMm, "Sphere radius, mm")->default_str("60");
  cmd->add_option("--samples", o->samples, "Manipulability samples over the travel (>= 2)")
      ->default_str("11")
      ->check(CLI::Range(2, 10000));
  cmd->add_option("--out", o->out, "Also write the link parts to this folder");
  cmd->add_option("--voxel", o->parts.voxelMm, "Level-set resolution of the parts, mm")
      ->check(CLI::Range(0.05, 2.0))
      ->default_str("0.3");
  cmd->add_option("--material", o->parts.material, "Material for the masses (316l, pa12, ...)")
      ->default_str("316l");
  cmd->add_option("--min-wall", o->parts.minWallMm, "Wall kept around bores and gated, mm")
      ->check(CLI::Range(0.4, 20.0))
      ->default_str("2");
  addJsonFlag(*cmd, o->common);
  cmd->callback([o, &runner] { runner = [o] { return runSsm(*o); }; });
}

}  // namespace exofit::cli
