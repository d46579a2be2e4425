// SPDX-License-Identifier: GPL-3.0-or-later
// exofit landmarks SCAN --out LANDMARKS.json: the method's landmarks, axes and joint centres.
#include <fmt/format.h>

#include <filesystem>

#include "cli_support.h"
#include "commands.h"
#include "exofit/io/body_frame_json.h"
#include "exofit/io/file_hash.h"
#include "exofit/io/landmark_overrides_json.h"
#include "exofit/io/landmarks_json.h"
#include "exofit/io/mesh_io.h"
#include "exofit/landmarks/landmark_stage.h"
#include "exofit/pipeline/version.h"
#include "kinematics_json.h"

namespace exofit::cli {

namespace {

struct LandmarksCommandOptions {
  std::string scan;
  std::string out;
  std::string side = "auto";
  std::string units = "auto";
  std::string frame;
  std::string overrides;
  std::string p4 = "vertical";
  std::string l3 = "toward_shoulder";
  std::string axilla = "anterior";
  std::string gh = std::string(ghRuleName(LandmarkOptions{}.gh));
  std::string elbow = std::string(elbowRuleName(LandmarkOptions{}.elbow));
  std::string wrist = std::string(wristRuleName(LandmarkOptions{}.wrist));
  double ghDepth = LandmarkOptions{}.ghDepthFraction;
  std::string debug;
  CommonOptions common;
};

int runLandmarks(const LandmarksCommandOptions& o) {
  if (Status s = refuseToOverwriteInput(o.scan, o.out); !s) return reportError(s.error(), o.common);
  io::MeshReadOptions read;
  if (o.units != "auto") read.units = parseUnit(o.units);
  read.requireManifold = false;  // scan reconstructions often have a few non-manifold edges
  const Result<io::LoadedMesh> loaded = io::readMesh(o.scan, read);
  if (!loaded) return reportError(loaded.error(), o.common);
  const Result<std::string> sha = io::sha256File(o.scan);
  if (!sha) return reportError(sha.error(), o.common);

  LandmarkOptions options;
  options.side = *parseSideRequest(o.side);
  options.p4 = *parseP4Reading(o.p4);
  options.l3 = *parseL3Sense(o.l3);
  options.axilla = *parseAxillaProjection(o.axilla);
  options.gh = *parseGhRule(o.gh);
  options.elbow = *parseElbowRule(o.elbow);
  options.wrist = *parseWristRule(o.wrist);
  options.ghDepthFraction = o.ghDepth;
  if (!o.frame.empty()) {
    const Result<io::GivenFrame> frame = io::readFrame(o.frame);
    if (!frame) return reportError(frame.error(), o.common);
    options.givenFrame = BodyFrame{frame->bodyFromScan, frame->side.value_or(Side::Right), 1.0};
    if (frame->side && options.side == SideRequest::Auto)
      options.side = *frame->side == Side::Left ? SideRequest::Left : SideRequest::Right;
  }
  LandmarkOverrides overrides;
  if (!o.overrides.empty()) {
    std::string named;
    const Result<LandmarkOverrides> given = io::readOverrides(o.overrides, &named);
    if (!given) return reportError(given.error(), o.common);
    if (!named.empty() && named != *sha)
      return reportError(
          Error{ErrorCode::SchemaMismatch,
                fmt::format("{}: the overrides were placed on another scan (scan_sha256 {}…, this "
                            "scan {}…); remove scan_sha256 to use them anyway",
                            o.overrides, named.substr(0, 12), sha->substr(0, 12))},
          o.common);
    overrides = *given;
  }

  // io has scaled the scan to mm already (its unit found from the file or its size).
  const landmarks::LandmarkStageOptions stage{.detection = options,
                                              .unit = LengthUnit::Millimetre,
                                              .overrides = overrides,
                                              .pictures = o.debug.empty()
                                                              ? landmarks::DebugPictures::None
                                                              : landmarks::DebugPictures::Files,
                                              .debugDir = o.debug};
  const Result<landmarks::LandmarkStageOutput> found =
      landmarks::runLandmarkStage(loaded->mesh, stage, terminalProgress());
  if (!found) return reportError(withContext(found.error(), o.scan), o.common);
  const LandmarkResult& r = found->result;
  io::LandmarksDocument doc{.result = r,
                            .scanFile = o.scan,
                            .scanSha256 = *sha,
                            .scanUnit = loaded->units.unit,
                            .scanUnitInferred = loaded->unitSource == io::UnitSource::Inferred,
                            .generator = fmt::format("exofit {}", pipeline::kVersion)};
  if (Status s = io::writeLandmarks(o.out, doc); !s) return reportError(s.error(), o.common);

  nlohmann::json measures = nullptr;
  if (const auto& m = r.parameterMeasures)
    measures = {{"back_plate_mm", vec3Json(m->backPlateMm)},
                {"ring_fraction", m->ringFraction},
                {"upper_arm_half_thickness_mm", m->upperArmHalfThicknessMm}};
  if (o.common.json) {
    nlohmann::json lms = nlohmann::json::object();
    for (const auto& [id, l] : r.landmarks)
      lms[std::string(landmarkName(id))] = {{"position_mm", vec3Json(l.positionMm)},
                                            {"confidence", l.confidence},
                                            {"source", std::string(landmarkSourceName(l.source))},
                                            {"measure", l.measure}};
    printJson({{"status", "ok"},
               {"output", o.out},
               {"scan", o.scan},
               {"scan_sha256", *sha},
               {"scan_unit", std::string(unitName(loaded->units.unit))},
               {"side", std::string(sideName(r.frame.side))},
               {"frame_confidence", r.frame.confidence},
               {"detection_status", std::string(detectionStatusName(r.status))},
               {"overall_confidence", r.overallConfidence},
               {"landmarks", lms},
               {"joint_centres_mm",
                {{"SC", vec3Json(r.joints.scMm)},
                 {"GH", vec3Json(r.joints.ghMm)},
                 {"elbow", vec3Json(r.joints.elbowMm)},
                 {"wrist", vec3Json(r.joints.wristMm)}}},
               {"parameter_measures", measures},
               {"warnings", r.warnings}});
    return kExitOk;
  }
  fmt::print("{}: {} arm, frame confidence {:.2f}, status {}, overall confidence {:.2f}\n", o.scan,
             sideName(r.frame.side), r.frame.confidence, detectionStatusName(r.status),
             r.overallConfidence);
  fmt::print("  landmarks (scan frame, mm):\n");
  for (const auto& [id, l] : r.landmarks)
    fmt::print("    {:<8} {:9.1f} {:9.1f} {:9.1f}   confidence {:.2f}  {}{}\n", landmarkName(id),
               l.positionMm.x(), l.positionMm.y(), l.positionMm.z(), l.confidence, l.measure,
               l.source == LandmarkSource::Override ? "  [override]" : "");
  const auto joint = [](std::string_view name, const Eigen::Vector3d& p) {
    fmt::print("    {:<8} {:9.1f} {:9.1f} {:9.1f}\n", name, p.x(), p.y(), p.z());
  };
  fmt::print("  joint centres (scan frame, mm):\n");
  joint("SC", r.joints.scMm);
  joint("GH", r.joints.ghMm);
  joint("elbow", r.joints.elbowMm);
  joint("wrist", r.joints.wristMm);
  if (const auto& m = r.parameterMeasures) {
    joint("plate", m->backPlateMm);
    fmt::print("  upper-arm half-thickness t {:.1f} mm at {:.0f} % of GH → elbow\n",
               m->upperArmHalfThicknessMm, 100.0 * m->ringFraction);
  }
  for (const auto& w : r.warnings) fmt::print("  warning: {}\n", w);
  fmt::print("  written: {}{}\n", o.out,
             o.debug.empty() ? "" : fmt::format(" (pictures in {})", o.debug));
  return kExitOk;
}

}  // namespace

void addLandmarksCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<LandmarksCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "landmarks",
      "Find the landmarks P1-P11, the joint axes A1-A5 and the joint centres on a body scan");
  cmd->footer(
      "The scan: torso and one arm (30-40 deg abduction, elbow bent ~90 deg, forearm forward),\n"
      "in any orientation and unit. exofit finds the body frame, the scanned arm, then places\n"
      "P1 (SC bulge), P2-P4 (coronal silhouette, [PM18] Fig. 5b), P5/P6/P4' (GH centre), P7\n"
      "(olecranon), P8 (wrist), P9/P10/P11 (elbow fold) and A1-A5 by the rules of\n"
      "docs/landmarks.md. Every landmark gets a confidence; a failure names the landmark.\n"
      "P4', P11 and P8 follow by default the rules measured best (docs/accuracy.md); the\n"
      "paper's rules: --gh deltoid_midpoint --elbow fold_line --wrist section_centroid.\n"
      "Output: LANDMARKS.json (docs/formats.md), coordinates in the scan's frame, mm.\n"
      "Corrections: --override FILE with hand-placed points (docs/formats.md); everything built\n"
      "on an overridden landmark is recomputed.\n"
      "Exit codes: 0 ok, 2 bad usage, 3 bad input (not a body, arm down, wrong side, empty).\n"
      "Example: exofit landmarks scan.ply --out scan.landmarks.json --debug dbg/");
  cmd->add_option("scan", o->scan, "Body scan (STL, PLY, OBJ, OFF, 3MF, glTF)")->required();
  cmd->add_option("--out", o->out, "LANDMARKS.json to write")->required();
  cmd->add_option("--side", o->side, "Scanned arm; auto finds the arm in the scan posture")
      ->check(CLI::IsMember({"auto", "left", "right"}))
      ->default_str("auto");
  cmd->add_option("--units", o->units, "Length unit of the scan file (auto: from its size)")
      ->check(CLI::IsMember({"auto", "mm", "cm", "dm", "m"}))
      ->default_str("auto");
  cmd->add_option("--frame", o->frame,
                  "Body frame to use instead of detecting it (exofit.frame JSON, or a previous "
                  "LANDMARKS.json)");
  cmd->add_option("--override", o->overrides,
                  "Hand-placed landmarks (exofit.landmark_overrides JSON)");
  cmd->add_option("--p4", o->p4,
                  "Reading of the P4 rule: vertical = L2 ∩ horizontal through P3 (default, "
                  "measured best), midpoint = middle of P2-P3")
      ->check(CLI::IsMember({"midpoint", "vertical"}))
      ->default_str("vertical");
  cmd->add_option("--l3", o->l3, "Sense of the 45 deg turn of L2 about P2")
      ->check(CLI::IsMember({"toward_shoulder", "toward_neck"}))
      ->default_str("toward_shoulder");
  cmd->add_option("--axilla", o->axilla,
                  "Coronal projection for P2: anterior half (anterior fold) or full body")
      ->check(CLI::IsMember({"anterior", "full"}))
      ->default_str("anterior");
  cmd->add_option("--gh", o->gh,
                  "GH centre P4' on A2: humerus_axis = where the arm's fitted humeral axis "
                  "meets A2 (default, measured better: docs/accuracy.md), deltoid_midpoint = "
                  "middle of P5-P6 (the paper's rule, [PM18])")
      ->check(CLI::IsMember({"humerus_axis", "deltoid_midpoint"}))
      ->default_str(o->gh);
  cmd->add_option(
         "--gh-depth", o->ghDepth,
         "Depth of P4' on A2 as the fraction of the way from P6 (0, behind) to P5 (1, "
         "in front); 0.5 is the paper's midpoint, 0.56 measured better (docs/landmarks.md, "
         "Choices)")
      ->check(CLI::Range(0.0, 1.0))
      ->default_str(fmt::format("{}", o->ghDepth));
  cmd->add_option("--elbow", o->elbow,
                  "Elbow centre P11 on A3: axes_crossing = where the humerus and forearm axes "
                  "meet (default, measured better), fold_line = A3 x L6 through the fold "
                  "corners (the paper's rule, [PM18])")
      ->check(CLI::IsMember({"axes_crossing", "fold_line"}))
      ->default_str(o->elbow);
  cmd->add_option("--wrist", o->wrist,
                  "Wrist centre P8 in the narrowest forearm section: forearm_axis = where the "
                  "fitted forearm axis crosses it (default, measured: docs/accuracy.md), "
                  "section_centroid = its centroid")
      ->check(CLI::IsMember({"forearm_axis", "section_centroid"}))
      ->default_str(o->wrist);
  cmd->add_option("--debug", o->debug, "Folder for the debug pictures (PNG)");
  addJsonFlag(*cmd, o->common);
  cmd->callback([o, &runner] { runner = [o] { return runLandmarks(*o); }; });
}

}  // namespace exofit::cli
