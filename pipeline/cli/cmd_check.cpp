// SPDX-License-Identifier: GPL-3.0-or-later
// exofit check PART.stl: the printability gate on any mesh file, criterion by criterion.
#include <fmt/format.h>

#include "cli_support.h"
#include "commands.h"
#include "exofit/cadgen/mesh_queries.h"
#include "exofit/cadgen/part_gate.h"
#include "exofit/io/mesh_io.h"
#include "exofit/io/parts_json.h"

namespace exofit::cli {

namespace {

struct CheckOptions {
  std::string path;
  double minWallMm = 0.0;
  double printerResolutionMm = 0.4;
  std::string units = "mm";
  std::string wallMap;
  CommonOptions common;
};

int runCheck(const CheckOptions& o) {
  if (!o.wallMap.empty())
    if (const Status s = refuseToOverwriteInput(o.path, o.wallMap); !s)
      return reportError(s.error(), o.common);
  io::MeshReadOptions read;
  if (o.units != "auto") read.units = parseUnit(o.units);
  read.requireManifold = false;  // the gate reports non-manifold edges itself
  read.requireBodySize = false;  // parts are any size
  const Result<io::LoadedMesh> loaded = io::readMesh(o.path, read);
  if (!loaded) return reportError(loaded.error(), o.common);
  cadgen::ThicknessSamples thickness;
  const GateReport gate = cadgen::gatePart(
      loaded->mesh, {.minWallMm = o.minWallMm, .printerResolutionMm = o.printerResolutionMm},
      &thickness);
  const GateCheck* failure = gate.firstFailure();
  if (!o.wallMap.empty()) {
    // The gate measures walls only on a valid solid; the map shows them on any mesh.
    if (thickness.wallMm.empty()) thickness = cadgen::measureThickness(loaded->mesh);
    const double required = o.minWallMm > 0.0 ? o.minWallMm : o.printerResolutionMm;
    const Status written =
        io::writeMesh(o.wallMap, cadgen::wallMap(loaded->mesh, thickness, required));
    if (!written) return reportError(written.error(), o.common);
  }
  if (o.common.json) {
    nlohmann::json doc = nlohmann::json::parse(io::gateToJson(gate));
    doc["status"] = gate.passed() ? "ok" : "failed";
    doc["file"] = o.path;
    doc["units"] = std::string(unitName(loaded->units.unit));
    doc["welded_vertices"] = loaded->weldedVertices;
    if (!o.wallMap.empty()) doc["wall_map"] = o.wallMap;
    doc["cause"] = failure ? nlohmann::json(std::string(gateCriterionName(failure->criterion)))
                           : nlohmann::json(nullptr);
    printJson(doc);
  } else {
    fmt::print("{}: {} faces, {} vertices, {}\n", o.path, gate.faceCount, gate.vertexCount,
               gate.volumeMm3 ? fmt::format("{:.3f} cm³", *gate.volumeMm3 / 1000.0)
                              : std::string("no enclosed volume"));
    fmt::print("{}", cadgen::gateText(gate));
    if (!o.wallMap.empty()) fmt::print("wall map: {}\n", o.wallMap);
    if (failure)
      fmt::print("FAILED: {} — {}\n", gateCriterionName(failure->criterion), failure->detail);
    else
      fmt::print("passed: printable solid\n");
  }
  return gate.passed() ? kExitOk : exitCodeFor(ErrorCode::PartFailedGate);
}

}  // namespace

void addCheckCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check", "Run the printability gate on a mesh file (any STL, PLY, OBJ, OFF or 3MF)");
  cmd->footer(
      "Criteria, in order: closed (no boundary edge), edge_manifold, consistent_orientation,\n"
      "no_self_intersections (CGAL, exact predicates), single_component, positive_volume\n"
      "(outward faces), minimum_wall (thinnest wall by inward ray casting from every face must\n"
      "be >= --min-wall; a thin face whose neighbours all measure thicker, a crease's ill-defined\n"
      "normal, counts at its thinnest neighbour's wall) and printer_resolution (no wall, and no\n"
      "slit or gap, thinner than --printer-resolution, face by face). A criterion that cannot\n"
      "be evaluated after an earlier failure is 'skipped'. The mesh is read as mm unless --units\n"
      "says otherwise; STL vertices are welded.\n"
      "Exit codes: 0 printable, 4 a criterion failed (the cause is named), 3 unreadable file.\n"
      "Example: exofit check out/parts/back_plate.stl --min-wall 3 --json\n"
      "         exofit check out/rejected/shoulder_link.stl --min-wall 3 --wall-map walls.ply\n"
      "         (open walls.ply in MeshLab or Blender: the red places are the thin walls)");
  cmd->add_option("part", o->path, "Mesh file to check")->required();
  cmd->add_option("--min-wall", o->minWallMm,
                  "Minimum wall thickness required, mm (0: report only)")
      ->check(CLI::NonNegativeNumber)
      ->default_str("0");
  cmd->add_option("--printer-resolution", o->printerResolutionMm,
                  "Thinnest wall or gap the printer can make, mm")
      ->check(CLI::PositiveNumber)
      ->default_str("0.4");
  cmd->add_option("--units", o->units, "Length unit of the file (STL stores none)")
      ->check(CLI::IsMember({"auto", "mm", "cm", "dm", "m"}))
      ->default_str("mm");
  cmd->add_option("--wall-map", o->wallMap,
                  "Also write this PLY: the part coloured by its walls (red at half of --min-wall "
                  "or less, yellow, green at --min-wall and above; against --printer-resolution "
                  "when no wall is requested)")
      ->check([](const std::string& s) {
        return s.size() > 4 && s.substr(s.size() - 4) == ".ply" ? std::string()
                                                                 : std::string("must end in .ply");
      });
  addJsonFlag(*cmd, o->common);
  cmd->callback([o, &runner] { runner = [o] { return runCheck(*o); }; });
}

}  // namespace exofit::cli
