// SPDX-License-Identifier: GPL-3.0-or-later
// OFF, read and written by exofit: assimp's OFF reader replaces an out-of-range index by the last
// vertex and drops faces of more than nine corners without an error, which would hand on a
// silently different mesh.
#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "file_access.h"
#include "format_checks.h"
#include "mesh_import.h"
#include "text_scan.h"

namespace exofit::io::detail {

namespace fs = std::filesystem;

namespace {

// Line-oriented view of an OFF body: blank lines and '#' comments skipped.
class OffLines {
 public:
  explicit OffLines(std::string_view text) : text_(text) {}

  // The next non-empty line with its comment removed; false at the end.
  bool next(std::string_view& line) {
    while (pos_ < text_.size()) {
      size_t eol = text_.find('\n', pos_);
      if (eol == std::string_view::npos) eol = text_.size();
      std::string_view l = text_.substr(pos_, eol - pos_);
      pos_ = eol + 1;
      ++lineNo_;
      if (const size_t hash = l.find('#'); hash != std::string_view::npos) l = l.substr(0, hash);
      if (l.find_first_not_of(" \t\r\f\v") == std::string_view::npos) continue;
      line = l;
      return true;
    }
    return false;
  }
  int line() const { return lineNo_; }
  size_t offset() const { return pos_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int lineNo_ = 0;
};

struct OffHeader {
  bool homogeneous = false;
  int64_t vertices = 0, faces = 0;
};

}  // namespace

Result<ImportedMesh> readOff(const fs::path& path) {
  auto bytes = readWholeFile(path);
  if (!bytes) return std::unexpected(bytes.error());
  const std::string_view text = *bytes;
  auto bad = [&](ErrorCode code, int lineNo, std::string_view what) {
    return fail(code, fmt::format("{}: line {}: {}", path.string(), lineNo, what));
  };

  // Header: an optional keyword [ST][C][N][4][n]OFF, then #vertices #faces #edges.
  OffLines lines(text);
  std::string_view line;
  if (!lines.next(line))
    return fail(ErrorCode::EmptyFile, fmt::format("{}: OFF file holds nothing", path.string()));
  TextScanner header(line);
  std::string_view tok = header.next();
  OffHeader h;
  if (tok.ends_with("OFF")) {
    const std::string_view prefix = tok.substr(0, tok.size() - 3);
    if (prefix.find_first_not_of("STCN4n") != std::string_view::npos)
      return bad(ErrorCode::MalformedFile, lines.line(),
                 fmt::format("unknown OFF keyword '{}'", clipToken(tok)));
    if (prefix.find('n') != std::string_view::npos)
      return bad(ErrorCode::UnsupportedFormat, lines.line(),
                 "nOFF (vertices of a given dimension) is not supported");
    h.homogeneous = prefix.find('4') != std::string_view::npos;
    if (header.next() == "BINARY")
      return bad(ErrorCode::UnsupportedFormat, lines.line(),
                 "binary OFF is not supported; use ASCII OFF");
    header = TextScanner(line);
    header.next();
    tok = header.next();
  } else if (looksBinary(text.substr(0, 4096))) {
    return fail(ErrorCode::MalformedFile,
                fmt::format("{}: holds binary data and no OFF keyword", path.string()));
  }
  // The counts may follow the keyword on its line or stand on the next line; the edge count
  // is often omitted.
  std::vector<std::string_view> countTokens;
  for (; !tok.empty(); tok = header.next()) countTokens.push_back(tok);
  if (countTokens.empty()) {
    if (!lines.next(line))
      return fail(
          ErrorCode::TruncatedFile,
          fmt::format("{}: OFF header ends before the vertex and face counts", path.string()));
    TextScanner countLine(line);
    for (std::string_view t = countLine.next(); !t.empty(); t = countLine.next())
      countTokens.push_back(t);
  }
  if (countTokens.size() < 2)
    return bad(ErrorCode::MalformedFile, lines.line(), "expected the vertex and face counts");
  int64_t counts[2] = {0, 0};
  for (int k = 0; k < 2; ++k)
    if (!parseInteger(countTokens[k], counts[k]) || counts[k] < 0)
      return bad(ErrorCode::MalformedFile, lines.line(),
                 fmt::format("'{}' is not a vertex or face count", clipToken(countTokens[k])));
  h.vertices = counts[0];
  h.faces = counts[1];
  if (h.vertices > 0x7fffffff || h.faces > 0x7fffffff)
    return fail(
        ErrorCode::UnsupportedFormat,
        fmt::format("{}: OFF declares {} vertices and {} faces; at most 2^31-1 are supported",
                    path.string(), h.vertices, h.faces));
  if (h.faces == 0)
    return fail(ErrorCode::EmptyFile, fmt::format("{}: OFF declares no faces", path.string()));

  // Every vertex and face occupies at least a few bytes; refuse counts the file cannot hold
  // before reserving memory for them.
  const uint64_t minimumBytes =
      6 * static_cast<uint64_t>(h.vertices) + 4 * static_cast<uint64_t>(h.faces);
  if (minimumBytes > text.size() - std::min(text.size(), lines.offset()) + 8)
    return fail(ErrorCode::TruncatedFile,
                fmt::format("{}: OFF declares {} vertices and {} faces, more than its {} bytes can "
                            "hold",
                            path.string(), h.vertices, h.faces, text.size()));

  ImportedMesh out;
  out.encoding = "ascii";
  out.mesh.vertices.resize(h.vertices, 3);
  for (int64_t v = 0; v < h.vertices; ++v) {
    if (!lines.next(line))
      return fail(ErrorCode::TruncatedFile, fmt::format("{}: OFF ends after {} of its {} vertices",
                                                        path.string(), v, h.vertices));
    TextScanner s(line);
    double c[4] = {0, 0, 0, 1};
    for (int k = 0; k < (h.homogeneous ? 4 : 3); ++k) {
      const std::string_view t = s.next();
      if (!parseNumber(t, c[k]))
        return bad(ErrorCode::MalformedFile, lines.line(),
                   fmt::format("vertex {} needs {} numeric coordinates, found '{}'", v,
                               h.homogeneous ? 4 : 3, clipToken(t)));
    }
    for (int k = 0; k < 3; ++k) {
      const double value = h.homogeneous ? c[k] / c[3] : c[k];
      if (!std::isfinite(value))
        return bad(ErrorCode::NonFiniteValue, lines.line(),
                   fmt::format("vertex {} has a NaN or infinite coordinate", v));
      out.mesh.vertices(v, k) = value;
    }
  }
  std::vector<int> tri;
  tri.reserve(static_cast<size_t>(h.faces) * 3);
  for (int64_t f = 0; f < h.faces; ++f) {
    if (!lines.next(line))
      return fail(ErrorCode::TruncatedFile,
                  fmt::format("{}: OFF ends after {} of its {} faces", path.string(), f, h.faces));
    TextScanner s(line);
    int64_t n = 0;
    const std::string_view t = s.next();
    if (!parseInteger(t, n) || n < 1)
      return bad(
          ErrorCode::MalformedFile, lines.line(),
          fmt::format("face {} must start with its corner count, found '{}'", f, clipToken(t)));
    std::vector<int> corners;
    corners.reserve(static_cast<size_t>(std::min<int64_t>(n, 64)));
    for (int64_t k = 0; k < n; ++k) {
      const std::string_view it = s.next();
      int64_t index = 0;
      if (it.empty())
        return bad(ErrorCode::MalformedFile, lines.line(),
                   fmt::format("face {} declares {} corners but lists {}", f, n, k));
      if (!parseInteger(it, index))
        return bad(ErrorCode::MalformedFile, lines.line(),
                   fmt::format("'{}' is not a vertex index", clipToken(it)));
      if (index < 0 || index >= h.vertices)
        return bad(ErrorCode::IndexOutOfRange, lines.line(),
                   fmt::format("face {} references vertex {}, but the file has {} vertices (0..{})",
                               f, index, h.vertices, h.vertices - 1));
      corners.push_back(static_cast<int>(index));
    }
    if (n < 3) {
      ++out.droppedPrimitives;
      continue;
    }
    for (size_t k = 1; k + 1 < corners.size(); ++k)  // fan: OFF polygons are convex by convention
      tri.insert(tri.end(), {corners[0], corners[k], corners[k + 1]});
  }
  if (tri.empty())
    return fail(ErrorCode::EmptyFile,
                fmt::format("{}: OFF holds no polygons of three or more corners", path.string()));
  out.mesh.faces.resize(static_cast<Eigen::Index>(tri.size() / 3), 3);
  std::copy(tri.begin(), tri.end(), out.mesh.faces.data());
  return out;
}

std::string offText(const Mesh& mesh) {
  std::string out = fmt::format("OFF\n{} {} 0\n", mesh.vertexCount(), mesh.faceCount());
  out.reserve(out.size() + static_cast<size_t>(mesh.vertexCount()) * 40 +
              static_cast<size_t>(mesh.faceCount()) * 24);
  for (Eigen::Index v = 0; v < mesh.vertexCount(); ++v)
    fmt::format_to(std::back_inserter(out), "{} {} {}\n", mesh.vertices(v, 0), mesh.vertices(v, 1),
                   mesh.vertices(v, 2));
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f)
    fmt::format_to(std::back_inserter(out), "3 {} {} {}\n", mesh.faces(f, 0), mesh.faces(f, 1),
                   mesh.faces(f, 2));
  return out;
}

}  // namespace exofit::io::detail
