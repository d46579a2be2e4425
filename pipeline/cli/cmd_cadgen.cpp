// SPDX-License-Identifier: GPL-3.0-or-later
// exofit cadgen: the printable parts for one subject — skin-fitted shells and links with joint
// bosses, the A3 sliding ring, cuffs — each gated and fit-checked, written as STL, an assembly
// 3MF and parts.json.
#include <fmt/format.h>

#include <numbers>

#include "cli_support.h"
#include "commands.h"
#include "exofit/cadgen/exoskeleton_parts.h"
#include "exofit/cadgen/materials.h"
#include "exofit/io/mesh_io.h"
#include "exofit/io/params_json.h"
#include "exofit/io/truth_json.h"
#include "part_output.h"

namespace exofit::cli {

namespace {

struct CadgenCliOptions {
  std::string scan, params, truth, out;
  std::string units = "auto";
  double clearanceMm = 2.0;
  double thicknessMm = 3.0;
  double voxelMm = 0.5;
  std::string material = "pa12";
  std::string bearing = "688";
  std::string skin = "auto";
  double ringPositionMm = 0.0;
  double ringClearanceMm = 3.0;
  bool gapMaps = false;
  std::vector<std::string> only;
  CommonOptions common;
};

int runCadgen(const CadgenCliOptions& o) {
  namespace fs = std::filesystem;
  for (const char* name : {"parts.json", "assembly.3mf"})
    if (Status s = refuseToOverwriteInput(o.scan, (fs::path(o.out) / name).string()); !s)
      return reportError(s.error(), o.common);
  const Result<Material> material = cadgen::findMaterial(o.material);
  if (!material) return reportError(material.error(), o.common);
  if (o.bearing != "pin")
    if (const Result<cadgen::Bearing> b = cadgen::findBearing(o.bearing); !b)
      return reportError(b.error(), o.common);

  const ProgressCallback progress = o.common.json ? ProgressCallback{} : terminalProgress();
  io::MeshReadOptions read;
  if (o.units != "auto") read.units = parseUnit(o.units);
  read.requireManifold = false;  // scans may be ragged; the skin closure handles it
  const Result<io::LoadedMesh> scan = io::readMesh(o.scan, read);
  if (!scan) return reportError(scan.error(), o.common);
  Result<cadgen::PartLayout> layout = std::unexpected(Error{ErrorCode::MissingData, ""});
  if (!o.params.empty()) {
    const Result<SubjectParameters> params = io::readParams(o.params);
    if (!params) return reportError(params.error(), o.common);
    layout = cadgen::layoutFromParameters(*params);
    if (!layout) return reportError(withContext(layout.error(), o.params), o.common);
    if (o.ringPositionMm > 0.0) layout->ringPositionMm = o.ringPositionMm;
  } else {
    const Result<SubjectTruth> truth = io::readTruth(o.truth);
    if (!truth) return reportError(truth.error(), o.common);
    layout = cadgen::layoutFromTruth(*truth, o.ringClearanceMm);
    if (!layout) return reportError(withContext(layout.error(), o.truth), o.common);
    layout->ringPositionMm = o.ringPositionMm;
  }

  pipeline::PartDesignOptions options;
  options.skin.closure = o.skin == "fill"         ? cadgen::SkinClosure::FillHoles
                         : o.skin == "fill-first" ? cadgen::SkinClosure::FillFirst
                         : o.skin == "wrap"       ? cadgen::SkinClosure::AlphaWrap
                                                  : cadgen::SkinClosure::Auto;
  options.cadgen.clearanceMm = o.clearanceMm;
  options.cadgen.thicknessMm = o.thicknessMm;
  options.cadgen.voxelMm = o.voxelMm;
  options.cadgen.material = *material;
  options.cadgen.bearing = o.bearing;
  options.cadgen.gapMaps = o.gapMaps;
  options.cadgen.onlyParts = o.only;
  Result<cadgen::PartSet> set = pipeline::designParts(scan->mesh, *layout, options, progress);
  if (!set) return reportError(set.error(), o.common);
  if (Status s = writePartSet(o.out, *set); !s) return reportError(s.error(), o.common);
  const bool ok = allPartsPassed(set->manifest);
  if (o.common.json)
    printJson(partSetJson(o.out, set->manifest));
  else
    fmt::print("{}", partSetText(o.out, set->manifest));
  return ok ? kExitOk : exitCodeFor(ErrorCode::PartFailedGate);
}

}  // namespace

void addCadgenCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<CadgenCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "cadgen", "Generate the printable exoskeleton parts for a subject, gated and fit-checked");
  cmd->footer(
      "The scan is closed into a skin (holes filled, or alpha-wrapped), then every part is built\n"
      "as a signed-distance solid: shells and links at --clearance mm from the skin and\n"
      "--thickness mm thick, joint bosses on A1, A2, A4, A5 with bearing seats, the A3 sliding\n"
      "ring (bore t + --ring-clearance), forearm cuff and wrist bracelet. Each part is meshed\n"
      "at --voxel mm, repaired and passed through the gate of 'exofit check' (wall >= thickness)\n"
      "and, when skin-fitted, the fit check (inner surface within clearance ± 0.3 mm over 95 %\n"
      "of its area). Writes OUT/parts/NAME.stl (binary, mm) for every part that passes,\n"
      "OUT/assembly.3mf (all parts in place, mm) and OUT/parts.json (docs/formats.md).\n"
      "The axes, joint centres, t and the ring position b1 come from --params (params.json of\n"
      "'exofit params'; ring bore = its ring radius) or, for development, --truth.\n"
      "Exit codes: 0 all parts passed, 3 bad input, 4 a part failed (named in the output).\n"
      "Example: exofit cadgen --scan samples/subject_a.ply --params out/subject_a/params.json\n"
      "         --out out/subject_a --material pa12");
  cmd->add_option("--scan", o->scan, "Scan or body mesh (PLY, STL, OBJ, OFF, 3MF, glTF)")
      ->required();
  CLI::Option* params = cmd->add_option("--params", o->params,
                                        "params.json from `exofit params` (axes, joints, t, b1)");
  CLI::Option* truth =
      cmd->add_option("--truth", o->truth, "Or a truth file with axes A1–A5, joint centres and t");
  params->excludes(truth);
  truth->excludes(params);
  cmd->add_option("--out", o->out, "Output folder (created if missing)")->required();
  cmd->add_option("--units", o->units, "Length unit of the scan")
      ->check(CLI::IsMember({"auto", "mm", "cm", "dm", "m"}))
      ->default_str("auto");
  cmd->add_option("--clearance", o->clearanceMm, "Gap g from the skin to inner surfaces, mm")
      ->check(CLI::Range(0.0, 30.0))
      ->default_str("2");
  cmd->add_option("--thickness", o->thicknessMm, "Wall w of shells and links, mm")
      ->check(CLI::Range(0.8, 20.0))
      ->default_str("3");
  cmd->add_option("--voxel", o->voxelMm, "Level-set resolution, mm")
      ->check(CLI::Range(0.1, 3.0))
      ->default_str("0.5");
  cmd->add_option("--material", o->material,
                  "Material for the mass (pa12, pla, petg, abs, pa11, tpu, 316l, ti64, alsi10mg)")
      ->default_str("pa12");
  cmd->add_option("--bearing", o->bearing,
                  "Bearing at J1, J2, J4, J5 (608, 688, 625, MR128, 623, MR105, MR85, MR63) or pin")
      ->default_str("688");
  cmd->add_option(
         "--skin", o->skin,
         "How the scan is closed: auto (fill the holes; alpha-wrap the filled scan when that "
         "leaves crossing faces; when a part fails on a filled scan, build every part "
         "again on the wrap and keep the better set), fill-first (as auto, but repair "
         "crossing faces before wrapping), fill (fill and repair, else fail) or wrap "
         "(fill, then alpha-wrap: about a minute)")
      ->check(CLI::IsMember({"auto", "fill-first", "fill", "wrap"}))
      ->default_str("auto");
  cmd->add_option("--ring-position", o->ringPositionMm,
                  "A3 ring centre from the GH centre along A3, mm (0: mid-arm)")
      ->check(CLI::NonNegativeNumber)
      ->default_str("0");
  cmd->add_option("--ring-clearance", o->ringClearanceMm, "Ring bore = t + this, mm (--truth only)")
      ->check(CLI::Range(0.0, 40.0))
      ->default_str("3");
  cmd->add_flag("--gap-maps", o->gapMaps, "Also write parts/NAME_gap.ply coloured by the fit");
  cmd->add_option("--only", o->only,
                  "Build only these parts (names as in parts.json, e.g. shoulder_link); "
                  "repeat or comma-separate")
      ->delimiter(',')
      ->check(CLI::IsMember(cadgen::serialPartNames()));
  addJsonFlag(*cmd, o->common);
  cmd->callback([o, params, truth, &runner] {
    if (params->count() + truth->count() == 0) throw CLI::RequiredError("--params or --truth");
    runner = [o] { return runCadgen(*o); };
  });
}

}  // namespace exofit::cli
