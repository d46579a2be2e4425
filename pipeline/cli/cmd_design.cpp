// SPDX-License-Identifier: GPL-3.0-or-later
// exofit design SCAN --out DIR: the whole pipeline on one scan (pipeline/design.h).
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

#include "cli_support.h"
#include "commands.h"
#include "exofit/pipeline/design.h"

namespace exofit::cli {

namespace {

struct DesignCommandOptions {
  std::string scan;
  std::string out;
  std::string side = "auto";
  std::string units = "auto";
  std::string device;
  std::string overrides;
  std::string mocap;
  std::string markerPreset;
  std::string subject;
  std::string shoulder = "serial";
  std::string skin = "auto";
  long poses = 100000;
  double voxelMm = 1.0;
  bool noCache = false;
  bool skipParts = false;
  bool quiet = false;
  CommonOptions common;
};

nlohmann::json stagesJson(const pipeline::DesignResult& r) {
  nlohmann::json stages = nlohmann::json::array();
  for (const pipeline::StageRun& s : r.stages) {
    nlohmann::json outputs = nlohmann::json::array();
    for (const auto& p : s.outputs) outputs.push_back(p.generic_string());
    stages.push_back({{"stage", std::string(pipeline::designStageName(s.stage))},
                      {"outcome", std::string(pipeline::stageOutcomeName(s.outcome))},
                      {"seconds", s.seconds},
                      {"note", s.note},
                      {"outputs", outputs}});
  }
  return stages;
}

nlohmann::json figuresJson(const pipeline::DesignFigures& f) {
  return {{"side", f.side},
          {"d_mm", {f.d1Mm, f.d2Mm, f.d3Mm, f.d4Mm}},
          {"t_mm", f.tMm},
          {"landmark_status", f.landmarkStatus},
          {"landmark_confidence", f.landmarkConfidence},
          {"human_volume_m3", f.humanVolumeM3},
          {"device_volume_m3", f.deviceVolumeM3},
          {"intersection_m3", f.intersectionM3},
          {"p0", f.p0},
          {"p1", f.p1},
          {"part_count", f.partCount},
          {"gate_failures", f.gateFailures},
          {"fit_failures", f.fitFailures}};
}

int runDesignCommand(const DesignCommandOptions& o) {
  pipeline::DesignOptions options;
  options.scan = o.scan;
  options.outDir = o.out;
  options.side = *parseSideRequest(o.side);
  if (o.units != "auto") options.units = parseUnit(o.units);
  options.device = o.device;
  options.overrides = o.overrides;
  options.mocap = o.mocap;
  options.markerPreset = o.markerPreset;
  options.subjectId = o.subject;
  options.workspacePoses = o.poses;
  options.useCache = !o.noCache;
  options.skipParts = o.skipParts;
  options.partVoxelMm = o.voxelMm;
  options.skin =
      o.skin == "fill-first" ? pipeline::SkinChoice::FillFirst : pipeline::SkinChoice::Auto;
  options.shoulder = o.shoulder == "scissors" ? pipeline::ShoulderChoice::Scissors
                                              : pipeline::ShoulderChoice::Serial;

  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const bool lines = !o.quiet;
  const ProgressCallback bar = terminalProgress();
  const auto progress = [&](pipeline::DesignStage stage, double fraction, std::string_view note) {
    const int index = static_cast<int>(stage) + 1;
    const std::string label =
        fmt::format("[{}/{}] {}", index, pipeline::kDesignStageCount, designStageName(stage));
    if (fraction < 1.0) {
      if (tty && lines) bar(label, fraction);
      return;
    }
    if (tty && lines) bar(label, 1.0);
    if (lines)
      std::fprintf(stderr, "exofit: %s: %.*s\n", label.c_str(), static_cast<int>(note.size()),
                   note.data());
  };
  auto result = pipeline::runDesign(options, progress);
  if (!result) return reportError(result.error(), o.common);
  if (o.common.json) {
    nlohmann::json doc = {{"status", result->failure ? "error" : "ok"},
                          {"scan", o.scan},
                          {"output_dir", o.out},
                          {"report", result->report.empty() ? "" : result->report.string()},
                          {"seconds", result->seconds},
                          {"stages", stagesJson(*result)},
                          {"figures", figuresJson(result->figures)}};
    if (result->failure) doc["error"] = errorJson(*result->failure);
    printJson(doc);
  } else if (!result->failure) {
    fmt::print("Design of {} written to {} in {:.1f} s.\nOpen the report: {}\n", o.scan, o.out,
               result->seconds, result->report.string());
  }
  if (result->failure) {
    if (!o.common.json) {
      std::fprintf(stderr, "exofit: error: %s\n", result->failure->message.c_str());
      if (!result->report.empty())
        std::fprintf(stderr, "exofit: the report of what was done is %s\n",
                     result->report.string().c_str());
    }
    return exitCodeFor(result->failure->code);
  }
  return kExitOk;
}

}  // namespace

void addDesignCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<DesignCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "design", "The whole pipeline on one scan: landmarks, parameters, workspaces, parts, report");
  cmd->footer(
      "Runs five stages into DIR, each cached by what it read and how it was asked, so a re-run\n"
      "after a landmark override (--override) recomputes only what depends on it:\n"
      "  1 landmarks  landmarks.json, landmarks/*.png (debug pictures)\n"
      "  2 params     params.json (d1-d4, t, Table 1 lengths, joint ranges)\n"
      "  3 workspace  workspace/: clouds, hulls (PLY), fit.json, the P(k) plot (SVG, PNG)\n"
      "  4 parts      parts/*.stl, assembly.3mf, parts.json (print gate of every part)\n"
      "  5 report     report.html: open it in a browser (works offline), log.txt\n"
      "The human workspace comes from --mocap (a C3D/TRC/CSV trial of the subject) or, without\n"
      "it, from the subject's own chain with normal human joint ranges (docs/design.md).\n"
      "DIR/.cache also keeps what an override leaves alone: the closed skin, each part under\n"
      "what it is made from (a re-run builds only the parts the override reaches) and the body\n"
      "frame. Stages 3 and 4 run side by side.\n"
      "A failing stage stops the run with its error and exit code (3 and 4 do not stop each\n"
      "other); what earlier stages wrote stays valid and the report shows how far the run got.\n"
      "Exit codes: 0 ok, 2 bad usage, 3 bad input, 4 a stage failed.\n"
      "Example: exofit design samples/subject_a.ply --out out/subject_a\n"
      "         exofit design samples/subject_a.ply --out out/subject_a --override override.json");
  cmd->add_option("scan", o->scan, "Body scan: STL, PLY, OBJ, OFF, 3MF, glTF/GLB")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Output folder (created; re-runs reuse what is unchanged)")
      ->required();
  cmd->add_option("--side", o->side, "Scanned arm")
      ->check(CLI::IsMember({"auto", "left", "right"}))
      ->capture_default_str();
  cmd->add_option("--units", o->units, "Length unit of the scan file (auto: from its size)")
      ->check(CLI::IsMember({"auto", "mm", "cm", "dm", "m"}))
      ->capture_default_str();
  cmd->add_option("--device", o->device, "Device configuration DEVICE.json (default: papers')")
      ->check(CLI::ExistingFile);
  cmd->add_option("--override", o->overrides,
                  "Hand-placed landmarks (the report's correction mode downloads this file)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--mocap", o->mocap, "Motion-capture trial of the subject (C3D, TRC, CSV)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--markers", o->markerPreset, "Marker-name preset of --mocap (default: detect)");
  cmd->add_option("--subject", o->subject, "Subject id in params.json (default: scan file stem)");
  cmd->add_option("--poses", o->poses,
                  "Sobol poses per workspace sweep (human and each device variant)")
      ->check(CLI::Range(1000L, 5000000L))
      ->capture_default_str();
  cmd->add_option("--shoulder", o->shoulder,
                  "Shoulder of the parts: serial joint bosses ([PM18]) or the scissors mechanism "
                  "([C19])")
      ->check(CLI::IsMember({"serial", "scissors"}))
      ->capture_default_str();
  cmd->add_option("--skin", o->skin,
                  "How the scan is closed for the parts: auto (fill its holes; the alpha wrap, "
                  "about 50 s, when that leaves crossing faces) or fill-first (also repair "
                  "crossing faces, about 1 s, and rebuild every part on the wrap only when one "
                  "fails: faster when the filled scan holds, slower when it does not; "
                  "docs/cadgen.md)")
      ->check(CLI::IsMember({"auto", "fill-first"}))
      ->capture_default_str();
  cmd->add_option("--voxel", o->voxelMm,
                  "Resolution of the skin-fitted parts, mm (finer is slower: 0.5 mm takes about "
                  "8x the time of 1 mm)")
      ->check(CLI::Range(0.2, 3.0))
      ->capture_default_str();
  cmd->add_flag("--skip-parts", o->skipParts,
                "Stop before the parts stage: landmarks, parameters, fit and report in seconds, "
                "to check a scan before making parts");
  cmd->add_flag("--no-cache", o->noCache, "Recompute every stage");
  cmd->add_flag("--quiet", o->quiet, "No per-stage lines on stderr");
  addJsonFlag(*cmd, o->common);
  cmd->callback([&runner, o] { runner = [o] { return runDesignCommand(*o); }; });
}

}  // namespace exofit::cli
