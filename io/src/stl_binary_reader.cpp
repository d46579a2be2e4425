// SPDX-License-Identifier: GPL-3.0-or-later
// Streaming binary STL reader. assimp materialises three float vertices, a normal per corner
// and a heap-allocated index list per triangle before welding is possible; on a 1 M-triangle
// scan that costs 3.5× the file in memory and ~0.6 s (docs/performance.md). This reader keeps
// one 1 MiB chunk of the file and the welded result.
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <vector>

#include "mesh_import.h"
#include "vertex_welder.h"

namespace exofit::io::detail {

namespace fs = std::filesystem;

namespace {

constexpr size_t kHeaderBytes = 84;
constexpr size_t kTriangleBytes = 50;  // normal, 3 vertices (float32 ×12), 2 attribute bytes
constexpr size_t kChunkTriangles = 20000;

float floatAt(const char* p) {
  uint32_t bits;
  std::memcpy(&bits, p, 4);
  if constexpr (std::endian::native == std::endian::big) bits = std::byteswap(bits);
  return std::bit_cast<float>(bits);
}

// Closes a descriptor on scope exit.
struct FileDescriptor {
  int fd = -1;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

bool readFully(int fd, char* buffer, size_t bytes, size_t& got) {
  got = 0;
  while (got < bytes) {
    const ssize_t n = ::read(fd, buffer + got, bytes - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    if (n == 0) break;
    got += static_cast<size_t>(n);
  }
  return true;
}

}  // namespace

Result<ImportedMesh> readBinaryStl(const fs::path& path, uint32_t triangleCount) {
  FileDescriptor file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0)
    return fail(ErrorCode::FileUnreadable,
                fmt::format("{}: cannot be opened ({})", path.string(), std::strerror(errno)));
  if (::lseek(file.fd, static_cast<off_t>(kHeaderBytes), SEEK_SET) < 0)
    return fail(ErrorCode::FileUnreadable, fmt::format("{}: cannot seek past the header ({})",
                                                       path.string(), std::strerror(errno)));
  ImportedMesh out;
  out.encoding = "binary";
  out.mesh.faces.resize(triangleCount, 3);
  ExactVertexWelder welder(triangleCount / 2 + 3);
  std::vector<char> chunk(kChunkTriangles * kTriangleBytes);
  size_t done = 0;
  while (done < triangleCount) {
    const size_t want = std::min<size_t>(kChunkTriangles, triangleCount - done);
    size_t got = 0;
    if (!readFully(file.fd, chunk.data(), want * kTriangleBytes, got))
      return fail(ErrorCode::FileUnreadable,
                  fmt::format("{}: read failed ({})", path.string(), std::strerror(errno)));
    if (got < want * kTriangleBytes)  // the file shrank after classifyStl measured it
      return fail(ErrorCode::TruncatedFile,
                  fmt::format("{}: binary STL ends inside triangle {} of {}", path.string(),
                              done + got / kTriangleBytes + 1, triangleCount));
    for (size_t t = 0; t < want; ++t) {
      const char* rec = chunk.data() + t * kTriangleBytes + 12;  // skip the stored normal
      for (int k = 0; k < 3; ++k) {
        const float x = floatAt(rec + 12 * k), y = floatAt(rec + 12 * k + 4),
                    z = floatAt(rec + 12 * k + 8);
        if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
          return fail(ErrorCode::NonFiniteValue,
                      fmt::format("{}: triangle {} has a NaN or infinite coordinate ({}, {}, {})",
                                  path.string(), done + t, x, y, z));
        out.mesh.faces(static_cast<Eigen::Index>(done + t), k) =
            static_cast<int>(welder.add(x, y, z));
      }
    }
    done += want;
  }
  const std::vector<float>& xyz = welder.positions();
  out.mesh.vertices.resize(static_cast<Eigen::Index>(welder.size()), 3);
  std::copy(xyz.begin(), xyz.end(), out.mesh.vertices.data());
  out.weldedVertices =
      static_cast<Eigen::Index>(3 * static_cast<size_t>(triangleCount) - welder.size());
  return out;
}

}  // namespace exofit::io::detail
