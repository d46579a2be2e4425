// SPDX-License-Identifier: GPL-3.0-or-later
// exofit fit --human CLOUD --device CLOUD…: the anatomic fitting index ([PM18] eq. 1, Table 7).
#include <fmt/format.h>

#include <filesystem>

#include "cli_support.h"
#include "commands.h"
#include "exofit/io/mesh_io.h"
#include "exofit/workspace/fit_plot.h"
#include "exofit/workspace/fitting_index.h"
#include "workspace_cli.h"

namespace exofit::cli {

namespace {

struct FitCliOptions {
  std::string human;
  std::vector<std::string> devices;
  std::vector<std::string> labels;
  std::string method = "paper";
  std::string alpha = "auto";
  std::vector<std::string> plots;
  std::string surfacesDir;
  bool wrap = false;
  std::string units = "mm";
  int threads = 0;
  CommonOptions common;
};

struct Prepared {
  std::string label;
  workspace::WorkspaceSolid solid;
};

Result<Prepared> prepare(const std::string& path, const std::string& label, const FitCliOptions& o,
                         const workspace::FitOptions& fit) {
  Result<Vertices> points = readCloudPoints(path, o.units);
  if (!points) return std::unexpected(points.error());
  Result<workspace::WorkspaceSolid> solid = workspace::prepareWorkspace(*points, fit);
  if (!solid) return std::unexpected(withContext(solid.error(), path));
  for (const std::string& w : solid->hull.warnings) logWarning(fmt::format("{}: {}", path, w));
  return Prepared{label, std::move(*solid)};
}

std::string defaultLabel(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

int runFit(const FitCliOptions& o) {
  if (!o.labels.empty() && o.labels.size() != o.devices.size())
    return reportError(Error{ErrorCode::InvalidArgument,
                             fmt::format("{} --label for {} --device; give one per device or none",
                                         o.labels.size(), o.devices.size())},
                       o.common);
  for (const std::string& plot : o.plots) {
    std::string ext = std::filesystem::path(plot).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".svg" && ext != ".png")
      return reportError(Error{ErrorCode::InvalidArgument,
                               fmt::format("{}: a plot is written as .svg or .png", plot)},
                         o.common);
    if (Status s = refuseToOverwriteInput(o.human, plot); !s)
      return reportError(s.error(), o.common);
    for (const std::string& d : o.devices)
      if (Status s = refuseToOverwriteInput(d, plot); !s) return reportError(s.error(), o.common);
  }
  Result<std::optional<double>> alpha = parseAlphaRadius(o.alpha);
  if (!alpha) return reportError(alpha.error(), o.common);
  workspace::FitOptions fit;
  fit.hull = {.method = *workspace::parseHullMethod(o.method),
              .alphaRadiusMm = *alpha,
              .threads = o.threads,
              .progress = terminalProgress()};
  fit.solid = o.wrap ? workspace::SolidSurface::AlwaysWrap : workspace::SolidSurface::HullWhenValid;

  Result<Prepared> human = prepare(o.human, "human", o, fit);
  if (!human) return reportError(human.error(), o.common);
  std::vector<Prepared> devices;
  for (size_t i = 0; i < o.devices.size(); ++i) {
    Result<Prepared> d =
        prepare(o.devices[i], o.labels.empty() ? defaultLabel(o.devices[i]) : o.labels[i], o, fit);
    if (!d) return reportError(d.error(), o.common);
    devices.push_back(std::move(*d));
  }

  nlohmann::json results = nlohmann::json::array();
  std::vector<workspace::FitCurve> curves;
  std::vector<Mesh> intersections;
  for (const Prepared& d : devices) {
    Result<workspace::WorkspaceFit> f = workspace::fitWorkspaces(human->solid, d.solid, fit);
    if (!f) return reportError(withContext(f.error(), d.label), o.common);
    const workspace::FittingIndex& x = f->index;
    const double gap =
        std::abs(f->columnIntersectionMm3 - x.intersectionMm3) / std::max(x.intersectionMm3, 1e-9);
    if (gap > 0.01)
      logWarning(fmt::format("{}: the exact and column intersections differ by {:.2f} %", d.label,
                             100.0 * gap));
    results.push_back({{"label", d.label},
                       {"device_m3", x.deviceMm3 * 1e-9},
                       {"intersection_m3", x.intersectionMm3 * 1e-9},
                       {"intersection_columns_m3", f->columnIntersectionMm3 * 1e-9},
                       {"column_spacing_mm", f->columnSpacingMm},
                       {"P0", x.p0()},
                       {"P1", x.p1()},
                       {"P_half", x.at(0.5)},
                       {"wrapped", d.solid.wrapped},
                       {"hull", hullJson(d.solid.hull)}});
    curves.push_back({d.label, x.p0(), x.p1()});
    intersections.push_back(std::move(f->intersection));
  }
  for (const std::string& plot : o.plots)
    if (Status s = workspace::writeFitPlot(plot, curves); !s)
      return reportError(s.error(), o.common);
  if (!o.surfacesDir.empty()) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(o.surfacesDir, ec);
    auto write = [&](const std::string& name, const Mesh& m) -> Status {
      if (m.empty()) return {};
      return io::writeMesh(fs::path(o.surfacesDir) / (name + ".ply"), m);
    };
    if (Status s = write("human_hull", human->solid.solid); !s)
      return reportError(s.error(), o.common);
    for (size_t i = 0; i < devices.size(); ++i) {
      if (Status s = write(devices[i].label + "_hull", devices[i].solid.solid); !s)
        return reportError(s.error(), o.common);
      if (Status s = write(devices[i].label + "_intersection", intersections[i]); !s)
        return reportError(s.error(), o.common);
    }
  }

  const double humanM3 = human->solid.volumeMm3() * 1e-9;
  if (o.common.json) {
    nlohmann::json doc = {{"status", "ok"},
                          {"human_m3", humanM3},
                          {"human", hullJson(human->solid.hull)},
                          {"human_wrapped", human->solid.wrapped},
                          {"devices", results},
                          {"plots", o.plots},
                          {"frame", kBaseFrameDescription}};
    // The first device's figures at the top level, as `exofit fit` documents them.
    for (const char* key : {"device_m3", "intersection_m3", "P0", "P1"}) doc[key] = results[0][key];
    printJson(doc);
  } else {
    fmt::print("human workspace {}: {:.4f} m³ (R = {:.2f} mm)\n", o.human, humanM3,
               human->solid.hull.alphaRadiusMm);
    fmt::print("{:<24} {:>10} {:>14} {:>7} {:>7}\n", "device", "volume m³", "∩ human m³", "P(0)",
               "P(1)");
    for (const auto& r : results)
      fmt::print("{:<24} {:>10.4f} {:>14.4f} {:>7.3f} {:>7.3f}\n", r["label"].get<std::string>(),
                 r["device_m3"].get<double>(), r["intersection_m3"].get<double>(),
                 r["P0"].get<double>(), r["P1"].get<double>());
    for (const std::string& plot : o.plots) fmt::print("plot written to {}\n", plot);
  }
  return kExitOk;
}

}  // namespace

void addFitCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<FitCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "fit", "Anatomic fitting index P(k) of device workspaces against a user's (m³)");
  cmd->footer(
      "[PM18] eq. 1: P(k) = (1-k)|R∩M|/|R| + k|R∩M|/|M|, R the user's (--human) workspace, M\n"
      "a device's. P0 = P(0) is the share of the user's workspace the device covers, P1 =\n"
      "P(1) the share of the device's workspace the user can reach; P(k) is the straight line\n"
      "between them. Each cloud becomes a concave hull (see 'exofit volume'); |R∩M| is exact\n"
      "(CGAL corefinement of the two closed hull surfaces) and checked by an independent\n"
      "column integration (a warning when they differ by more than 1 %). A hull surface that\n"
      "is not a valid solid (non-manifold at a given R) is replaced by its alpha wrap.\n"
      "Both clouds must be in the same frame and in mm (see 'exofit mocap', 'exofit workspace').\n"
      "Several --device options draw several lines on the plot ([PM18] Fig. 13).\n"
      "Example: exofit fit --human human.ply --device none.ply --device coronal.ply \\\n"
      "           --label 'no clavicle' --label coronal --plot fit.svg --plot fit.png --json");
  cmd->add_option("--human", o->human, "The user's workspace cloud (R)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--device", o->devices, "A device workspace cloud (M); repeat for several")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--label", o->labels, "Legend name of each device, in order");
  cmd->add_option("--method", o->method, "Hull method: paper or alpha")
      ->check(CLI::IsMember({"paper", "alpha"}))
      ->default_str("paper");
  cmd->add_option("--alpha", o->alpha,
                  "Hull radius R in mm for every cloud, or auto (each its own)")
      ->default_str("auto");
  cmd->add_option("--plot", o->plots, "Write the P(k) plot (.svg or .png); repeatable");
  cmd->add_option("--surfaces", o->surfacesDir,
                  "Folder for the hull and intersection surfaces (PLY)");
  cmd->add_flag("--wrap", o->wrap, "Always intersect alpha wraps of the hulls");
  cmd->add_option("--units", o->units, "Length unit of the clouds (mm, cm, dm, m, auto)")
      ->default_str("mm");
  cmd->add_option("--threads", o->threads, "Worker threads (0: all cores, 1: sequential)")
      ->check(CLI::Range(0, 256))
      ->default_str("0");
  addJsonFlag(*cmd, o->common);
  cmd->callback([o, &runner] { runner = [o] { return runFit(*o); }; });
}

}  // namespace exofit::cli
