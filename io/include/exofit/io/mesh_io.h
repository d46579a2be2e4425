// SPDX-License-Identifier: GPL-3.0-or-later
// Reading and writing triangle meshes. Readers check what they read (validation at the door),
// infer or apply the length unit and hand back a mesh in millimetres with its report.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/core/mesh_validation.h"
#include "exofit/core/units.h"

namespace exofit::io {

enum class MeshFormat { Stl, Ply, Obj, Off, ThreeMf, Gltf, Glb };

std::string_view meshFormatName(MeshFormat format);  // "stl", "ply", "obj", "off", "3mf", …

// The format named by a path's extension (case-insensitive); nullopt when unknown.
std::optional<MeshFormat> meshFormatFromPath(const std::filesystem::path& path);

// How unit inference and the door check treat the input.
struct MeshReadOptions {
  std::optional<LengthUnit> units;  // nullopt: infer from the body-sized extent
  bool requireManifold = true;      // refuse non-manifold edges (NonManifoldInput)
  bool requireBodySize = true;      // refuse extents that fit no unit (UnitsUndetermined);
                                    // false: keep the file's numbers as mm when nothing fits
};

// A mesh as read, in millimetres.
struct LoadedMesh {
  Mesh mesh;  // vertices in mm; STL vertices welded
  MeshFormat format = MeshFormat::Stl;
  std::string encoding;             // "binary", "ascii" or the container's own word ("glb")
  UnitInference units;              // the unit used and how it was decided
  ValidationReport report;          // the door check, in mm
  Eigen::Index weldedVertices = 0;  // duplicates merged on import (STL)
};

// Reads STL (ASCII/binary), PLY (ASCII/binary), OBJ, OFF, 3MF, glTF or GLB.
// Errors (all name the file): FileNotFound, NotARegularFile, FileUnreadable, EmptyFile,
// UnsupportedFormat, TruncatedFile, MalformedFile, NonFiniteValue, IndexOutOfRange,
// TooFewElements, NonManifoldInput, UnitsUndetermined.
Result<LoadedMesh> readMesh(const std::filesystem::path& path, const MeshReadOptions& options = {});

// Writes `mesh` (mm) atomically in the format of the extension: binary STL, binary PLY (with
// per-vertex colour when the mesh has it), OBJ, OFF or 3MF (unit millimetre).
// Errors: UnsupportedFormat, InvalidArgument (empty mesh), OutputWriteFailed.
Status writeMesh(const std::filesystem::path& path, const Mesh& mesh);

}  // namespace exofit::io
