// SPDX-License-Identifier: GPL-3.0-or-later
// The mesh readers and writers behind readMesh/writeMesh, one per library or format
// (internal to io). Readers return the geometry in the file's own units; units, validation and
// the door decision happen in mesh_io.cpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/core/units.h"
#include "exofit/io/mesh_io.h"
#include "format_checks.h"

namespace exofit::io::detail {

// A mesh as its file holds it.
struct ImportedMesh {
  Mesh mesh;                               // file units, triangles
  std::string encoding;                    // "binary", "ascii", "zip", "json", "glb"
  std::optional<LengthUnit> declaredUnit;  // the unit the file states (3MF, glTF)
  Eigen::Index weldedVertices = 0;         // vertex records merged at identical positions
  Eigen::Index droppedPrimitives = 0;      // points and line segments not kept
};

// How an importer joins vertex records that share a bit-identical position.
enum class Weld {
  None,             // keep the file's indexing (PLY)
  Report,           // join and count the merged records (STL, glTF)
  RestoreIndexing,  // join without counting: undoes assimp's per-corner expansion (OBJ)
};

// Reads STL, PLY, OBJ, glTF or GLB with assimp, after format_checks passed. Refuses
// out-of-range indices and non-finite coordinates before assimp's post-processing touches them.
// Errors: MalformedFile, TruncatedFile, IndexOutOfRange, NonFiniteValue, EmptyFile.
Result<ImportedMesh> importWithAssimp(const std::filesystem::path& path, MeshFormat format,
                                      Weld weld);

// Streams a binary STL (layout checked by classifyStl) and welds it on the fly.
// Errors: FileUnreadable, TruncatedFile, NonFiniteValue.
Result<ImportedMesh> readBinaryStl(const std::filesystem::path& path, uint32_t triangleCount);

// Decodes a binary PLY whose structure checkPlyBytes verified (`bytes` is the whole file), with
// its vertex element before its faces and no face of more than four corners; quads are split as
// assimp splits them. Errors: IndexOutOfRange, NonFiniteValue, EmptyFile.
Result<ImportedMesh> readBinaryPly(const std::filesystem::path& path, const PlyHeader& header,
                                   std::string_view bytes);

// Reads OFF (and COFF/NOFF: extra vertex columns are ignored); polygons are fan-triangulated.
// assimp's OFF reader clamps out-of-range indices and drops faces of more than 9 corners
// silently, so exofit reads OFF itself. Errors: MalformedFile, TruncatedFile, IndexOutOfRange,
// NonFiniteValue, EmptyFile, UnsupportedFormat (binary OFF).
Result<ImportedMesh> readOff(const std::filesystem::path& path);

// Reads a 3MF package with lib3mf: every build item (components resolved, transforms applied),
// support objects skipped; the model's unit is the declared unit (inch, foot and micron are
// converted to mm). Errors: MalformedFile, EmptyFile, IndexOutOfRange, NonFiniteValue.
Result<ImportedMesh> read3mf(const std::filesystem::path& path);

// Writers of validated meshes whose coordinates are in `unit` (named in the header or comment
// where the format has one): bytes of the whole file.
std::string binaryStlBytes(const Mesh& mesh, LengthUnit unit);  // 80-byte header, float32
std::string binaryPlyBytes(const Mesh& mesh, LengthUnit unit);  // little endian, uchar rgb if set
std::string objText(const Mesh& mesh, LengthUnit unit);  // shortest round-trip decimals, 1-based
std::string offText(const Mesh& mesh);

// Writes a 3MF package through lib3mf, atomically, declaring `unit` as the model unit
// (millimetre, centimetre or metre; decimetre coordinates are written as millimetres).
// Errors: OutputWriteFailed.
Status write3mf(const std::filesystem::path& path, const Mesh& mesh,
                LengthUnit unit = LengthUnit::Millimetre);

// First vertex with a NaN or infinite coordinate and how many there are, as an error naming
// `path`; nullopt when all are finite.
std::optional<Error> nonFiniteVertexError(const std::filesystem::path& path,
                                          const Vertices& vertices);

// First face with an index outside 0..#V−1, as an error naming `path`; nullopt when none.
std::optional<Error> faceIndexError(const std::filesystem::path& path, const Mesh& mesh);

}  // namespace exofit::io::detail
