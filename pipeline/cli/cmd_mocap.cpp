// SPDX-License-Identifier: GPL-3.0-or-later
// exofit mocap FILE…: the anatomical workspace cloud from motion capture ([PM18] §4).
#include <fmt/format.h>

#include "cli_support.h"
#include "commands.h"
#include "exofit/io/mocap_io.h"
#include "exofit/io/point_cloud_io.h"
#include "exofit/workspace/anatomical_workspace.h"
#include "workspace_cli.h"

namespace exofit::cli {

namespace {

struct MocapOptions {
  std::vector<std::string> files;
  std::string preset = "auto";
  std::vector<std::string> plate;
  std::vector<std::string> plateAxes;
  std::vector<std::string> labAxes;
  std::vector<std::string> bracelet;
  std::vector<double> originOffsetMm;
  std::string side = "right";
  bool sideGiven = false;
  bool allowTruncated = false;
  std::string out;
  CommonOptions common;
};

Result<workspace::AnatomicalCloudOptions> cloudOptions(const MocapOptions& o,
                                                       const MarkerTrajectories& first,
                                                       std::string& presetName) {
  std::optional<Side> side = parseSide(o.side);
  if (!side) return fail(ErrorCode::InvalidArgument, "--side must be right or left");
  workspace::AnatomicalCloudOptions c;
  if (o.plate.empty() || o.bracelet.empty()) {
    // What the command line does not name comes from a preset.
    if (o.preset == "none")
      return fail(ErrorCode::InvalidArgument,
                  "without a preset, name the plate and bracelet markers (--plate A,B,C "
                  "--bracelet W1,W2,W3,W4)");
    Result<workspace::MarkerSetPreset> p = o.preset == "auto"
                                               ? workspace::detectMarkerSetPreset(first, *side)
                                               : workspace::findMarkerSetPreset(o.preset);
    if (!p) return std::unexpected(p.error());
    if (o.preset != "auto" && o.sideGiven && p->options.side != *side)
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("preset {} is for the {} arm, --side says {}", p->name,
                              sideName(p->options.side), sideName(*side)));
    c = p->options;
    side = c.side;
    presetName = std::string(p->name);
  }
  if (!o.plate.empty()) c.plate.markers = o.plate;
  if (!o.bracelet.empty()) c.bracelet.markers = o.bracelet;
  if (!o.plate.empty() || !o.bracelet.empty())
    presetName = presetName.empty() ? "custom" : presetName + " (with custom markers)";
  auto axes = [](const std::vector<std::string>& names, workspace::BodyAxis& a,
                 workspace::BodyAxis& b, std::string_view option) -> Status {
    if (names.empty()) return {};
    const auto pa = workspace::parseBodyAxis(names[0]);
    const auto pb = names.size() == 2 ? workspace::parseBodyAxis(names[1]) : std::nullopt;
    if (!pa || !pb)
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("{} takes two signed axes such as +z,+y", option));
    a = *pa;
    b = *pb;
    return {};
  };
  if (Status s = axes(o.plateAxes, c.plate.alongBC, c.plate.towardA, "--plate-axes"); !s)
    return std::unexpected(s.error());
  if (Status s = axes(o.labAxes, c.plate.labX, c.plate.labY, "--lab-axes"); !s)
    return std::unexpected(s.error());
  if (!o.originOffsetMm.empty()) {
    if (o.originOffsetMm.size() != 3)
      return fail(ErrorCode::InvalidArgument, "--origin-offset takes X,Y,Z in mm");
    c.plate.originOffsetMm =
        Eigen::Vector3d(o.originOffsetMm[0], o.originOffsetMm[1], o.originOffsetMm[2]);
  }
  c.side = *side;
  return c;
}

int runMocap(const MocapOptions& o) {
  for (const std::string& f : o.files)
    if (Status s = refuseToOverwriteInput(f, o.out); !s) return reportError(s.error(), o.common);
  io::MocapReadOptions read;
  read.truncated =
      o.allowTruncated ? io::TruncatedData::KeepCompleteFrames : io::TruncatedData::Fail;
  std::vector<Eigen::Vector3d> all;
  nlohmann::json files = nlohmann::json::array();
  std::optional<workspace::AnatomicalCloudOptions> options;
  std::string presetName;
  for (const std::string& file : o.files) {
    Result<io::LoadedMocap> m = io::readMocap(file, read);
    if (!m) return reportError(m.error(), o.common);
    if (!options) {
      Result<workspace::AnatomicalCloudOptions> c = cloudOptions(o, m->trajectories, presetName);
      if (!c) return reportError(withContext(c.error(), file), o.common);
      options = *c;
    }
    Result<workspace::AnatomicalCloud> cloud =
        workspace::computeAnatomicalCloud(m->trajectories, *options);
    if (!cloud) return reportError(withContext(cloud.error(), file), o.common);
    for (Eigen::Index i = 0; i < cloud->cloud.size(); ++i)
      all.push_back(cloud->cloud.points.row(i));
    for (const std::string& w : m->info.warnings) logWarning(fmt::format("{}: {}", file, w));
    files.push_back({{"file", file},
                     {"format", std::string(io::mocapFormatName(m->info.format))},
                     {"encoding", m->info.encoding},
                     {"frames", cloud->framesTotal},
                     {"points", cloud->cloud.size()},
                     {"skipped_missing_plate", cloud->framesMissingPlate},
                     {"skipped_missing_bracelet", cloud->framesMissingBracelet},
                     {"one_diagonal", cloud->framesOneDiagonal},
                     {"plate_distortion_mm", cloud->plateDistortionMm},
                     {"diagonal_gap_mean_mm", cloud->diagonalGapMeanMm},
                     {"diagonal_gap_max_mm", cloud->diagonalGapMaxMm},
                     {"frame_rate_hz", m->trajectories.frameRateHz},
                     {"warnings", m->info.warnings}});
    if (!o.common.json)
      fmt::print(
          "{}: {} frames, {} points ({} without the plate, {} without the bracelet, {} on one "
          "diagonal); plate distortion {:.2f} mm\n",
          file, cloud->framesTotal, cloud->cloud.size(), cloud->framesMissingPlate,
          cloud->framesMissingBracelet, cloud->framesOneDiagonal, cloud->plateDistortionMm);
  }
  PointCloud merged;
  merged.points.resize(static_cast<Eigen::Index>(all.size()), 3);
  for (size_t i = 0; i < all.size(); ++i) merged.points.row(static_cast<Eigen::Index>(i)) = all[i];
  if (Status s = io::writePointCloud(o.out, merged); !s) return reportError(s.error(), o.common);
  if (o.common.json) {
    printJson({{"status", "ok"},
               {"out", o.out},
               {"points", merged.size()},
               {"preset", presetName},
               {"plate", options->plate.markers},
               {"plate_axes",
                {std::string(workspace::bodyAxisName(options->plate.alongBC)),
                 std::string(workspace::bodyAxisName(options->plate.towardA))}},
               {"bracelet", options->bracelet.markers},
               {"side", std::string(sideName(options->side))},
               {"frame", kBaseFrameDescription},
               {"files", files}});
  } else {
    fmt::print("wrote {} points ({} marker set; plate {}, bracelet {}) to {}\n", merged.size(),
               presetName, fmt::join(options->plate.markers, ","),
               fmt::join(options->bracelet.markers, ","), o.out);
  }
  return kExitOk;
}

}  // namespace

void addMocapCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<MocapOptions>();
  CLI::App* cmd = app.add_subcommand(
      "mocap", "Turn motion-capture recordings into the anatomical workspace cloud (mm)");
  cmd->footer(
      "Reads C3D, OpenSim TRC or Vicon CSV exports. In every frame the plate markers give the\n"
      "reference frame ([PM18] §4) and the bracelet gives the tracked point; the points of all\n"
      "files are merged, in the kinematic base frame (x lateral toward the arm, y anterior,\n"
      "z up; mm). Frames missing a plate marker or a whole bracelet diagonal are skipped and\n"
      "counted.\n"
      "Plate: three markers A,B,C; the origin is A, B->C points along the first --plate-axes\n"
      "axis (default +z), the line BC->A along the second (default +y), as for an ISB thorax\n"
      "triangle IJ, mid PX-T8, mid IJ-C7. The paper's back plate (top vertex, two lower\n"
      "corners): --plate TOP,LOWER_MEDIAL,LOWER_LATERAL --plate-axes +x,+z. One marker: the\n"
      "origin only, lab axes mapped by --lab-axes.\n"
      "Bracelet: four markers W1,W2,W3,W4 around a square (diagonals W1-W3, W2-W4): the mean\n"
      "of both diagonal midpoints, one midpoint when a diagonal drops out; or two markers (one\n"
      "diagonal), or one marker.\n"
      "Presets (--preset): seth2019-right, pyomeca-irsst-right, plug-in-gait-right/left,\n"
      "qualisys-right/left, ue-adl-right/left; 'auto' picks the first that fits "
      "(docs/workspace.md).\n"
      "Example: exofit mocap trial1.c3d trial2.c3d --plate CLAV,T10,C7 --bracelet RWRA,RWRB "
      "--out human.ply --json");
  cmd->add_option("files", o->files, "Recordings (.c3d, .trc, .csv)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Output cloud (.ply, .xyz, .csv, .pcd), mm")->required();
  cmd->add_option("--preset", o->preset, "Marker set: auto, none or a preset name")
      ->default_str("auto");
  cmd->add_option("--plate", o->plate, "Plate markers A,B,C (or one origin marker)")
      ->delimiter(',');
  cmd->add_option("--plate-axes", o->plateAxes, "Body axes of B->C and of BC->A (default +z,+y)")
      ->delimiter(',');
  cmd->add_option("--lab-axes", o->labAxes,
                  "One-marker plate: body axes of lab +X and +Y (default +x,+y)")
      ->delimiter(',');
  cmd->add_option("--bracelet", o->bracelet, "Bracelet markers W1,W2,W3,W4 (or 2, or 1)")
      ->delimiter(',');
  cmd->add_option("--origin-offset", o->originOffsetMm, "Move the origin by X,Y,Z mm (body axes)")
      ->delimiter(',');
  cmd->add_option("--side", o->side, "Recorded arm")
      ->check(CLI::IsMember({"right", "left"}))
      ->default_str("right");
  cmd->add_flag("--allow-truncated", o->allowTruncated,
                "Keep the complete frames of a file shorter than its header says");
  addJsonFlag(*cmd, o->common);
  cmd->callback([o, cmd, &runner] {
    o->sideGiven = cmd->count("--side") > 0;
    runner = [o] { return runMocap(*o); };
  });
}

}  // namespace exofit::cli
