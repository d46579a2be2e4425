// SPDX-License-Identifier: GPL-3.0-or-later
// exofit workspace: the device's analytical workspace cloud, a sweep of its joint ranges
// ([PM18] §4, Table 4).
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <numbers>

#include "cli_support.h"
#include "commands.h"
#include "exofit/io/params_json.h"
#include "exofit/io/point_cloud_io.h"
#include "exofit/kinematics/parameter_derivation.h"
#include "exofit/workspace/analytical_workspace.h"
#include "workspace_cli.h"

namespace exofit::cli {

namespace {

struct WorkspaceOptions {
  std::string params;
  bool table2 = false;
  std::string variant = "coronal";
  double stepDeg = 0.0;
  long samples = 0;
  std::string sequence = "sobol";
  std::vector<double> elbowDeg;
  std::string out;
  CommonOptions common;
};

constexpr long kDefaultSamples = 200000;

double rad(double deg) { return deg * std::numbers::pi / 180.0; }
double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

Result<kinematics::ExoskeletonModel> loadModel(const WorkspaceOptions& o,
                                               kinematics::Variant variant) {
  if (o.table2) return kinematics::table2Model(variant);
  Result<SubjectParameters> params = io::readParams(o.params);
  if (!params) return std::unexpected(params.error());
  Result<kinematics::ExoskeletonModel> model = kinematics::modelFromParameters(*params, variant);
  if (!model) return std::unexpected(withContext(model.error(), o.params));
  return model;
}

int runWorkspace(const WorkspaceOptions& o) {
  if (!o.params.empty())
    if (Status s = refuseToOverwriteInput(o.params, o.out); !s)
      return reportError(s.error(), o.common);
  const std::optional<kinematics::Variant> variant = kinematics::parseVariant(o.variant);
  if (!variant)
    return reportError(
        Error{ErrorCode::InvalidArgument,
              fmt::format("--variant is none, coronal or transverse, got '{}'", o.variant)},
        o.common);
  Result<kinematics::ExoskeletonModel> model = loadModel(o, *variant);
  if (!model) return reportError(model.error(), o.common);

  workspace::SweepOptions sweep;
  if (o.stepDeg > 0.0) {
    sweep.sampling = workspace::SweepSampling::Grid;
    sweep.gridStepRad = rad(o.stepDeg);
  } else {
    // Quasi-random by default: grid clouds defeat the automatic hull radius (docs/workspace.md).
    sweep.sampling = workspace::SweepSampling::QuasiRandom;
    sweep.samples = o.samples > 0 ? o.samples : kDefaultSamples;
    sweep.sequence = *workspace::parseSequence(o.sequence);
  }
  if (!o.elbowDeg.empty()) {
    if (o.elbowDeg.size() != 2)
      return reportError(
          Error{ErrorCode::InvalidArgument, "--elbow takes MIN,MAX in degrees, e.g. --elbow 0,145"},
          o.common);
    sweep.elbowRangeRad = JointRange{rad(o.elbowDeg[0]), rad(o.elbowDeg[1])};
  }
  Result<workspace::AnalyticalWorkspace> w = workspace::computeAnalyticalWorkspace(*model, sweep);
  if (!w) return reportError(w.error(), o.common);
  if (Status s = io::writePointCloud(o.out, w->cloud); !s) return reportError(s.error(), o.common);

  nlohmann::json ranges = nlohmann::json::object();
  for (int j = 0; j < kJointCount; ++j)
    ranges[std::string(jointName(j))] = {deg(w->rangesRad[j].minRad), deg(w->rangesRad[j].maxRad)};
  const Eigen::AlignedBox3d box = boundingBox(w->cloud.points);
  if (o.common.json) {
    printJson({{"status", "ok"},
               {"out", o.out},
               {"points", w->cloud.size()},
               {"variant", std::string(kinematics::variantName(*variant))},
               {"model", o.table2 ? "table2" : o.params},
               {"sampling", w->sampling},
               {"grid_samples", sweep.sampling == workspace::SweepSampling::Grid
                                    ? nlohmann::json(w->gridSamples)
                                    : nlohmann::json(nullptr)},
               {"ranges_deg", ranges},
               {"bounding_box_mm",
                {{"min", {box.min().x(), box.min().y(), box.min().z()}},
                 {"max", {box.max().x(), box.max().y(), box.max().z()}}}},
               {"frame", kBaseFrameDescription}});
  } else {
    fmt::print("{} workspace ({}): {} points, {}, written to {}\n",
               kinematics::variantName(*variant), o.table2 ? "Table 2 model" : o.params,
               w->cloud.size(), w->sampling, o.out);
  }
  return kExitOk;
}

}  // namespace

void addWorkspaceCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<WorkspaceOptions>();
  CLI::App* cmd = app.add_subcommand(
      "workspace", "Sweep the device's joint ranges into its reachable-workspace cloud (mm)");
  cmd->footer(
      "Every joint is swept over its range ([PM18] Table 4 for --table2, or the ranges in\n"
      "PARAMS.json) and the tracked wrist point is collected, in the kinematic base frame\n"
      "(x lateral toward the arm, y anterior, z up; mm). Sampling: --samples N (default\n"
      "200000) takes N quasi-random poses (Sobol, or --sequence halton) over the box of\n"
      "ranges, which covers the workspace with far fewer poses than a fine grid; --step DEG\n"
      "puts evenly spaced samples at most DEG apart on every joint (ends included). The\n"
      "sampling is printed with the result: a volume is only meaningful with it.\n"
      "A grid's lattice gives Delaunay slivers that defeat 'exofit volume --alpha auto'\n"
      "(it ends at the convex hull or fails): measure grid clouds with --alpha MM.\n"
      "Variants: none (no clavicle, γ1 fixed), coronal (the paper's design), transverse.\n"
      "--elbow MIN,MAX replaces the elbow range (the paper gives none; default 0,145).\n"
      "Then: exofit volume CLOUD, exofit fit --human HUMAN --device CLOUD.\n"
      "Example: exofit workspace --table2 --variant coronal --samples 300000 --out coronal.ply");
  auto* source = cmd->add_option_group("model", "Which device");
  source->add_option("--params", o->params, "Per-user parameters (exofit params)")
      ->check(CLI::ExistingFile);
  source->add_flag("--table2", o->table2, "The paper's CAD prototype ([PM18] Table 2)");
  source->require_option(1);
  cmd->add_option("--variant", o->variant, "none, coronal or transverse")
      ->check(CLI::IsMember({"none", "coronal", "transverse"}))
      ->default_str("coronal");
  auto* step =
      cmd->add_option("--step", o->stepDeg, "Grid step in degrees instead of quasi-random poses")
          ->check(CLI::Range(0.1, 180.0));
  cmd->add_option("--samples", o->samples, "Quasi-random poses (default 200000)")
      ->check(CLI::Range(4L, 50000000L))
      ->excludes(step);
  cmd->add_option("--sequence", o->sequence, "Quasi-random sequence: sobol or halton")
      ->check(CLI::IsMember({"sobol", "halton"}))
      ->default_str("sobol");
  cmd->add_option("--elbow", o->elbowDeg, "Elbow range MIN,MAX in degrees")->delimiter(',');
  cmd->add_option("--out", o->out, "Output cloud (.ply, .xyz, .csv, .pcd), mm")->required();
  addJsonFlag(*cmd, o->common);
  cmd->callback([o, &runner] { runner = [o] { return runWorkspace(*o); }; });
}

}  // namespace exofit::cli
