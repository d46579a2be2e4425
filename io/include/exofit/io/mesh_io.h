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

// Which parser reads the formats exofit has a dedicated reader for (binary STL, binary PLY of
// triangles and quads; docs/performance.md gives the measurements behind them).
enum class MeshReader {
  Auto,    // exofit's binary STL and PLY readers, libraries for everything else
  Assimp,  // assimp for every format it reads (for comparisons and benchmarks)
};

// How unit inference and the door check treat the input.
struct MeshReadOptions {
  std::optional<LengthUnit> units;       // nullopt: the file's declared unit or the body-size guess
  bool requireManifold = true;           // refuse non-manifold edges (NonManifoldInput)
  bool requireBodySize = true;           // refuse extents that fit no unit (UnitsUndetermined);
                                         // false: keep the file's numbers as mm when nothing fits
  MeshReader reader = MeshReader::Auto;  // parser choice for binary STL and PLY
};

// Where the length unit of a read mesh came from.
enum class UnitSource {
  Inferred,  // the unit that makes the extent body-sized (core/units.h)
  Option,    // MeshReadOptions::units (the --units option)
  File,      // the file states it (3MF unit attribute; glTF is metres by specification)
  Assumed,   // nothing fits a body and requireBodySize is off: the file's numbers taken as mm
};

std::string_view unitSourceName(UnitSource source);  // "inferred", "option", "file", "assumed"

// A mesh as read, in millimetres.
struct LoadedMesh {
  Mesh mesh;  // vertices in mm, faces triangulated; STL and glTF vertices welded
  MeshFormat format = MeshFormat::Stl;
  std::string encoding;  // "binary", "ascii", "zip" (3MF), "json" (glTF), "glb"
  UnitInference units;   // the unit used and the largest extent in file units
  UnitSource unitSource = UnitSource::Inferred;
  std::optional<LengthUnit> declaredUnit;  // what the file states, even when not used
  ValidationReport report;                 // the door check, in mm
  Eigen::Index weldedVertices = 0;  // vertex records merged at bit-identical positions (STL, glTF)
  Eigen::Index droppedPrimitives = 0;  // points and line segments in the file, not kept
};

// Reads STL (ASCII/binary), PLY (ASCII/binary), OBJ, OFF, 3MF, glTF or GLB; polygons are
// triangulated. Errors (all messages start with the path): FileNotFound, NotARegularFile,
// FileUnreadable, EmptyFile, UnsupportedFormat, TruncatedFile, MalformedFile, NonFiniteValue,
// IndexOutOfRange, TooFewElements, NonManifoldInput, UnitsUndetermined.
Result<LoadedMesh> readMesh(const std::filesystem::path& path, const MeshReadOptions& options = {});

// Writes `mesh` atomically in the format of the extension: binary STL, binary PLY (with
// per-vertex colour when the mesh has it), OBJ, OFF or 3MF. `unit` is the unit the coordinates
// are in (exofit's own meshes are mm); it is named in the STL header, the PLY and OBJ comment
// and declared as the 3MF model unit (3MF has no decimetre: such a mesh is written in mm).
// Errors: UnsupportedFormat (other extensions, glTF), InvalidArgument (empty mesh, indices out of
// range, non-finite coordinates), OutputWriteFailed.
Status writeMesh(const std::filesystem::path& path, const Mesh& mesh,
                 LengthUnit unit = LengthUnit::Millimetre);

}  // namespace exofit::io
