// SPDX-License-Identifier: GPL-3.0-or-later
// Minimal glTF 2.0 writers for the tests (exofit itself does not write glTF): one mesh, one
// primitive, float positions and uint32 indices, optionally a node translation.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "exofit/core/mesh.h"
#include "test_files.h"

namespace exofit::test {

enum class GltfLayout { Glb, EmbeddedBase64, ExternalBin };

struct GltfOptions {
  GltfLayout layout = GltfLayout::Glb;
  std::array<double, 3> translation{0, 0, 0};  // node translation, file units
  bool splitCorners = false;  // every triangle gets its own three vertices (as at UV seams)
};

inline std::string base64(std::string_view data) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < data.size(); i += 3) {
    uint32_t n = static_cast<uint8_t>(data[i]) << 16;
    if (i + 1 < data.size()) n |= static_cast<uint8_t>(data[i + 1]) << 8;
    if (i + 2 < data.size()) n |= static_cast<uint8_t>(data[i + 2]);
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += i + 1 < data.size() ? table[(n >> 6) & 63] : '=';
    out += i + 2 < data.size() ? table[n & 63] : '=';
  }
  return out;
}

// Writes `mesh` (coordinates taken as they are, i.e. in metres for a conforming file).
inline void writeGltfForTest(const std::filesystem::path& path, const Mesh& mesh,
                             const GltfOptions& options = {}) {
  Vertices v = mesh.vertices;
  Faces f = mesh.faces;
  if (options.splitCorners) {
    v.resize(3 * mesh.faceCount(), 3);
    for (Eigen::Index t = 0; t < mesh.faceCount(); ++t)
      for (int k = 0; k < 3; ++k) {
        v.row(3 * t + k) = mesh.vertices.row(mesh.faces(t, k));
        f(t, k) = static_cast<int>(3 * t + k);
      }
  }
  std::string bin;
  Eigen::RowVector3d lo = v.colwise().minCoeff(), hi = v.colwise().maxCoeff();
  for (Eigen::Index i = 0; i < v.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      const float x = static_cast<float>(v(i, k));
      bin.append(reinterpret_cast<const char*>(&x), 4);
    }
  const size_t positionBytes = bin.size();
  for (Eigen::Index i = 0; i < f.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      const uint32_t idx = static_cast<uint32_t>(f(i, k));
      bin.append(reinterpret_cast<const char*>(&idx), 4);
    }
  std::string uri;
  if (options.layout == GltfLayout::EmbeddedBase64)
    uri = ",\"uri\":\"data:application/octet-stream;base64," + base64(bin) + "\"";
  if (options.layout == GltfLayout::ExternalBin) {
    const std::filesystem::path binPath = std::filesystem::path(path).replace_extension(".bin");
    writeBytes(binPath, bin);
    uri = ",\"uri\":\"" + binPath.filename().string() + "\"";
  }
  char bounds[256];
  std::snprintf(bounds, sizeof bounds, "\"min\":[%.9g,%.9g,%.9g],\"max\":[%.9g,%.9g,%.9g]",
                static_cast<float>(lo(0)), static_cast<float>(lo(1)), static_cast<float>(lo(2)),
                static_cast<float>(hi(0)), static_cast<float>(hi(1)), static_cast<float>(hi(2)));
  char node[128];
  std::snprintf(node, sizeof node, "{\"mesh\":0,\"translation\":[%.17g,%.17g,%.17g]}",
                options.translation[0], options.translation[1], options.translation[2]);
  std::string json =
      std::string("{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],") +
      "\"nodes\":[" + node + "]," +
      "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}]," +
      "\"buffers\":[{\"byteLength\":" + std::to_string(bin.size()) + uri + "}]," +
      "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":" +
      std::to_string(positionBytes) +
      ",\"target\":34962},{\"buffer\":0,\"byteOffset\":" + std::to_string(positionBytes) +
      ",\"byteLength\":" + std::to_string(bin.size() - positionBytes) + ",\"target\":34963}]," +
      "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":" +
      std::to_string(v.rows()) + ",\"type\":\"VEC3\"," + bounds +
      "},{\"bufferView\":1,\"componentType\":5125,\"count\":" + std::to_string(3 * f.rows()) +
      ",\"type\":\"SCALAR\"}]}";
  if (options.layout != GltfLayout::Glb) {
    writeBytes(path, json);
    return;
  }
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin += '\0';
  std::string glb = "glTF";
  auto u32 = [&](uint32_t x) { glb.append(reinterpret_cast<const char*>(&x), 4); };
  u32(2);
  u32(static_cast<uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  u32(static_cast<uint32_t>(json.size()));
  glb += "JSON";
  glb += json;
  u32(static_cast<uint32_t>(bin.size()));
  glb.append("BIN\0", 4);
  glb += bin;
  writeBytes(path, glb);
}

}  // namespace exofit::test
