// SPDX-License-Identifier: GPL-3.0-or-later
// Binary STL, binary PLY and OBJ writers. These are direct serialisations of an indexed mesh;
// assimp's exporters would first copy the mesh into a scene, force generated normals into OBJ
// and write OBJ coordinates as float, so exofit writes the bytes itself and tests read them back
// with assimp (tests/io/mesh_io_test.cpp).
#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <iterator>

#include "mesh_import.h"

namespace exofit::io::detail {

namespace {

void appendLe(std::string& out, uint32_t bits) {
  if constexpr (std::endian::native == std::endian::big) bits = std::byteswap(bits);
  char b[4];
  std::memcpy(b, &bits, 4);
  out.append(b, 4);
}

void appendFloat(std::string& out, double value) {
  appendLe(out, std::bit_cast<uint32_t>(static_cast<float>(value)));
}

bool hasColors(const Mesh& mesh) {
  return mesh.colors.rows() == mesh.vertices.rows() && mesh.colors.rows() > 0;
}

}  // namespace

std::optional<Error> nonFiniteVertexError(const std::filesystem::path& path,
                                          const Vertices& vertices) {
  Eigen::Index bad = 0, first = -1;
  for (Eigen::Index v = 0; v < vertices.rows(); ++v)
    if (!vertices.row(v).allFinite() && bad++ == 0) first = v;
  if (bad == 0) return std::nullopt;
  return Error{ErrorCode::NonFiniteValue,
               fmt::format("{}: {} {} NaN or infinite coordinates (first: vertex {})",
                           path.string(), bad, bad == 1 ? "vertex has" : "vertices have", first)};
}

std::optional<Error> faceIndexError(const std::filesystem::path& path, const Mesh& mesh) {
  const Eigen::Index nv = mesh.vertexCount();
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.faces(f, k) < 0 || mesh.faces(f, k) >= nv)
        return Error{ErrorCode::IndexOutOfRange,
                     fmt::format("{}: face {} references vertex {}, but there are {} vertices",
                                 path.string(), f, mesh.faces(f, k), nv)};
  return std::nullopt;
}

std::string binaryStlBytes(const Mesh& mesh, LengthUnit unit) {
  std::string out;
  out.reserve(84 + 50 * static_cast<size_t>(mesh.faceCount()));
  // The header must not start with "solid", or readers may take the file for ASCII STL.
  std::string header = fmt::format("exofit binary STL, units {}", unitName(unit));
  header.resize(80, '\0');
  out += header;
  appendLe(out, static_cast<uint32_t>(mesh.faceCount()));
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(f, 0));
    const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(f, 1));
    const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(f, 2));
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const Eigen::Vector3d n =
        cross.norm() > 0 ? Eigen::Vector3d(cross.normalized()) : Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d* p : {&n, &a, &b, &c})
      for (int k = 0; k < 3; ++k) appendFloat(out, (*p)(k));
    out.append(2, '\0');  // attribute byte count
  }
  return out;
}

std::string binaryPlyBytes(const Mesh& mesh, LengthUnit unit) {
  const bool colored = hasColors(mesh);
  std::string out = fmt::format(
      "ply\nformat binary_little_endian 1.0\ncomment exofit mesh, units {}\n"
      "element vertex {}\nproperty float x\nproperty float y\nproperty float z\n{}"
      "element face {}\nproperty list uchar int vertex_indices\nend_header\n",
      unitName(unit), mesh.vertexCount(),
      colored ? "property uchar red\nproperty uchar green\nproperty uchar blue\n" : "",
      mesh.faceCount());
  out.reserve(out.size() + static_cast<size_t>(mesh.vertexCount()) * (colored ? 15 : 12) +
              static_cast<size_t>(mesh.faceCount()) * 13);
  for (Eigen::Index v = 0; v < mesh.vertexCount(); ++v) {
    for (int k = 0; k < 3; ++k) appendFloat(out, mesh.vertices(v, k));
    if (colored)
      for (int k = 0; k < 3; ++k) out.push_back(static_cast<char>(mesh.colors(v, k)));
  }
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    out.push_back(3);
    for (int k = 0; k < 3; ++k) appendLe(out, static_cast<uint32_t>(mesh.faces(f, k)));
  }
  return out;
}

std::string objText(const Mesh& mesh, LengthUnit unit) {
  const bool colored = hasColors(mesh);
  std::string out = fmt::format("# exofit mesh, units {}\n", unitName(unit));
  out.reserve(static_cast<size_t>(mesh.vertexCount()) * (colored ? 64 : 44) +
              static_cast<size_t>(mesh.faceCount()) * 24);
  auto it = std::back_inserter(out);
  for (Eigen::Index v = 0; v < mesh.vertexCount(); ++v) {
    // fmt's "{}" prints the shortest decimal that reads back to the same double.
    fmt::format_to(it, "v {} {} {}", mesh.vertices(v, 0), mesh.vertices(v, 1), mesh.vertices(v, 2));
    if (colored)  // the common "v x y z r g b" extension, colours in 0..1
      fmt::format_to(it, " {:.6g} {:.6g} {:.6g}", mesh.colors(v, 0) / 255.0,
                     mesh.colors(v, 1) / 255.0, mesh.colors(v, 2) / 255.0);
    out.push_back('\n');
  }
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f)
    fmt::format_to(it, "f {} {} {}\n", mesh.faces(f, 0) + 1, mesh.faces(f, 1) + 1,
                   mesh.faces(f, 2) + 1);
  return out;
}

}  // namespace exofit::io::detail
