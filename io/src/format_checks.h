// SPDX-License-Identifier: GPL-3.0-or-later
// Structural checks of mesh and cloud files before a library parses them (internal to io).
// Libraries such as assimp trust headers: a binary STL or PLY whose counts exceed the file, a
// truncated ASCII PLY or an out-of-range OFF index is read as garbage or clamped silently. These
// checks read the file's structure without building geometry and turn every such case into a
// named error whose message starts with the path.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/io/mesh_io.h"

namespace exofit::io::detail {

// The first `maxBytes` bytes of a file (fewer when the file is shorter).
Result<std::string> readPrefix(const std::filesystem::path& path, size_t maxBytes);

enum class StlEncoding { Ascii, Binary };

struct StlLayout {
  StlEncoding encoding = StlEncoding::Binary;
  uint32_t triangleCount = 0;  // binary only: the header's count, consistent with the size
};

// Decides ASCII or binary: binary when 84 + 50·count equals the size (even if the header starts
// with "solid", as many exporters write), ASCII when the text starts with "solid" and is
// printable. Errors: TruncatedFile (count exceeds the size, or ends inside a triangle),
// EmptyFile (0 triangles), MalformedFile.
Result<StlLayout> classifyStl(const std::filesystem::path& path, uint64_t fileSize);

// Checks the ASCII STL grammar: solid, facets of exactly three vertices with numeric
// coordinates, endsolid. Errors: EmptyFile (no facets), TruncatedFile, MalformedFile.
Status checkAsciiStl(const std::filesystem::path& path);

// PLY header, as declared.
enum class PlyScalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct PlyProperty {
  std::string name;
  PlyScalar type = PlyScalar::Float32;  // the value type (of the items, for a list)
  bool isList = false;
  PlyScalar countType = PlyScalar::UInt8;  // lists only
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
  const PlyProperty* find(std::string_view propertyName) const;
};

enum class PlyEncoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::Ascii;
  std::vector<PlyElement> elements;
  size_t bodyOffset = 0;        // bytes before the first element's data
  uint64_t maxFaceCorners = 0;  // longest face vertex_indices list found in the body
  const PlyElement* find(std::string_view elementName) const;
};

// Bytes of one value of `type`.
size_t plyScalarSize(PlyScalar type);

// Parses the header and walks the body to check that it holds exactly what the header declares
// (every list count, every number in ASCII). Requires a vertex element with scalar x, y, z.
// Errors: MalformedFile, TruncatedFile, UnsupportedFormat (more than 2^31−1 elements).
Result<PlyHeader> checkPly(const std::filesystem::path& path);

// The same on the file's bytes already in memory (`bytes` is the whole file).
Result<PlyHeader> checkPlyBytes(const std::filesystem::path& path, std::string_view bytes);

// Checks an OBJ file: text, numeric vertex coordinates, face indices within the vertex list
// (1-based or negative-relative), at least one face. Errors: EmptyFile, MalformedFile,
// IndexOutOfRange.
Status checkObj(const std::filesystem::path& path);

// Checks a glTF (.gltf JSON with its buffers) or GLB container: header, chunk lengths, buffer
// sizes and buffer views. Errors: TruncatedFile, MalformedFile, FileNotFound (external buffer),
// UnsupportedFormat (not glTF 2.0).
Status checkGltf(const std::filesystem::path& path, MeshFormat format, uint64_t fileSize);

// Checks the ZIP signature of a 3MF package. Errors: MalformedFile.
Status checkZipSignature(const std::filesystem::path& path);

// The binary data check: a NUL byte in the first `prefix` bytes of a text format.
bool looksBinary(std::string_view prefix);

}  // namespace exofit::io::detail
