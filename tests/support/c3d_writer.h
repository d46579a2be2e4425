// SPDX-License-Identifier: GPL-3.0-or-later
// A minimal C3D writer for the reader tests: every processor format and storage the reader
// must handle, built from known positions so the reader can be checked against them, and
// a base to corrupt byte by byte.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace exofit::test {

enum class C3dProcessor { Intel = 84, Dec = 85, Mips = 86 };

struct C3dSpec {
  C3dProcessor processor = C3dProcessor::Intel;
  bool floats = true;        // float storage (negative scale) or int16 × scale
  double scale = 0.1;        // |POINT:SCALE|
  std::string units = "mm";  // POINT:UNITS
  double rate = 100.0;       // POINT:RATE
  int firstFrame = 1;
  int declaredFrames = -1;      // −1: the number of frames given
  int analogWordsPerFrame = 0;  // zero-filled analog samples after each frame's points
  std::vector<std::string> labels;
  // frames × points × 3, NaN = invalid point (residual −1)
  std::vector<std::vector<std::array<double, 3>>> frames;
};

class C3dBytes {
 public:
  explicit C3dBytes(C3dProcessor p) : p_(p) {}
  std::string bytes;

  void u8(int v) { bytes.push_back(static_cast<char>(v & 0xFF)); }
  void i16(int v) {
    const uint16_t u = static_cast<uint16_t>(v);
    if (p_ == C3dProcessor::Mips) {
      u8(u >> 8);
      u8(u);
    } else {
      u8(u);
      u8(u >> 8);
    }
  }
  void f32(double value) {
    const float v = static_cast<float>(p_ == C3dProcessor::Dec ? value * 4.0 : value);
    const uint32_t x = std::bit_cast<uint32_t>(v);
    if (p_ == C3dProcessor::Mips) {
      u8(x >> 24), u8(x >> 16), u8(x >> 8), u8(x);
    } else if (p_ == C3dProcessor::Intel) {
      u8(x), u8(x >> 8), u8(x >> 16), u8(x >> 24);
    } else {
      if (value == 0.0) {
        u8(0), u8(0), u8(0), u8(0);
        return;
      }
      u8(x >> 16), u8(x >> 24), u8(x), u8(x >> 8);  // VAX F: high word first
    }
  }
  void pad(size_t to) { bytes.resize(to, '\0'); }

 private:
  C3dProcessor p_;
};

// The C3D file of `spec`: header block, parameter blocks (POINT and ANALOG groups), data.
inline std::string writeC3d(const C3dSpec& s) {
  const int points = static_cast<int>(s.labels.size());
  const int frames = static_cast<int>(s.frames.size());
  const int declared = s.declaredFrames < 0 ? frames : s.declaredFrames;
  const double scale = s.floats ? -s.scale : s.scale;

  // Parameter section (without its 4-byte header), to know how many blocks it needs.
  C3dBytes par(s.processor);
  auto group = [&](const std::string& name, int id) {
    par.u8(static_cast<int>(name.size()));
    par.u8(-id);
    par.bytes += name;
    par.i16(3);
    par.u8(0);
  };
  auto header = [&](const std::string& name, int id, int type, std::vector<int> dims) {
    size_t n = 1;
    for (int d : dims) n *= static_cast<size_t>(d);
    par.u8(static_cast<int>(name.size()));
    par.u8(id);
    par.bytes += name;
    par.i16(static_cast<int>(2 + 2 + dims.size() + n * static_cast<size_t>(std::abs(type)) + 1));
    par.u8(type);
    par.u8(static_cast<int>(dims.size()));
    for (int d : dims) par.u8(d);
  };
  auto int16 = [&](const std::string& name, int id, int v) {
    header(name, id, 2, {});
    par.i16(v);
    par.u8(0);
  };
  auto real = [&](const std::string& name, int id, double v) {
    header(name, id, 4, {});
    par.f32(v);
    par.u8(0);
  };
  auto text = [&](const std::string& name, int id, const std::vector<std::string>& values,
                  int width) {
    header(name, id, -1,
           values.size() == 1 ? std::vector<int>{width}
                              : std::vector<int>{width, static_cast<int>(values.size())});
    for (const std::string& v : values) par.bytes += (v + std::string(width, ' ')).substr(0, width);
    par.u8(0);
  };
  group("POINT", 1);
  group("ANALOG", 2);
  int16("USED", 1, points);
  real("SCALE", 1, scale);
  real("RATE", 1, s.rate);
  int16("FRAMES", 1, declared);
  text("UNITS", 1, {s.units}, static_cast<int>(std::max<size_t>(1, s.units.size())));
  int width = 1;
  for (const std::string& l : s.labels) width = std::max(width, static_cast<int>(l.size()));
  if (points > 0) text("LABELS", 1, s.labels, width);
  int16("USED", 2, s.analogWordsPerFrame > 0 ? 1 : 0);
  // 19 bytes for the DATA_START record itself, 1 for the terminating zero.
  const int parameterBlocks = static_cast<int>((par.bytes.size() + 4 + 19 + 1 + 511) / 512);
  int16("DATA_START", 1, 2 + parameterBlocks);

  C3dBytes out(s.processor);
  out.u8(2);
  out.u8(0x50);
  out.i16(points);
  out.i16(s.analogWordsPerFrame);
  out.i16(s.firstFrame);
  out.i16(s.firstFrame + declared - 1);
  out.i16(0);
  out.f32(scale);
  out.i16(2 + parameterBlocks);
  out.i16(s.analogWordsPerFrame > 0 ? 1 : 0);
  out.f32(s.rate);
  out.pad(512);
  out.u8(0);
  out.u8(0x50);
  out.u8(parameterBlocks);
  out.u8(static_cast<int>(s.processor));
  out.bytes += par.bytes;
  out.pad(static_cast<size_t>(512 * (1 + parameterBlocks)));
  for (const auto& frame : s.frames) {
    for (const auto& p : frame) {
      const bool valid = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
      for (int k = 0; k < 3; ++k) {
        const double v = valid ? p[static_cast<size_t>(k)] : 0.0;
        if (s.floats)
          out.f32(v);
        else
          out.i16(static_cast<int>(std::lround(v / s.scale)));
      }
      if (s.floats)
        out.f32(valid ? 0.0 : -1.0);
      else
        out.i16(valid ? 0 : -1);
    }
    for (int a = 0; a < s.analogWordsPerFrame; ++a) {
      if (s.floats)
        out.f32(0.0);
      else
        out.i16(0);
    }
  }
  return out.bytes;
}

}  // namespace exofit::test
