// SPDX-License-Identifier: GPL-3.0-or-later
// C3D layout (C3D.ORG, "The C3D File Format User Guide", 2008): 512-byte blocks; block 1 is the
// header, the parameter section starts at the block named by byte 1, the 3D/analog data at
// the block named by header word 9 (or POINT:DATA_START). Byte 4 of the parameter section
// names the processor, which fixes the byte order and float format of every number.
#include "exofit/io/mocap_c3d.h"

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "file_access.h"

namespace exofit::io {

namespace {

constexpr size_t kBlock = 512;
constexpr unsigned char kKey = 0x50;

enum class Processor { Intel = 84, Dec = 85, Mips = 86 };

// Numbers in the file's processor format.
class Words {
 public:
  Words(std::string_view bytes, Processor p) : bytes_(bytes), processor_(p) {}

  bool has(size_t offset, size_t n) const {
    return offset <= bytes_.size() && n <= bytes_.size() - offset;
  }
  uint8_t u8(size_t o) const { return static_cast<uint8_t>(bytes_[o]); }
  int8_t i8(size_t o) const { return static_cast<int8_t>(bytes_[o]); }
  uint16_t u16(size_t o) const {
    const uint16_t a = u8(o), b = u8(o + 1);
    return processor_ == Processor::Mips ? static_cast<uint16_t>(a << 8 | b)
                                         : static_cast<uint16_t>(b << 8 | a);
  }
  int16_t i16(size_t o) const { return static_cast<int16_t>(u16(o)); }
  float f32(size_t o) const {
    uint8_t b[4] = {u8(o), u8(o + 1), u8(o + 2), u8(o + 3)};
    uint32_t bits = 0;
    if (processor_ == Processor::Mips) {
      bits = uint32_t(b[0]) << 24 | uint32_t(b[1]) << 16 | uint32_t(b[2]) << 8 | b[3];
      return std::bit_cast<float>(bits);
    }
    if (processor_ == Processor::Intel) {
      bits = uint32_t(b[3]) << 24 | uint32_t(b[2]) << 16 | uint32_t(b[1]) << 8 | b[0];
      return std::bit_cast<float>(bits);
    }
    // DEC (VAX F_floating): 16-bit words in PDP-11 order, the word holding sign and exponent
    // first, exponent bias 128 with the hidden bit at 0.5. Swapping the two words gives the
    // IEEE bit layout of 4× the value. An exponent of 0 is zero (or reserved, read as zero).
    bits = uint32_t(b[1]) << 24 | uint32_t(b[0]) << 16 | uint32_t(b[3]) << 8 | b[2];
    if ((bits & 0x7F800000u) == 0) return 0.0f;
    return std::bit_cast<float>(bits) / 4.0f;
  }

 private:
  std::string_view bytes_;
  Processor processor_;
};

// One parameter record: type −1 char, 1 byte, 2 int16, 4 float; dimensions; data offset.
struct Parameter {
  int type = 0;
  std::vector<int> dims;
  size_t dataOffset = 0;
  size_t count() const {
    size_t n = 1;
    for (int d : dims) n *= static_cast<size_t>(d);
    return n;
  }
};

using Parameters = std::map<std::string, Parameter>;  // "GROUP:NAME", upper case

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string trimmed(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\0' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\0' || s[e - 1] == '\t')) --e;
  return std::string(s.substr(b, e - b));
}

std::string_view processorName(Processor p) {
  switch (p) {
    case Processor::Intel:
      return "intel";
    case Processor::Dec:
      return "dec";
    case Processor::Mips:
      return "mips";
  }
  return "unknown";
}

// The parameter section: groups and parameters, records chained by signed 16-bit offsets.
Result<Parameters> readParameters(const Words& w, std::string_view bytes, size_t start,
                                  std::string_view source) {
  Parameters params;
  std::map<int, std::string> groups;
  std::vector<std::pair<int, std::pair<std::string, Parameter>>> pending;
  size_t at = start + 4;
  auto truncated = [&](std::string_view what) {
    return fail(
        ErrorCode::TruncatedFile,
        fmt::format("{}: the C3D parameter section ends inside {} at byte {}", source, what, at));
  };
  for (int records = 0;; ++records) {
    if (records > 100000)
      return fail(ErrorCode::MalformedFile,
                  fmt::format("{}: the C3D parameter section does not terminate", source));
    if (!w.has(at, 2)) return truncated("a record header");
    const int nameLength = std::abs(static_cast<int>(w.i8(at)));
    const int id = w.i8(at + 1);
    if (nameLength == 0) break;
    if (!w.has(at + 2, static_cast<size_t>(nameLength) + 2)) return truncated("a record name");
    const std::string name = upper(std::string(bytes.substr(at + 2, nameLength)));
    const size_t offsetField = at + 2 + static_cast<size_t>(nameLength);
    const int next = w.i16(offsetField);
    if (id < 0) {
      groups[-id] = trimmed(name);
    } else if (id > 0) {
      size_t p = offsetField + 2;
      if (!w.has(p, 2)) return truncated("a parameter header");
      Parameter param;
      param.type = w.i8(p);
      const int dimCount = w.u8(p + 1);
      if (param.type != -1 && param.type != 1 && param.type != 2 && param.type != 4)
        return fail(ErrorCode::MalformedFile,
                    fmt::format("{}: C3D parameter {} has data type {} (expected -1, 1, 2 or 4)",
                                source, trimmed(name), param.type));
      p += 2;
      if (!w.has(p, static_cast<size_t>(dimCount))) return truncated("parameter dimensions");
      for (int d = 0; d < dimCount; ++d) param.dims.push_back(w.u8(p + static_cast<size_t>(d)));
      p += static_cast<size_t>(dimCount);
      param.dataOffset = p;
      const size_t dataBytes = param.count() * static_cast<size_t>(std::abs(param.type));
      if (!w.has(p, dataBytes)) return truncated(fmt::format("the data of parameter {}", name));
      pending.push_back({id, {trimmed(name), param}});
    }
    if (next == 0) break;
    const long following = static_cast<long>(offsetField) + next;
    if (following <= static_cast<long>(at))
      return fail(ErrorCode::MalformedFile,
                  fmt::format("{}: C3D parameter record at byte {} points backwards ({})", source,
                              at, next));
    at = static_cast<size_t>(following);
  }
  for (auto& [id, entry] : pending) {
    const auto group = groups.find(id);
    const std::string groupName =
        group == groups.end() ? fmt::format("GROUP{}", id) : group->second;
    params[groupName + ":" + entry.first] = entry.second;
  }
  return params;
}

const Parameter* find(const Parameters& params, const std::string& key) {
  const auto it = params.find(key);
  return it == params.end() ? nullptr : &it->second;
}

std::optional<double> number(const Words& w, const Parameters& params, const std::string& key,
                             size_t index = 0) {
  const Parameter* p = find(params, key);
  if (!p || index >= p->count()) return std::nullopt;
  const size_t o = p->dataOffset + index * static_cast<size_t>(std::abs(p->type));
  switch (p->type) {
    case 1:
      return w.u8(o);
    case 2:
      return w.i16(o);
    case 4:
      return w.f32(o);
    default:
      return std::nullopt;
  }
}

// Strings of a char parameter of dims [length, count] (or [length] for one string).
std::vector<std::string> strings(std::string_view bytes, const Parameter& p) {
  std::vector<std::string> out;
  if (p.type != -1 || p.dims.empty()) return out;
  const size_t length = static_cast<size_t>(p.dims[0]);
  size_t count = 1;
  for (size_t d = 1; d < p.dims.size(); ++d) count *= static_cast<size_t>(p.dims[d]);
  if (length == 0) return out;
  for (size_t i = 0; i < count; ++i)
    out.push_back(trimmed(bytes.substr(p.dataOffset + i * length, length)));
  return out;
}

Result<LengthUnit> pointUnit(std::string_view bytes, const Parameters& params,
                             const MocapReadOptions& options, std::vector<std::string>& warnings,
                             std::string_view source) {
  if (options.units) return *options.units;
  const Parameter* p = find(params, "POINT:UNITS");
  const std::vector<std::string> units = p ? strings(bytes, *p) : std::vector<std::string>{};
  if (units.empty() || units.front().empty()) {
    warnings.push_back("POINT:UNITS is absent; millimetres assumed");
    return LengthUnit::Millimetre;
  }
  if (const std::optional<LengthUnit> unit = parseUnit(units.front())) return *unit;
  return fail(ErrorCode::UnitsUndetermined,
              fmt::format("{}: POINT:UNITS is '{}', not a length unit (mm, cm, dm, m); give the "
                          "unit explicitly",
                          source, units.front()));
}

// Frame numbers: 16-bit header words, or the two-word TRIAL fields that files with more than
// 65535 frames need.
std::pair<long, long> frameRange(const Words& w, const Parameters& params) {
  long first = w.u16(6), last = w.u16(8);
  const Parameter* start = find(params, "TRIAL:ACTUAL_START_FIELD");
  const Parameter* end = find(params, "TRIAL:ACTUAL_END_FIELD");
  if (start && end && start->type == 2 && end->type == 2 && start->count() >= 2 &&
      end->count() >= 2) {
    auto field = [&](const Parameter& p) {
      return static_cast<long>(w.u16(p.dataOffset)) | static_cast<long>(w.u16(p.dataOffset + 2))
                                                          << 16;
    };
    const long trialFirst = field(*start), trialLast = field(*end);
    if (last == 65535 && trialLast > last) {
      first = trialFirst;
      last = trialLast;
    }
  }
  return {first, last};
}

}  // namespace

Result<LoadedMocap> parseC3d(std::string_view bytes, std::string_view source,
                             const MocapReadOptions& options) {
  if (bytes.size() < kBlock)
    return fail(
        ErrorCode::TruncatedFile,
        fmt::format("{}: {} bytes, shorter than the 512-byte C3D header", source, bytes.size()));
  const uint8_t parameterBlock = static_cast<uint8_t>(bytes[0]);
  if (static_cast<uint8_t>(bytes[1]) != kKey)
    return fail(ErrorCode::UnsupportedFormat,
                fmt::format("{}: not a C3D file (byte 2 is 0x{:02x}, a C3D file has 0x50)", source,
                            static_cast<uint8_t>(bytes[1])));
  if (parameterBlock == 0)
    return fail(ErrorCode::MalformedFile,
                fmt::format("{}: the C3D header names parameter block 0", source));
  const size_t parameterStart = (parameterBlock - 1u) * kBlock;
  if (parameterStart + 4 > bytes.size())
    return fail(ErrorCode::TruncatedFile,
                fmt::format("{}: the C3D parameter section (block {}) is past the end of the file",
                            source, parameterBlock));
  const int processorCode = static_cast<uint8_t>(bytes[parameterStart + 3]);
  if (processorCode < 84 || processorCode > 86)
    return fail(ErrorCode::MalformedFile,
                fmt::format("{}: unknown C3D processor type {} (84 Intel, 85 DEC, 86 MIPS)", source,
                            processorCode));
  const Processor processor = static_cast<Processor>(processorCode);
  const Words w(bytes, processor);

  Result<Parameters> params = readParameters(w, bytes, parameterStart, source);
  if (!params) return std::unexpected(params.error());

  LoadedMocap out;
  MocapFileInfo& info = out.info;
  info.format = MocapFormat::C3d;
  const int points = w.u16(2);
  const int analogWords = w.u16(4);
  info.analogChannelsPerFrame = analogWords;
  const double scale = number(w, *params, "POINT:SCALE").value_or(w.f32(12));
  if (!std::isfinite(scale) || scale == 0.0)
    return fail(
        ErrorCode::MalformedFile,
        fmt::format("{}: C3D point scale is {} (must be finite and non-zero)", source, scale));
  const bool floats = scale < 0.0;
  info.pointScale = scale;
  info.encoding = fmt::format("{}-{}", processorName(processor), floats ? "float" : "integer");
  if (points == 0)
    return fail(ErrorCode::MissingData, fmt::format("{}: the C3D file holds no 3D points", source));

  Result<LengthUnit> unit = pointUnit(bytes, *params, options, info.warnings, source);
  if (!unit) return std::unexpected(unit.error());
  info.unit = *unit;
  const double toMm = millimetresPer(*unit);

  long dataBlock = w.u16(16);
  if (dataBlock < 1)
    dataBlock = static_cast<long>(number(w, *params, "POINT:DATA_START").value_or(0));
  if (dataBlock < 1 || static_cast<size_t>(dataBlock) <= parameterBlock)
    return fail(ErrorCode::MalformedFile,
                fmt::format("{}: the C3D data start block is {} (must follow the parameters at "
                            "block {})",
                            source, dataBlock, parameterBlock));
  const size_t dataStart = static_cast<size_t>(dataBlock - 1) * kBlock;

  const auto [first, last] = frameRange(w, *params);
  const long declared = last >= first ? last - first + 1 : 0;
  info.declaredFrames = declared;
  const size_t word = floats ? 4 : 2;
  const size_t frameBytes = (4 * static_cast<size_t>(points) + analogWords) * word;
  const size_t available = dataStart <= bytes.size() ? (bytes.size() - dataStart) / frameBytes : 0;
  long frames = declared;
  if (declared == 0)
    return fail(ErrorCode::MissingData,
                fmt::format("{}: the C3D header declares no frames (first {}, last {})", source,
                            first, last));
  if (available < static_cast<size_t>(declared)) {
    const std::string what = fmt::format(
        "{}: the C3D header declares {} frames but the file holds {} complete frames ({} bytes "
        "of data, {} per frame)",
        source, declared, available, dataStart <= bytes.size() ? bytes.size() - dataStart : 0,
        frameBytes);
    if (options.truncated == TruncatedData::Fail || available == 0)
      return fail(ErrorCode::TruncatedFile,
                  what + (available == 0 ? "" : "; allow truncated files to keep those frames"));
    info.warnings.push_back(what + "; kept the complete frames");
    frames = static_cast<long>(available);
  }

  // Labels: POINT:LABELS, then LABELS2, LABELS3, … for files with more than 255 points.
  std::vector<std::string> labels;
  for (int k = 1; static_cast<int>(labels.size()) < points; ++k) {
    const Parameter* p =
        find(*params, k == 1 ? std::string("POINT:LABELS") : fmt::format("POINT:LABELS{}", k));
    if (!p) break;
    if (p->type != -1)
      return fail(ErrorCode::MalformedFile,
                  fmt::format("{}: POINT:LABELS is not a character parameter", source));
    for (std::string& s : strings(bytes, *p)) labels.push_back(std::move(s));
  }
  if (static_cast<int>(labels.size()) < points) {
    info.warnings.push_back(fmt::format("{} of {} points have no label; named POINT_<n>",
                                        points - static_cast<int>(labels.size()), points));
    for (int i = static_cast<int>(labels.size()); i < points; ++i)
      labels.push_back(fmt::format("POINT_{}", i + 1));
  }
  labels.resize(static_cast<size_t>(points));
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i].empty()) labels[i] = fmt::format("POINT_{}", i + 1);

  MarkerTrajectories& t = out.trajectories;
  t.labels = std::move(labels);
  t.firstFrame = first;
  t.frameRateHz = number(w, *params, "POINT:RATE").value_or(w.f32(20));
  if (!std::isfinite(t.frameRateHz) || t.frameRateHz < 0.0) t.frameRateHz = 0.0;
  t.positionsMm.resize(frames, 3 * points);
  out.residualsMm.resize(frames, points);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double residualScale = std::abs(scale) * toMm;
  for (long f = 0; f < frames; ++f) {
    const size_t base = dataStart + static_cast<size_t>(f) * frameBytes;
    for (int m = 0; m < points; ++m) {
      const size_t o = base + static_cast<size_t>(m) * 4 * word;
      double x, y, z;
      int residualWord;
      if (floats) {
        x = w.f32(o);
        y = w.f32(o + 4);
        z = w.f32(o + 8);
        const float r = w.f32(o + 12);
        residualWord = std::isfinite(r) ? static_cast<int>(r) : -1;
      } else {
        x = w.i16(o) * scale;
        y = w.i16(o + 2) * scale;
        z = w.i16(o + 4) * scale;
        residualWord = w.i16(o + 6);
      }
      const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
      if (!finite) ++info.nonFiniteSamples;
      if (residualWord < 0 || !finite) {
        ++info.missingSamples;
        t.positionsMm.row(f).segment<3>(3 * m).setConstant(nan);
        out.residualsMm(f, m) = nan;
        continue;
      }
      t.positionsMm.row(f).segment<3>(3 * m) << x * toMm, y * toMm, z * toMm;
      out.residualsMm(f, m) = (residualWord & 0xFF) * residualScale;
    }
  }
  info.storedFrames = frames;
  return out;
}

Result<LoadedMocap> readC3d(const std::filesystem::path& path, const MocapReadOptions& options) {
  Result<std::string> bytes = detail::readWholeFile(path);
  if (!bytes) return std::unexpected(bytes.error());
  return parseC3d(*bytes, path.string(), options);
}

}  // namespace exofit::io
