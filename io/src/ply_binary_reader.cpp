// SPDX-License-Identifier: GPL-3.0-or-later
// Binary PLY reader for the common scan layout (triangles and quads). assimp keeps every face
// as its own heap array and a DOM of the file; on a 1 M-triangle scan its import alone costs
// ~0.45 s of CPU and 3.8× the file in memory (docs/performance.md). This reader decodes the bytes
// that checkPlyBytes has already walked. Files with larger polygons go to assimp, whose ear
// clipping handles concave polygons.
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include "mesh_import.h"

namespace exofit::io::detail {

namespace fs = std::filesystem;

namespace {

// Reads scalars of any PLY type from the body, swapping bytes for the other endianness.
class PlyCursor {
 public:
  PlyCursor(std::string_view body, bool swap) : body_(body), swap_(swap) {}

  double scalar(PlyScalar type) {
    unsigned char b[8];
    const size_t n = plyScalarSize(type);
    std::memcpy(b, body_.data() + pos_, n);
    pos_ += n;
    if (swap_) std::reverse(b, b + n);
    auto as = [&](auto v) {
      std::memcpy(&v, b, sizeof v);
      return static_cast<double>(v);
    };
    switch (type) {
      case PlyScalar::Int8:
        return as(int8_t{});
      case PlyScalar::UInt8:
        return as(uint8_t{});
      case PlyScalar::Int16:
        return as(int16_t{});
      case PlyScalar::UInt16:
        return as(uint16_t{});
      case PlyScalar::Int32:
        return as(int32_t{});
      case PlyScalar::UInt32:
        return as(uint32_t{});
      case PlyScalar::Float32:
        return as(float{});
      case PlyScalar::Float64:
        return as(double{});
    }
    return 0.0;
  }
  int64_t integer(PlyScalar type) { return static_cast<int64_t>(scalar(type)); }
  void skip(size_t bytes) { pos_ += bytes; }

 private:
  std::string_view body_;
  bool swap_;
  size_t pos_ = 0;
};

void skipProperty(PlyCursor& c, const PlyProperty& p) {
  if (!p.isList) {
    c.skip(plyScalarSize(p.type));
    return;
  }
  const int64_t n = c.integer(p.countType);  // non-negative: checkPlyBytes verified it
  c.skip(static_cast<size_t>(n) * plyScalarSize(p.type));
}

unsigned char colourByte(double value, PlyScalar type) {
  double v = value;
  if (type == PlyScalar::Float32 || type == PlyScalar::Float64) v *= 255.0;
  if (type == PlyScalar::UInt16) v /= 257.0;
  return static_cast<unsigned char>(std::lround(std::clamp(v, 0.0, 255.0)));
}

// Plain float vector arithmetic in the order assimp's aiVector3D uses (normalising multiplies by
// the reciprocal length), so that the concavity test below decides exactly as assimp's does.
struct Float3 {
  float x, y, z;
  Float3 operator-(const Float3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  float dot(const Float3& o) const { return x * o.x + y * o.y + z * o.z; }
  Float3 normalized() const {
    const float length = std::sqrt(x * x + y * y + z * z);
    if (length == 0.0f) return *this;
    const float inverse = 1.0f / length;
    return {x * inverse, y * inverse, z * inverse};
  }
};

// The two triangles of quad q: the fan starts at the concave corner if there is one, the rule of
// assimp's Triangulate step for quads. On the MakeHuman bodies both readers give the same
// triangles in the same order; assimp's ear clipping starts ~1 % of them at another corner.
std::array<int, 6> splitQuad(const Vertices& v, const std::array<int, 4>& q) {
  auto at = [&](int k) {
    const int i = q[static_cast<size_t>(k % 4)];
    return Float3{static_cast<float>(v(i, 0)), static_cast<float>(v(i, 1)),
                  static_cast<float>(v(i, 2))};
  };
  int start = 0;
  for (int i = 0; i < 4; ++i) {
    const Float3 p = at(i);
    const Float3 left = (at(i + 3) - p).normalized(), diagonal = (at(i + 2) - p).normalized(),
                 right = (at(i + 1) - p).normalized();
    const float angle = std::acos(left.dot(diagonal)) + std::acos(right.dot(diagonal));
    if (angle > std::numbers::pi_v<float>) {
      start = i;
      break;
    }
  }
  auto corner = [&](int k) { return q[static_cast<size_t>((start + k) % 4)]; };
  return {corner(0), corner(1), corner(2), corner(0), corner(2), corner(3)};
}

}  // namespace

Result<ImportedMesh> readBinaryPly(const fs::path& path, const PlyHeader& header,
                                   std::string_view bytes) {
  const bool swap = (header.encoding == PlyEncoding::BinaryBigEndian) !=
                    (std::endian::native == std::endian::big);
  PlyCursor cursor(bytes.substr(header.bodyOffset), swap);
  ImportedMesh out;
  out.encoding = "binary";
  std::vector<int> tri;
  bool haveVertices = false;
  for (const PlyElement& e : header.elements) {
    if (e.name == "vertex") {
      // Role of each property: 0–2 position, 3–5 colour, −1 other.
      std::vector<int> role;
      int colourChannels = 0;
      for (const PlyProperty& p : e.properties) {
        const char* names[] = {"x", "y", "z", "red", "green", "blue"};
        int r = -1;
        for (int k = 0; k < 6; ++k)
          if (!p.isList && p.name == names[k]) r = k;
        if (r >= 3) ++colourChannels;
        role.push_back(r);
      }
      out.mesh.vertices.resize(static_cast<Eigen::Index>(e.count), 3);
      if (colourChannels == 3) out.mesh.colors.resize(static_cast<Eigen::Index>(e.count), 3);
      for (uint64_t i = 0; i < e.count; ++i) {
        const auto row = static_cast<Eigen::Index>(i);
        for (size_t k = 0; k < e.properties.size(); ++k) {
          const PlyProperty& p = e.properties[k];
          if (role[k] < 0) {
            skipProperty(cursor, p);
            continue;
          }
          const double value = cursor.scalar(p.type);
          if (role[k] < 3)
            out.mesh.vertices(row, role[k]) = value;
          else if (colourChannels == 3)
            out.mesh.colors(row, role[k] - 3) = colourByte(value, p.type);
        }
      }
      if (auto err = nonFiniteVertexError(path, out.mesh.vertices)) return std::unexpected(*err);
      haveVertices = true;
      continue;
    }
    if (e.name != "face") {
      for (uint64_t i = 0; i < e.count; ++i)
        for (const PlyProperty& p : e.properties) skipProperty(cursor, p);
      continue;
    }
    const int64_t nv = out.mesh.vertices.rows();
    tri.reserve(tri.size() + static_cast<size_t>(e.count) * 3);
    for (uint64_t f = 0; f < e.count; ++f)
      for (const PlyProperty& p : e.properties) {
        if (!(p.isList && (p.name == "vertex_indices" || p.name == "vertex_index"))) {
          skipProperty(cursor, p);
          continue;
        }
        const int64_t n = cursor.integer(p.countType);
        std::array<int, 4> corners{};
        for (int64_t k = 0; k < n; ++k) {
          const int64_t index = cursor.integer(p.type);
          if (!haveVertices || index < 0 || index >= nv)
            return fail(ErrorCode::IndexOutOfRange,
                        fmt::format("{}: face {} references vertex {}, but the file has {} "
                                    "vertices (0..{})",
                                    path.string(), f, index, nv, nv - 1));
          if (k < 4) corners[static_cast<size_t>(k)] = static_cast<int>(index);
        }
        if (n == 3) {
          tri.insert(tri.end(), corners.begin(), corners.begin() + 3);
        } else if (n == 4) {
          const std::array<int, 6> two = splitQuad(out.mesh.vertices, corners);
          tri.insert(tri.end(), two.begin(), two.end());
        } else {
          assert(n < 3 && "readMesh sends polygons beyond quads to assimp");
          ++out.droppedPrimitives;  // points and line segments
        }
      }
  }
  if (tri.empty())
    return fail(ErrorCode::EmptyFile, fmt::format("{}: holds no triangles", path.string()));
  out.mesh.faces.resize(static_cast<Eigen::Index>(tri.size() / 3), 3);
  std::copy(tri.begin(), tri.end(), out.mesh.faces.data());
  return out;
}

}  // namespace exofit::io::detail
