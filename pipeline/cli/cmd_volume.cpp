// SPDX-License-Identifier: GPL-3.0-or-later
// exofit volume CLOUD: the concave-hull volume of a workspace cloud ([PM18] §5).
#include <fmt/format.h>

#include "cli_support.h"
#include "commands.h"
#include "exofit/io/mesh_io.h"
#include "workspace_cli.h"

namespace exofit::cli {

namespace {

struct VolumeOptions {
  std::string cloud;
  std::string method = "paper";
  std::string alpha = "auto";
  std::string surface;
  std::string units = "mm";
  int threads = 0;
  CommonOptions common;
};

int runVolume(const VolumeOptions& o) {
  if (!o.surface.empty())
    if (Status s = refuseToOverwriteInput(o.cloud, o.surface); !s)
      return reportError(s.error(), o.common);
  Result<std::optional<double>> alpha = parseAlphaRadius(o.alpha);
  if (!alpha) return reportError(alpha.error(), o.common);
  Result<Vertices> points = readCloudPoints(o.cloud, o.units);
  if (!points) return reportError(points.error(), o.common);
  workspace::HullOptions options{
      .method = *workspace::parseHullMethod(o.method),
      .alphaRadiusMm = *alpha,
      .surface = o.surface.empty() ? workspace::HullSurface::Skip : workspace::HullSurface::Build,
      .progress = terminalProgress()};
  Result<workspace::Hull> hull = workspace::computeConcaveHull(*points, options);
  if (!hull) return reportError(withContext(hull.error(), o.cloud), o.common);
  for (const std::string& w : hull->warnings) logWarning(w);
  if (!o.surface.empty()) {
    if (hull->surface.empty())
      return reportError(Error{ErrorCode::ProcessingFailed,
                               "the hull has no surface at this R; choose a larger --alpha"},
                         o.common);
    if (Status s = io::writeMesh(o.surface, hull->surface); !s)
      return reportError(s.error(), o.common);
  }
  if (o.common.json) {
    nlohmann::json doc = hullJson(*hull);
    doc["status"] = "ok";
    doc["cloud"] = o.cloud;
    doc["surface"] = o.surface.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.surface);
    printJson(doc);
  } else {
    fmt::print("{}: {}", o.cloud, hullText(*hull));
    if (!o.surface.empty()) fmt::print("  surface written to {}\n", o.surface);
  }
  return kExitOk;
}

}  // namespace

void addVolumeCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<VolumeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "volume", "Volume of a workspace cloud as a concave hull (m³), with its surface");
  cmd->footer(
      "The paper's method ([PM18] §5): Delaunay tetrahedra of the cloud, keep those whose\n"
      "circumsphere radius is at most R, the volume of the kept set; its surface is the set of\n"
      "faces no two kept tetrahedra share. --method alpha computes the same cells with CGAL's\n"
      "fixed alpha shape (exact predicates), as a cross-check. With --alpha auto, R is the\n"
      "smallest radius whose surface is closed, manifold and in one piece (the paper's \"no\n"
      "holes\"), found by bisection to 0.5 %; the R chosen is reported. A larger R fills\n"
      "concave regions (R -> infinity gives the convex hull), a smaller one opens holes.\n"
      "Clouds: PLY, XYZ, CSV or PCD, in mm unless --units says otherwise.\n"
      "Example: exofit volume human.ply --alpha auto --surface human_hull.ply --json");
  cmd->add_option("cloud", o->cloud, "Workspace cloud")->required()->check(CLI::ExistingFile);
  cmd->add_option("--method", o->method, "paper (radius filter) or alpha (CGAL alpha shape)")
      ->check(CLI::IsMember({"paper", "alpha"}))
      ->default_str("paper");
  cmd->add_option("--alpha", o->alpha, "Hull radius R in mm, or auto")->default_str("auto");
  cmd->add_option("--surface", o->surface, "Write the hull surface (.ply, .stl, .obj, .off)");
  cmd->add_option("--units", o->units, "Length unit of the cloud (mm, cm, dm, m, auto)")
      ->default_str("mm");
  cmd->add_option("--threads", o->threads, "Worker threads (0: all cores, 1: sequential)")
      ->check(CLI::Range(0, 256))
      ->default_str("0");
  addJsonFlag(*cmd, o->common);
  cmd->callback([o, &runner] { runner = [o] { return runVolume(*o); }; });
}

}  // namespace exofit::cli
