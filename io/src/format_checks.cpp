// SPDX-License-Identifier: GPL-3.0-or-later
#include "format_checks.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cstring>

#include "exofit/core/progress.h"
#include "file_access.h"
#include "text_scan.h"

namespace exofit::io::detail {

namespace fs = std::filesystem;

namespace {

std::unexpected<Error> failAt(ErrorCode code, const fs::path& path, std::string_view what) {
  return fail(code, fmt::format("{}: {}", path.string(), what));
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

uint32_t le32(const char* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  if constexpr (std::endian::native == std::endian::big) v = std::byteswap(v);
  return v;
}

}  // namespace

Result<std::string> readPrefix(const fs::path& path, size_t maxBytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    return failAt(ErrorCode::FileUnreadable, path,
                  fmt::format("cannot be opened ({})", std::strerror(errno)));
  std::string bytes(maxBytes, '\0');
  size_t done = 0;
  while (done < maxBytes) {
    const ssize_t n = ::read(fd, bytes.data() + done, maxBytes - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      return failAt(ErrorCode::FileUnreadable, path,
                    fmt::format("cannot be read ({})", std::strerror(err)));
    }
    if (n == 0) break;
    done += static_cast<size_t>(n);
  }
  ::close(fd);
  bytes.resize(done);
  return bytes;
}

bool looksBinary(std::string_view prefix) { return prefix.find('\0') != std::string_view::npos; }

// ---- STL ---------------------------------------------------------------------------------------

Result<StlLayout> classifyStl(const fs::path& path, uint64_t fileSize) {
  auto prefix = readPrefix(path, 4096);
  if (!prefix) return std::unexpected(prefix.error());
  const std::string& p = *prefix;
  uint32_t count = 0;
  uint64_t expected = 0;
  if (fileSize >= 84 && p.size() >= 84) {
    count = le32(p.data() + 80);
    expected = 84 + 50 * static_cast<uint64_t>(count);
    if (expected == fileSize) {
      if (count == 0)
        return failAt(ErrorCode::EmptyFile, path, "binary STL header declares 0 triangles");
      return StlLayout{StlEncoding::Binary, count};
    }
  }
  // ASCII: "solid" after optional whitespace, and text only (binary exporters also write
  // "solid" into the 80-byte header, but their triangle data is not printable).
  const size_t first = p.find_first_not_of(" \t\r\n");
  const bool startsSolid = first != std::string::npos && iequals(p.substr(first, 5), "solid");
  const bool printable = std::ranges::all_of(p, [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u >= 0x20 ? u != 0x7f : (c == '\t' || c == '\n' || c == '\r' || c == '\f');
  });
  if (startsSolid && printable) return StlLayout{StlEncoding::Ascii, 0};
  if (fileSize < 84)
    return failAt(ErrorCode::TruncatedFile, path,
                  fmt::format("{} bytes is shorter than the 84-byte binary STL header and the "
                              "file is not ASCII STL",
                              fileSize));
  if (expected > fileSize) {
    const uint64_t whole = (fileSize - 84) / 50;
    if ((fileSize - 84) % 50 != 0)
      return failAt(ErrorCode::TruncatedFile, path,
                    fmt::format("binary STL ends inside triangle {} of the {} its header declares "
                                "({} bytes, {} expected); the file is truncated",
                                whole + 1, count, fileSize, expected));
    return failAt(ErrorCode::TruncatedFile, path,
                  fmt::format("binary STL header declares {} triangles ({} bytes) but the file "
                              "holds {} bytes ({} triangles); it is truncated or its triangle "
                              "count is wrong",
                              count, expected, fileSize, whole));
  }
  if (count == 0)
    return failAt(ErrorCode::MalformedFile, path,
                  fmt::format("binary STL header declares 0 triangles but {} bytes of data "
                              "follow; the triangle count is wrong",
                              fileSize - 84));
  logWarning(fmt::format("{}: {} bytes after the {} triangles of the binary STL are ignored",
                         path.string(), fileSize - expected, count));
  return StlLayout{StlEncoding::Binary, count};
}

namespace {

// Walks the ASCII STL grammar token by token.
class AsciiStlChecker {
 public:
  AsciiStlChecker(const fs::path& path, std::string_view text) : path_(path), s_(text) {}

  Status run() {
    if (!iequals(s_.next(), "solid"))
      return failAt(ErrorCode::MalformedFile, path_, "ASCII STL must start with 'solid'");
    s_.skipLine();
    while (true) {
      const std::string_view tok = s_.next();
      if (tok.empty())
        return failAt(ErrorCode::TruncatedFile, path_,
                      fmt::format("ASCII STL ends after {} facets without 'endsolid'", facets_));
      if (iequals(tok, "endsolid")) {
        s_.skipLine();
        if (s_.atEnd()) break;
        if (!iequals(s_.next(), "solid"))
          return malformed("expected 'solid' or the end of the file after 'endsolid'");
        s_.skipLine();
        continue;
      }
      if (!iequals(tok, "facet"))
        return malformed(fmt::format("expected 'facet' or 'endsolid', found '{}'", clipToken(tok)));
      if (auto st = facet(); !st) return st;
    }
    if (facets_ == 0) return failAt(ErrorCode::EmptyFile, path_, "ASCII STL holds no facets");
    return {};
  }

 private:
  Status facet() {
    if (auto st = expect("normal"); !st) return st;
    if (auto st = numbers(3); !st) return st;
    if (auto st = expect("outer"); !st) return st;
    if (auto st = expect("loop"); !st) return st;
    int vertices = 0;
    std::string_view tok = s_.next();
    while (iequals(tok, "vertex")) {
      if (auto st = numbers(3); !st) return st;
      ++vertices;
      tok = s_.next();
    }
    if (tok.empty()) return truncated();
    if (!iequals(tok, "endloop"))
      return malformed(fmt::format("expected 'vertex' or 'endloop', found '{}'", clipToken(tok)));
    if (vertices != 3)
      return malformed(fmt::format("facet {} has {} vertices; STL facets have exactly 3",
                                   facets_ + 1, vertices));
    if (auto st = expect("endfacet"); !st) return st;
    ++facets_;
    return {};
  }
  Status expect(std::string_view word) {
    const std::string_view tok = s_.next();
    if (tok.empty()) return truncated();
    if (!iequals(tok, word))
      return malformed(fmt::format("expected '{}', found '{}'", word, clipToken(tok)));
    return {};
  }
  Status numbers(int n) {
    for (int i = 0; i < n; ++i) {
      const std::string_view tok = s_.next();
      double v;
      if (tok.empty()) return truncated();
      if (!parseNumber(tok, v))
        return malformed(fmt::format("'{}' is not a number", clipToken(tok)));
    }
    return {};
  }
  std::unexpected<Error> truncated() {
    return failAt(ErrorCode::TruncatedFile, path_,
                  fmt::format("ASCII STL ends inside facet {}", facets_ + 1));
  }
  std::unexpected<Error> malformed(std::string_view what) {
    return failAt(ErrorCode::MalformedFile, path_, fmt::format("line {}: {}", s_.line(), what));
  }

  const fs::path& path_;
  TextScanner s_;
  int facets_ = 0;
};

}  // namespace

Status checkAsciiStl(const fs::path& path) {
  auto text = readWholeFile(path);
  if (!text) return std::unexpected(text.error());
  return AsciiStlChecker(path, *text).run();
}

// ---- PLY ---------------------------------------------------------------------------------------

const PlyProperty* PlyElement::find(std::string_view propertyName) const {
  for (const PlyProperty& p : properties)
    if (p.name == propertyName) return &p;
  return nullptr;
}

const PlyElement* PlyHeader::find(std::string_view elementName) const {
  for (const PlyElement& e : elements)
    if (e.name == elementName) return &e;
  return nullptr;
}

namespace {

std::optional<PlyScalar> parsePlyScalar(std::string_view t) {
  if (t == "char" || t == "int8") return PlyScalar::Int8;
  if (t == "uchar" || t == "uint8") return PlyScalar::UInt8;
  if (t == "short" || t == "int16") return PlyScalar::Int16;
  if (t == "ushort" || t == "uint16") return PlyScalar::UInt16;
  if (t == "int" || t == "int32") return PlyScalar::Int32;
  if (t == "uint" || t == "uint32") return PlyScalar::UInt32;
  if (t == "float" || t == "float32") return PlyScalar::Float32;
  if (t == "double" || t == "float64") return PlyScalar::Float64;
  return std::nullopt;
}

}  // namespace

size_t plyScalarSize(PlyScalar s) {
  switch (s) {
    case PlyScalar::Int8:
    case PlyScalar::UInt8:
      return 1;
    case PlyScalar::Int16:
    case PlyScalar::UInt16:
      return 2;
    case PlyScalar::Int32:
    case PlyScalar::UInt32:
    case PlyScalar::Float32:
      return 4;
    case PlyScalar::Float64:
      return 8;
  }
  return 4;
}

namespace {

bool plyScalarIsInteger(PlyScalar s) { return s != PlyScalar::Float32 && s != PlyScalar::Float64; }

std::vector<std::string_view> splitWords(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

Result<PlyHeader> parsePlyHeader(const fs::path& path, std::string_view text, bool wholeFile) {
  PlyHeader header;
  size_t pos = 0;
  int lineNo = 0;
  bool formatSeen = false;
  auto malformed = [&](std::string_view what) {
    return failAt(ErrorCode::MalformedFile, path,
                  fmt::format("PLY header line {}: {}", lineNo, what));
  };
  while (true) {
    const size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) {
      if (wholeFile)
        return failAt(ErrorCode::TruncatedFile, path, "PLY file ends inside its header");
      return failAt(ErrorCode::MalformedFile, path,
                    "PLY header has no end_header in its first MiB");
    }
    std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::vector<std::string_view> w = splitWords(line);
    if (lineNo == 1) {
      if (w.size() != 1 || !iequals(w[0], "ply"))
        return failAt(ErrorCode::MalformedFile, path, "does not start with the PLY magic 'ply'");
      continue;
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (w.size() < 2) return malformed("format needs an encoding");
      if (w[1] == "ascii")
        header.encoding = PlyEncoding::Ascii;
      else if (w[1] == "binary_little_endian")
        header.encoding = PlyEncoding::BinaryLittleEndian;
      else if (w[1] == "binary_big_endian")
        header.encoding = PlyEncoding::BinaryBigEndian;
      else
        return malformed(fmt::format("unknown encoding '{}'", clipToken(w[1])));
      formatSeen = true;
    } else if (w[0] == "element") {
      int64_t count = 0;
      if (w.size() != 3 || !parseInteger(w[2], count) || count < 0)
        return malformed("element needs a name and a non-negative count");
      if (count > 0x7fffffff)
        return failAt(ErrorCode::UnsupportedFormat, path,
                      fmt::format("PLY element '{}' declares {} instances; at most 2^31-1 are "
                                  "supported",
                                  clipToken(w[1]), count));
      header.elements.push_back({std::string(w[1]), static_cast<uint64_t>(count), {}});
    } else if (w[0] == "property") {
      if (header.elements.empty()) return malformed("property before any element");
      PlyProperty prop;
      if (w.size() == 5 && w[1] == "list") {
        const auto ct = parsePlyScalar(w[2]), it = parsePlyScalar(w[3]);
        if (!ct || !it || !plyScalarIsInteger(*ct))
          return malformed("list property needs an integer count type and an item type");
        prop = {std::string(w[4]), *it, true, *ct};
      } else if (w.size() == 3) {
        const auto t = parsePlyScalar(w[1]);
        if (!t) return malformed(fmt::format("unknown property type '{}'", clipToken(w[1])));
        prop = {std::string(w[2]), *t, false, PlyScalar::UInt8};
      } else {
        return malformed("property needs a type and a name");
      }
      header.elements.back().properties.push_back(std::move(prop));
    } else {
      return malformed(fmt::format("unknown keyword '{}'", clipToken(w[0])));
    }
  }
  header.bodyOffset = pos;
  if (!formatSeen) return failAt(ErrorCode::MalformedFile, path, "PLY header has no format line");
  for (const PlyElement& e : header.elements)
    if (e.properties.empty() && e.count > 0)
      return failAt(ErrorCode::MalformedFile, path,
                    fmt::format("PLY element '{}' has instances but no properties", e.name));
  const PlyElement* vertex = header.find("vertex");
  if (!vertex) return failAt(ErrorCode::MalformedFile, path, "PLY file has no 'vertex' element");
  for (const char* axis : {"x", "y", "z"}) {
    const PlyProperty* p = vertex->find(axis);
    if (!p || p->isList)
      return failAt(ErrorCode::MalformedFile, path,
                    fmt::format("PLY vertex element has no scalar property '{}'", axis));
  }
  return header;
}

bool isFaceIndexList(const PlyElement& e, const PlyProperty& p) {
  return e.name == "face" && p.isList && (p.name == "vertex_indices" || p.name == "vertex_index");
}

Status checkPlyBinary(const fs::path& path, PlyHeader& h, std::string_view body) {
  const bool swap =
      (h.encoding == PlyEncoding::BinaryBigEndian) != (std::endian::native == std::endian::big);
  size_t pos = 0;
  auto readCount = [&](PlyScalar type, int64_t& n) {
    const size_t size = plyScalarSize(type);
    if (pos + size > body.size()) return false;
    unsigned char b[4] = {0, 0, 0, 0};
    std::memcpy(b, body.data() + pos, size);
    if (swap) std::reverse(b, b + size);
    pos += size;
    switch (type) {
      case PlyScalar::Int8:
        n = static_cast<int8_t>(b[0]);
        break;
      case PlyScalar::UInt8:
        n = b[0];
        break;
      case PlyScalar::Int16: {
        int16_t v;
        std::memcpy(&v, b, 2);
        n = v;
        break;
      }
      case PlyScalar::UInt16: {
        uint16_t v;
        std::memcpy(&v, b, 2);
        n = v;
        break;
      }
      case PlyScalar::Int32: {
        int32_t v;
        std::memcpy(&v, b, 4);
        n = v;
        break;
      }
      default: {
        uint32_t v;
        std::memcpy(&v, b, 4);
        n = v;
        break;
      }
    }
    return true;
  };
  for (const PlyElement& e : h.elements) {
    const bool hasList =
        std::ranges::any_of(e.properties, [](const PlyProperty& p) { return p.isList; });
    auto truncated = [&](uint64_t instance) {
      return failAt(ErrorCode::TruncatedFile, path,
                    fmt::format("binary PLY ends inside element '{}' {} of {}", e.name,
                                instance + 1, e.count));
    };
    if (!hasList) {
      size_t stride = 0;
      for (const PlyProperty& p : e.properties) stride += plyScalarSize(p.type);
      const uint64_t need = stride * e.count;
      if (need > body.size() - pos) return truncated((body.size() - pos) / stride);
      pos += need;
      continue;
    }
    for (uint64_t i = 0; i < e.count; ++i)
      for (const PlyProperty& p : e.properties) {
        int64_t n = 1;
        if (p.isList) {
          if (!readCount(p.countType, n)) return truncated(i);
          if (n < 0)
            return failAt(
                ErrorCode::MalformedFile, path,
                fmt::format("PLY element '{}' {} has a negative list length {}", e.name, i + 1, n));
          if (isFaceIndexList(e, p))
            h.maxFaceCorners = std::max(h.maxFaceCorners, static_cast<uint64_t>(n));
        }
        const uint64_t need = static_cast<uint64_t>(n) * plyScalarSize(p.type);
        if (need > body.size() - pos) return truncated(i);
        pos += need;
      }
  }
  if (pos < body.size())
    logWarning(fmt::format("{}: {} bytes after the last PLY element are ignored", path.string(),
                           body.size() - pos));
  return {};
}

Status checkPlyAscii(const fs::path& path, PlyHeader& h, std::string_view body, int headerLines) {
  TextScanner s(body);
  for (const PlyElement& e : h.elements)
    for (uint64_t i = 0; i < e.count; ++i)
      for (const PlyProperty& p : e.properties) {
        auto bad = [&](ErrorCode code, std::string_view what) {
          return failAt(code, path,
                        fmt::format("line {}: {} (element '{}' {}, property '{}')",
                                    s.line() + headerLines, what, e.name, i + 1, p.name));
        };
        int64_t n = 1;
        if (p.isList) {
          const std::string_view tok = s.next();
          if (tok.empty())
            return failAt(
                ErrorCode::TruncatedFile, path,
                fmt::format("ASCII PLY ends inside element '{}' {} of {}", e.name, i + 1, e.count));
          if (!parseInteger(tok, n) || n < 0)
            return bad(ErrorCode::MalformedFile,
                       fmt::format("'{}' is not a list length", clipToken(tok)));
          if (isFaceIndexList(e, p))
            h.maxFaceCorners = std::max(h.maxFaceCorners, static_cast<uint64_t>(n));
        }
        for (int64_t k = 0; k < n; ++k) {
          const std::string_view tok = s.next();
          double v;
          if (tok.empty())
            return failAt(
                ErrorCode::TruncatedFile, path,
                fmt::format("ASCII PLY ends inside element '{}' {} of {}", e.name, i + 1, e.count));
          if (!parseNumber(tok, v))
            return bad(ErrorCode::MalformedFile,
                       fmt::format("'{}' is not a number", clipToken(tok)));
        }
      }
  if (!s.atEnd())
    logWarning(fmt::format("{}: data after the last PLY element is ignored", path.string()));
  return {};
}

}  // namespace

Result<PlyHeader> checkPlyBytes(const fs::path& path, std::string_view bytes) {
  constexpr size_t kMaxHeader = 1 << 20;
  auto header = parsePlyHeader(path, bytes.substr(0, kMaxHeader), bytes.size() <= kMaxHeader);
  if (!header) return header;
  const int headerLines =
      static_cast<int>(std::count(bytes.begin(), bytes.begin() + header->bodyOffset, '\n'));
  const std::string_view body = bytes.substr(header->bodyOffset);
  const Status bodyOk = header->encoding == PlyEncoding::Ascii
                            ? checkPlyAscii(path, *header, body, headerLines)
                            : checkPlyBinary(path, *header, body);
  if (!bodyOk) return std::unexpected(bodyOk.error());
  return header;
}

Result<PlyHeader> checkPly(const fs::path& path) {
  auto bytes = readWholeFile(path);
  if (!bytes) return std::unexpected(bytes.error());
  return checkPlyBytes(path, *bytes);
}

// ---- OBJ ---------------------------------------------------------------------------------------

Status checkObj(const fs::path& path) {
  auto text = readWholeFile(path);
  if (!text) return std::unexpected(text.error());
  const std::string_view all = *text;
  if (looksBinary(all.substr(0, 4096)))
    return failAt(ErrorCode::MalformedFile, path, "holds binary data; OBJ is a text format");
  int64_t vertices = 0, faces = 0, maxIndex = 0;
  int maxIndexLine = 0, lineNo = 0;
  size_t pos = 0;
  while (pos < all.size()) {
    size_t eol = all.find('\n', pos);
    if (eol == std::string_view::npos) eol = all.size();
    const std::string_view line = all.substr(pos, eol - pos);
    pos = eol + 1;
    ++lineNo;
    TextScanner s(line, /*hashComments=*/true);
    const std::string_view key = s.next();
    auto bad = [&](ErrorCode code, std::string_view what) {
      return failAt(code, path, fmt::format("line {}: {}", lineNo, what));
    };
    if (key == "v") {
      for (int k = 0; k < 3; ++k) {
        double v;
        const std::string_view tok = s.next();
        if (!parseNumber(tok, v))
          return bad(ErrorCode::MalformedFile, "vertex needs three numeric coordinates");
      }
      ++vertices;
    } else if (key == "f") {
      int corners = 0;
      for (std::string_view tok = s.next(); !tok.empty(); tok = s.next()) {
        const std::string_view first = tok.substr(0, tok.find('/'));
        int64_t index = 0;
        if (!parseInteger(first, index))
          return bad(ErrorCode::MalformedFile,
                     fmt::format("'{}' is not a vertex index", clipToken(tok)));
        if (index == 0)
          return bad(ErrorCode::IndexOutOfRange, "face index 0 (OBJ indices start at 1)");
        if (index < 0 && -index > vertices)
          return bad(ErrorCode::IndexOutOfRange,
                     fmt::format("relative face index {} reaches before the first vertex ({} "
                                 "defined so far)",
                                 index, vertices));
        if (index > maxIndex) {
          maxIndex = index;
          maxIndexLine = lineNo;
        }
        ++corners;
      }
      if (corners >= 3) ++faces;
    }
  }
  if (maxIndex > vertices)
    return failAt(ErrorCode::IndexOutOfRange, path,
                  fmt::format("line {}: face index {} is out of range (the file has {} vertices)",
                              maxIndexLine, maxIndex, vertices));
  if (faces == 0)
    return failAt(ErrorCode::EmptyFile, path,
                  fmt::format("OBJ holds {} vertices and no faces", vertices));
  return {};
}

// ---- 3MF ---------------------------------------------------------------------------------------

Status checkZipSignature(const fs::path& path) {
  auto prefix = readPrefix(path, 4);
  if (!prefix) return std::unexpected(prefix.error());
  if (prefix->size() < 4 || prefix->compare(0, 4, "PK\x03\x04") != 0)
    return failAt(ErrorCode::MalformedFile, path,
                  "is not a ZIP package (3MF files are ZIP archives)");
  return {};
}

}  // namespace exofit::io::detail
