// SPDX-License-Identifier: GPL-3.0-or-later
// exofit inspect MESH: what a mesh file holds and what is wrong with it.
#include <fmt/format.h>

#include "cli_support.h"
#include "commands.h"
#include "exofit/io/file_hash.h"
#include "exofit/io/mesh_io.h"
#include "report_json.h"

namespace exofit::cli {

namespace {

struct InspectOptions {
  std::string path;
  std::string units = "auto";
  bool allowNonManifold = false;
  CommonOptions common;
};

int runInspect(const InspectOptions& o) {
  io::MeshReadOptions read;
  if (o.units != "auto") read.units = parseUnit(o.units);
  read.requireManifold = !o.allowNonManifold;
  const Result<io::LoadedMesh> loaded = io::readMesh(o.path, read);
  if (!loaded) return reportError(loaded.error(), o.common);
  const io::LoadedMesh& m = *loaded;
  if (o.common.json) {
    const Result<std::string> sha256 = io::sha256File(o.path);
    if (!sha256) return reportError(sha256.error(), o.common);
    printJson(
        {{"status", "ok"},
         {"file", o.path},
         {"sha256", *sha256},
         {"format", std::string(io::meshFormatName(m.format))},
         {"encoding", m.encoding},
         {"units", std::string(unitName(m.units.unit))},
         {"units_inferred", m.units.inferred},
         {"units_source", std::string(io::unitSourceName(m.unitSource))},
         {"declared_unit", m.declaredUnit ? nlohmann::json(std::string(unitName(*m.declaredUnit)))
                                          : nlohmann::json(nullptr)},
         {"largest_extent_file_units", m.units.largestExtentInFileUnits},
         {"welded_vertices", m.weldedVertices},
         {"dropped_primitives", m.droppedPrimitives},
         {"bounding_box_mm", boundingBoxJson(m.mesh.vertices)},
         {"validation", validationJson(m.report)}});
    return kExitOk;
  }
  const Eigen::AlignedBox3d box = boundingBox(m.mesh.vertices);
  std::string unitNote;
  switch (m.unitSource) {
    case io::UnitSource::Inferred:
      unitNote = fmt::format("inferred from extent {:.4g}", m.units.largestExtentInFileUnits);
      break;
    case io::UnitSource::Option:
      unitNote = "given by --units";
      break;
    case io::UnitSource::File:
      unitNote = "declared by the file";
      break;
    case io::UnitSource::Assumed:
      unitNote = "assumed: the extent fits no body";
      break;
  }
  fmt::print("{}\n  format: {} ({})\n  units: {} ({})\n", o.path, io::meshFormatName(m.format),
             m.encoding, unitName(m.units.unit), unitNote);
  if (m.weldedVertices > 0) fmt::print("  welded duplicate vertices: {}\n", m.weldedVertices);
  if (m.droppedPrimitives > 0)
    fmt::print("  dropped points and line segments: {}\n", m.droppedPrimitives);
  fmt::print(
      "  bounding box (mm): [{:.1f}, {:.1f}, {:.1f}] – [{:.1f}, {:.1f}, {:.1f}], size "
      "{:.1f} × {:.1f} × {:.1f}\n",
      box.min().x(), box.min().y(), box.min().z(), box.max().x(), box.max().y(), box.max().z(),
      box.sizes().x(), box.sizes().y(), box.sizes().z());
  fmt::print("{}", validationText(m.report));
  return kExitOk;
}

}  // namespace

void addInspectCommand(CLI::App& app, CommandRunner& runner) {
  auto o = std::make_shared<InspectOptions>();
  CLI::App* cmd = app.add_subcommand(
      "inspect", "Read a mesh, infer its units and report counts, bounding box and defects");
  cmd->footer(
      "Formats: STL (ASCII/binary), PLY (ASCII/binary), OBJ, OFF, 3MF, glTF/GLB; polygons are\n"
      "triangulated, STL and glTF vertices at identical positions welded.\n"
      "Units: STL, PLY, OBJ and OFF do not store a unit; exofit picks the one of mm/cm/dm/m that\n"
      "makes the largest extent body-sized (300-2600 mm). 3MF states its unit and glTF is metres;\n"
      "those are used when they give a body-sized extent. --units overrides all of this.\n"
      "Report: counts, bounding box (mm), non-finite vertices, out-of-range, degenerate and\n"
      "duplicate faces, non-manifold edges and vertices, orientation, holes with their lengths,\n"
      "components, closedness, area (mm^2) and volume (mm^3, when closed).\n"
      "Refused (exit 3): unreadable or malformed files, NaN coordinates, out-of-range indices,\n"
      "fewer than 4 vertices or 2 faces, non-manifold edges (unless --allow-non-manifold).\n"
      "Exit codes: 0 ok, 2 bad usage, 3 bad input (the message names the file and the cause).\n"
      "Example: exofit inspect scan.stl --units cm --json\n");
  cmd->add_option("mesh", o->path, "Mesh file to inspect")->required();
  cmd->add_option("--units", o->units, "Length unit of the file")
      ->check(CLI::IsMember({"auto", "mm", "cm", "dm", "m"}))
      ->default_str("auto");
  cmd->add_flag("--allow-non-manifold", o->allowNonManifold,
                "Report non-manifold edges instead of refusing the mesh");
  addJsonFlag(*cmd, o->common);
  cmd->callback([o, &runner] { runner = [o] { return runInspect(*o); }; });
}

}  // namespace exofit::cli
