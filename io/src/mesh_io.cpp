// SPDX-License-Identifier: GPL-3.0-or-later
// readMesh and writeMesh: the door of every mesh. Each reader is preceded by a structural check
// of its format (format_checks.h), and every mesh goes through the same decisions afterwards:
// enough elements, a length unit, validation, refusal of fatal defects.
#include "exofit/io/mesh_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "exofit/core/atomic_file.h"
#include "exofit/core/progress.h"
#include "file_access.h"
#include "format_checks.h"
#include "mesh_import.h"

namespace exofit::io {

namespace fs = std::filesystem;
using detail::ImportedMesh;

std::string_view meshFormatName(MeshFormat format) {
  switch (format) {
    case MeshFormat::Stl:
      return "stl";
    case MeshFormat::Ply:
      return "ply";
    case MeshFormat::Obj:
      return "obj";
    case MeshFormat::Off:
      return "off";
    case MeshFormat::ThreeMf:
      return "3mf";
    case MeshFormat::Gltf:
      return "gltf";
    case MeshFormat::Glb:
      return "glb";
  }
  return "unknown";
}

std::optional<MeshFormat> meshFormatFromPath(const fs::path& path) {
  std::string ext = path.extension().string();
  std::ranges::transform(ext, ext.begin(), [](unsigned char c) { return std::tolower(c); });
  for (MeshFormat f : {MeshFormat::Stl, MeshFormat::Ply, MeshFormat::Obj, MeshFormat::Off,
                       MeshFormat::ThreeMf, MeshFormat::Gltf, MeshFormat::Glb})
    if (ext.size() > 1 && ext.substr(1) == meshFormatName(f)) return f;
  return std::nullopt;
}

std::string_view unitSourceName(UnitSource source) {
  switch (source) {
    case UnitSource::Inferred:
      return "inferred";
    case UnitSource::Option:
      return "option";
    case UnitSource::File:
      return "file";
    case UnitSource::Assumed:
      return "assumed";
  }
  return "inferred";
}

namespace {

std::unexpected<Error> failAt(ErrorCode code, const fs::path& path, std::string_view what) {
  return fail(code, fmt::format("{}: {}", path.string(), what));
}

// A file of only whitespace holds nothing, whatever its extension promises.
Status refuseBlankFile(const fs::path& path, uint64_t size) {
  if (size > 4096) return {};
  auto prefix = detail::readPrefix(path, 4096);
  if (!prefix) return std::unexpected(prefix.error());
  if (prefix->find_first_not_of(" \t\r\n\f\v") == std::string::npos)
    return failAt(ErrorCode::EmptyFile, path, "holds only whitespace");
  return {};
}

Result<ImportedMesh> importStl(const fs::path& path, uint64_t size, MeshReader reader) {
  auto layout = detail::classifyStl(path, size);
  if (!layout) return std::unexpected(layout.error());
  if (layout->encoding == detail::StlEncoding::Binary && reader == MeshReader::Auto)
    return detail::readBinaryStl(path, layout->triangleCount);
  if (layout->encoding == detail::StlEncoding::Ascii)
    if (auto st = detail::checkAsciiStl(path); !st) return std::unexpected(st.error());
  auto mesh = detail::importWithAssimp(path, MeshFormat::Stl, detail::Weld::Report);
  if (mesh) mesh->encoding = layout->encoding == detail::StlEncoding::Binary ? "binary" : "ascii";
  return mesh;
}

Result<ImportedMesh> importPly(const fs::path& path, MeshReader reader) {
  auto bytes = detail::readWholeFile(path);
  if (!bytes) return std::unexpected(bytes.error());
  auto header = detail::checkPlyBytes(path, *bytes);
  if (!header) return std::unexpected(header.error());
  const auto& elements = header->elements;
  const auto vertex = std::ranges::find(elements, "vertex", &detail::PlyElement::name);
  const auto face = std::ranges::find(elements, "face", &detail::PlyElement::name);
  if (face == elements.end() || face->count == 0 ||
      !(face->find("vertex_indices") || face->find("vertex_index")))
    return failAt(ErrorCode::EmptyFile, path,
                  "PLY has no faces (no 'face' element with a vertex_indices list); a point "
                  "cloud is not a mesh");
  const bool binary = header->encoding != detail::PlyEncoding::Ascii;
  if (reader == MeshReader::Auto && binary && header->maxFaceCorners <= 4 && vertex < face)
    return detail::readBinaryPly(path, *header, *bytes);
  *bytes = std::string();  // assimp reads the file itself
  auto mesh = detail::importWithAssimp(path, MeshFormat::Ply, detail::Weld::None);
  if (mesh) mesh->encoding = binary ? "binary" : "ascii";
  return mesh;
}

Result<ImportedMesh> importFile(const fs::path& path, MeshFormat format, uint64_t size,
                                MeshReader reader) {
  switch (format) {
    case MeshFormat::Stl:
      return importStl(path, size, reader);
    case MeshFormat::Ply:
      return importPly(path, reader);
    case MeshFormat::Obj: {
      if (auto st = detail::checkObj(path); !st) return std::unexpected(st.error());
      auto mesh = detail::importWithAssimp(path, format, detail::Weld::RestoreIndexing);
      if (mesh) mesh->encoding = "ascii";
      return mesh;
    }
    case MeshFormat::Off:
      return detail::readOff(path);
    case MeshFormat::ThreeMf:
      if (auto st = detail::checkZipSignature(path); !st) return std::unexpected(st.error());
      return detail::read3mf(path);
    case MeshFormat::Gltf:
    case MeshFormat::Glb: {
      if (auto st = detail::checkGltf(path, format, size); !st) return std::unexpected(st.error());
      // glTF splits vertices where normals or texture coordinates change; the surface is the
      // same, so those copies are welded back.
      auto mesh = detail::importWithAssimp(path, format, detail::Weld::Report);
      if (mesh) {
        mesh->encoding = format == MeshFormat::Glb ? "glb" : "json";
        mesh->declaredUnit = LengthUnit::Metre;  // glTF 2.0 §3.6: units are metres
      }
      return mesh;
    }
  }
  return failAt(ErrorCode::UnsupportedFormat, path, "unknown mesh format");
}

bool bodySized(double extentMm) {
  return extentMm >= kBodyExtentMinMm && extentMm <= kBodyExtentMaxMm;
}

struct UnitDecision {
  UnitInference units;
  UnitSource source = UnitSource::Inferred;
};

// Option beats the file's declaration, which beats the body-size guess. A declaration that makes
// the extent fit no body is overruled by the guess, with a warning (exporters often write
// "millimeter" or metres whatever the numbers are).
Result<UnitDecision> decideUnits(const fs::path& path, const Vertices& vertices,
                                 std::optional<LengthUnit> declared,
                                 const MeshReadOptions& options) {
  const double extent = boundingBox(vertices).sizes().maxCoeff();
  if (options.units) return UnitDecision{{*options.units, extent, false}, UnitSource::Option};
  if (declared && bodySized(extent * millimetresPer(*declared)))
    return UnitDecision{{*declared, extent, false}, UnitSource::File};
  const Result<UnitInference> guess = inferUnits(vertices);
  if (guess) {
    if (declared)
      logWarning(
          fmt::format("{}: the file declares {} but its extent {:.4g} fits a body only in "
                      "{}; using {} (pass --units to override)",
                      path.string(), unitName(*declared), extent, unitName(guess->unit),
                      unitName(guess->unit)));
    return UnitDecision{*guess, UnitSource::Inferred};
  }
  if (!options.requireBodySize) {
    const LengthUnit unit = declared.value_or(LengthUnit::Millimetre);
    return UnitDecision{{unit, extent, false}, declared ? UnitSource::File : UnitSource::Assumed};
  }
  Error e = withContext(guess.error(), path.string());
  if (declared) e.message += fmt::format(" (the file declares {})", unitName(*declared));
  return std::unexpected(e);
}

}  // namespace

Result<LoadedMesh> readMesh(const fs::path& path, const MeshReadOptions& options) {
  const Result<std::uintmax_t> size = detail::checkInputFile(path);
  if (!size) return std::unexpected(size.error());
  const std::optional<MeshFormat> format = meshFormatFromPath(path);
  if (!format)
    return failAt(ErrorCode::UnsupportedFormat, path,
                  fmt::format("unknown mesh extension '{}'; exofit reads .stl, .ply, .obj, .off, "
                              ".3mf, .gltf and .glb",
                              path.extension().string()));
  if (auto st = refuseBlankFile(path, *size); !st) return std::unexpected(st.error());
  Result<ImportedMesh> imported = importFile(path, *format, *size, options.reader);
  if (!imported) return std::unexpected(imported.error());
  Mesh& mesh = imported->mesh;
  if (auto e = detail::nonFiniteVertexError(path, mesh.vertices)) return std::unexpected(*e);
  if (auto e = detail::faceIndexError(path, mesh)) return std::unexpected(*e);
  if (imported->droppedPrimitives > 0)
    logWarning(fmt::format("{}: {} points or line segments are not triangles and were dropped",
                           path.string(), imported->droppedPrimitives));

  // Too few elements is decided before units: a lone triangle has no meaningful extent.
  if (mesh.vertexCount() < 4 || mesh.faceCount() < 2)
    if (auto e = fatalDefect(validateMesh(mesh), options.requireManifold))
      return std::unexpected(withContext(*e, path.string()));

  const Result<UnitDecision> units =
      decideUnits(path, mesh.vertices, imported->declaredUnit, options);
  if (!units) return std::unexpected(units.error());
  scaleToMillimetres(mesh.vertices, units->units.unit);

  LoadedMesh out;
  out.report = validateMesh(mesh);
  if (auto e = fatalDefect(out.report, options.requireManifold))
    return std::unexpected(withContext(*e, path.string()));
  out.mesh = std::move(mesh);
  out.format = *format;
  out.encoding = std::move(imported->encoding);
  out.units = units->units;
  out.units.inferred = units->source == UnitSource::Inferred;
  out.unitSource = units->source;
  out.declaredUnit = imported->declaredUnit;
  out.weldedVertices = imported->weldedVertices;
  out.droppedPrimitives = imported->droppedPrimitives;
  return out;
}

Status writeMesh(const fs::path& path, const Mesh& mesh, LengthUnit unit) {
  const std::optional<MeshFormat> format = meshFormatFromPath(path);
  if (!format || *format == MeshFormat::Gltf || *format == MeshFormat::Glb)
    return failAt(ErrorCode::UnsupportedFormat, path,
                  fmt::format("exofit writes meshes as .stl, .ply, .obj, .off or .3mf, not '{}'",
                              path.extension().string()));
  if (mesh.empty())
    return failAt(ErrorCode::InvalidArgument, path, "refusing to write an empty mesh");
  if (mesh.colors.rows() != 0 && mesh.colors.rows() != mesh.vertices.rows())
    return failAt(ErrorCode::InvalidArgument, path,
                  fmt::format("mesh has {} colours for {} vertices", mesh.colors.rows(),
                              mesh.vertices.rows()));
  if (auto e = detail::nonFiniteVertexError(path, mesh.vertices))
    return failAt(ErrorCode::InvalidArgument, path, e->message.substr(path.string().size() + 2));
  if (auto e = detail::faceIndexError(path, mesh))
    return failAt(ErrorCode::InvalidArgument, path, e->message.substr(path.string().size() + 2));
  switch (*format) {
    case MeshFormat::Stl:
      return writeFileAtomically(path, detail::binaryStlBytes(mesh, unit));
    case MeshFormat::Ply:
      return writeFileAtomically(path, detail::binaryPlyBytes(mesh, unit));
    case MeshFormat::Obj:
      return writeFileAtomically(path, detail::objText(mesh, unit));
    case MeshFormat::Off:
      return writeFileAtomically(path, detail::offText(mesh));
    case MeshFormat::ThreeMf:
      return detail::write3mf(path, mesh, unit);
    case MeshFormat::Gltf:
    case MeshFormat::Glb:
      break;
  }
  return failAt(ErrorCode::UnsupportedFormat, path, "unsupported output format");
}

}  // namespace exofit::io
