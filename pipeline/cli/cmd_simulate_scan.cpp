// SPDX-License-Identifier: GPL-3.0-or-later
// exofit simulate-scan BODY: what a handheld structured-light scanner makes of a clean body mesh.
#include <fmt/format.h>

#include <filesystem>
#include <system_error>

#include "cli_support.h"
#include "commands.h"
#include "exofit/io/mesh_io.h"
#include "exofit/io/truth_json.h"
#include "exofit/mannequin/scan_simulator.h"
#include "exofit/pipeline/version.h"

namespace exofit::cli {

namespace {

struct SimulateScanOptions {
  std::string body;
  std::string truth;
  std::string out;
  std::string truthOut;
  std::string bodyUnits = "truth";
  std::string units = "mm";
  std::vector<std::string> crop;
  bool noTransform = false;
  double spacingMm = 2.0;
  double noiseMm = 1.0;
  double noiseCorrelationMm = 10.0;
  double standoffMm = 600.0;
  double maxIncidenceDeg = 70.0;
  double armRingStepMm = 0.0;
  std::uint64_t seed = 1;
  CommonOptions common;
};

nlohmann::json rigidJson(const Rigid3& t) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(t.matrix()(r, c));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json reportJson(const mannequin::ScanSimulationReport& r) {
  return {{"views", r.views},
          {"views_with_samples", r.viewsWithSamples},
          {"rays_cast", r.raysCast},
          {"range_samples", r.rangeSamples},
          {"rejected_incidence", r.rejectedIncidence},
          {"rejected_range", r.rejectedRange},
          {"truncation_mm", r.truncationMm},
          {"fused_voxels", r.fusedVoxels},
          {"cropped_faces", r.croppedFaces},
          {"repaired_faces", r.repairedFaces},
          {"debris_faces", r.debrisFaces},
          {"filled_holes", r.filledHoles},
          {"pieces", r.pieces},
          {"holes", r.holes},
          {"surface_area_mm2", r.surfaceAreaMm2},
          {"input_area_mm2", r.inputAreaMm2}};
}

Result<mannequin::ScanSimulatorOptions> simulatorOptions(const SimulateScanOptions& o) {
  mannequin::ScanSimulatorOptions s;
  s.spacingMm = o.spacingMm;
  s.noiseMm = o.noiseMm;
  s.noiseCorrelationMm = o.noiseCorrelationMm;
  s.standoffMm = o.standoffMm;
  s.maxIncidenceDeg = o.maxIncidenceDeg;
  s.armRingStepMm = o.armRingStepMm;
  s.seed = o.seed;
  s.frame = o.noTransform ? mannequin::ScanFrame::Input : mannequin::ScanFrame::RandomRigid;
  s.outputUnit = o.units == "m" ? LengthUnit::Metre : LengthUnit::Millimetre;
  for (const std::string& c : o.crop) {
    if (c == "head")
      s.crop.push_back(mannequin::CropRegion::Head);
    else if (c == "below-chest")
      s.crop.push_back(mannequin::CropRegion::BelowChest);
    else if (c != "none")
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("--crop: unknown region '{}'; use head, below-chest or both "
                              "(comma-separated)",
                              c));
  }
  s.progress = terminalProgress();
  return s;
}

int runSimulateScan(const SimulateScanOptions& o) {
  for (const auto& [input, output] :
       {std::pair{o.body, o.out}, std::pair{o.truth, o.out}, std::pair{o.body, o.truthOut},
        std::pair{o.truth, o.truthOut}})
    if (Status ok = refuseToOverwriteInput(input, output); !ok)
      return reportError(ok.error(), o.common);
  if (std::filesystem::absolute(o.out) == std::filesystem::absolute(o.truthOut))
    return reportError(Error{ErrorCode::InvalidArgument,
                             "--out and --truth-out name the same file; give two paths"},
                       o.common);
  const Result<mannequin::ScanSimulatorOptions> options = simulatorOptions(o);
  if (!options) return reportError(options.error(), o.common);

  const Result<SubjectTruth> truth = io::readTruth(o.truth);
  if (!truth) return reportError(truth.error(), o.common);
  io::MeshReadOptions read;
  // The truth says in which unit its mesh is; --body-units overrides it, "auto" infers it.
  if (o.bodyUnits == "truth")
    read.units = truth->meshUnit;
  else if (o.bodyUnits != "auto")
    read.units = parseUnit(o.bodyUnits);
  const Result<io::LoadedMesh> body = io::readMesh(o.body, read);
  if (!body) return reportError(body.error(), o.common);

  Result<mannequin::SimulatedScan> scan = mannequin::simulateScan(body->mesh, *truth, *options);
  if (!scan) return reportError(withContext(scan.error(), o.body), o.common);
  scan->truth.generator = fmt::format("exofit simulate-scan {}", pipeline::kVersion);
  scan->truth.provenance["body_file"] = std::filesystem::path(o.body).filename().string();

  if (Status ok = io::writeMesh(o.out, mannequin::meshInUnit(scan->mesh, options->outputUnit),
                                options->outputUnit);
      !ok)
    return reportError(ok.error(), o.common);
  if (Status ok = io::writeTruth(o.truthOut, scan->truth); !ok) {
    std::error_code ignored;
    std::filesystem::remove(o.out, ignored);  // no scan without its truth
    return reportError(ok.error(), o.common);
  }

  const mannequin::ScanSimulationReport& r = scan->report;
  if (o.common.json) {
    printJson({{"status", "ok"},
               {"body", o.body},
               {"scan", o.out},
               {"truth", o.truthOut},
               {"units", std::string(unitName(options->outputUnit))},
               {"vertices", scan->mesh.vertexCount()},
               {"faces", scan->mesh.faceCount()},
               {"scan_from_body_mesh_mm", rigidJson(scan->scanFromInput)},
               {"report", reportJson(r)}});
    return kExitOk;
  }
  fmt::print(
      "{} → {} ({})\n  {} views, {} range samples ({} too oblique, {} out of range)\n"
      "  mesh: {} vertices, {} faces, {} piece(s), {} hole(s)/rim(s), {:.1f} % of the body's "
      "area\n  truth: {}\n",
      o.body, o.out, unitName(options->outputUnit), r.views, r.rangeSamples, r.rejectedIncidence,
      r.rejectedRange, scan->mesh.vertexCount(), scan->mesh.faceCount(), r.pieces, r.holes,
      r.inputAreaMm2 > 0 ? 100.0 * r.surfaceAreaMm2 / r.inputAreaMm2 : 0.0, o.truthOut);
  return kExitOk;
}

}  // namespace

void addSimulateScanCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<SimulateScanOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate-scan",
      "Turn a clean body mesh into what a handheld structured-light scanner gives, with its truth");
  cmd->footer(
      "What it does: a scanner travels a helical path around the standing subject (three sweeps:\n"
      "level, looking down 40°, looking up 35°; 0.6 m working distance, 30°×21° field of view,\n"
      "0.4–1 m depth range), and with --arm-ring-step rings of views round the scanned forearm.\n"
      "Surface hidden from every view (armpit, between a hanging arm and\n"
      "the torso) or met at more than --max-incidence stays a hole. Each sample's depth gets a\n"
      "Gaussian error of σ = --noise along its ray, correlated over --noise-correlation mm of the\n"
      "body; the range images are fused into a truncated signed distance field (voxel = "
      "--spacing)\n"
      "and meshed only where observed. The result is moved by a random rigid transform (unless\n"
      "--no-transform) and written in --units; TRUTH2 holds the truth in the scan's frame (mm).\n"
      "The body's unit is taken from TRUTH's mesh_unit unless --body-units says otherwise.\n"
      "Same --seed, same files byte for byte. Model and defaults: docs/scan_simulator.md.\n"
      "Exit codes: 0 ok, 2 bad usage, 3 bad input, 4 processing failed.\n"
      "Example: exofit simulate-scan body.ply --truth body.truth.json --out scan.ply \\\n"
      "           --truth-out scan.truth.json --noise 1 --crop head --units m --seed 7");
  cmd->add_option("body", o->body, "Clean body mesh (closed or nearly), e.g. from exofit mannequin")
      ->required();
  cmd->add_option("--truth", o->truth, "Truth file of the body (body frame, side, joints)")
      ->required();
  cmd->add_option("--out", o->out, "Scan mesh to write (.ply binary, .stl, .obj, .off)")
      ->required();
  cmd->add_option("--truth-out", o->truthOut, "Truth file to write, in the scan's frame")
      ->required();
  cmd->add_option("--spacing", o->spacingMm,
                  "Sample spacing and fusion voxel size, mm (0.5–10; scanners 1–3)")
      ->default_val(2.0);
  cmd->add_option("--noise", o->noiseMm, "σ of the depth error along each ray, mm (0–10)")
      ->default_val(1.0);
  cmd->add_option("--noise-correlation", o->noiseCorrelationMm,
                  "Correlation length of the depth error over the body, mm; 0: independent per "
                  "sample (fusion then averages it away)")
      ->default_val(10.0);
  cmd->add_option("--standoff", o->standoffMm, "Working distance camera → surface, mm")
      ->default_val(600.0);
  cmd->add_option("--max-incidence", o->maxIncidenceDeg,
                  "Rays meeting the surface more obliquely than this return nothing, degrees")
      ->default_val(70.0);
  cmd->add_option("--arm-ring-step", o->armRingStepMm,
                  "After the sweeps, circle the scanned forearm with a ring of 12 views every this "
                  "many mm from the elbow to 60 mm past the wrist (100 is a good value); 0: the "
                  "sweeps alone, which see much of a forearm held forward only from too near")
      ->default_val(0.0);
  cmd->add_option("--crop", o->crop,
                  "Trim the reconstruction: head (above SC + 60 mm), below-chest (torso below "
                  "SC − 200 mm, the scanned arm kept); comma-separated")
      ->delimiter(',');
  cmd->add_option("--units", o->units, "Length unit of the written scan")
      ->check(CLI::IsMember({"mm", "m"}))
      ->default_str("mm");
  cmd->add_option("--body-units", o->bodyUnits,
                  "Length unit of BODY: truth (its mesh_unit), auto (infer) or mm/cm/dm/m")
      ->check(CLI::IsMember({"truth", "auto", "mm", "cm", "dm", "m"}))
      ->default_str("truth");
  cmd->add_flag("--no-transform", o->noTransform,
                "Keep the body mesh's frame instead of a random rigid transform");
  cmd->add_option("--seed", o->seed, "Seed of the noise and the transform")->default_val(1);
  addJsonFlag(*cmd, o->common);
  cmd->callback([o, &runner] { runner = [o] { return runSimulateScan(*o); }; });
}

}  // namespace exofit::cli
