// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/png.h"

#include <zlib.h>

#include <vector>

namespace exofit {

namespace {

void putBigEndian(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(char((v >> shift) & 0xffu));
}

// A chunk: length, type, data, CRC-32 of type and data (PNG spec, section 5.3).
void putChunk(std::string& out, const char type[4], const std::string& data) {
  putBigEndian(out, std::uint32_t(data.size()));
  const std::size_t typeAt = out.size();
  out.append(type, 4);
  out += data;
  const auto* bytes = reinterpret_cast<const Bytef*>(out.data() + typeAt);
  putBigEndian(out, std::uint32_t(crc32(crc32(0L, Z_NULL, 0), bytes, uInt(4 + data.size()))));
}

constexpr int kLevel = 2;  // 3 % smaller than level 1 in the same time; 3 and up are slower
constexpr int kStrategy = Z_DEFAULT_STRATEGY;

}  // namespace

std::string encodePng(const std::uint8_t* pixels, int width, int height, int channels,
                      std::size_t rowBytes) {
  if (!pixels || width <= 0 || height <= 0 ||
      (channels != 1 && channels != 3 && channels != 4) ||
      rowBytes < std::size_t(width) * std::size_t(channels))
    return {};
  const std::size_t n = std::size_t(width) * std::size_t(channels);
  // Each row in PNG's channel order (red, green, blue[, alpha]), filtered by "Up" (each byte
  // less the one above it): the pictures are flat areas and lines, which that turns into runs of
  // zeros. Measured on the six pictures of a design (2026-12-25): 66 ms and 0.72 MB at level 2;
  // at level 1, 65 ms and 0.74 MB, or 171 ms and 0.74 MB choosing the best of the five filters
  // row by row; OpenCV's encoder, 49 ms and 1.49 MB.
  std::vector<std::uint8_t> previous(n, 0), row(n), filtered((n + 1) * std::size_t(height));
  const std::size_t bpp = std::size_t(channels);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* src = pixels + std::size_t(y) * rowBytes;
    if (channels == 1) {
      std::copy(src, src + n, row.begin());
    } else {
      for (std::size_t i = 0; i < n; i += bpp) {
        row[i] = src[i + 2];
        row[i + 1] = src[i + 1];
        row[i + 2] = src[i];
        if (channels == 4) row[i + 3] = src[i + 3];
      }
    }
    std::uint8_t* out = filtered.data() + std::size_t(y) * (n + 1);
    out[0] = 2;  // Up
    for (std::size_t i = 0; i < n; ++i) out[i + 1] = std::uint8_t(row[i] - previous[i]);
    previous.swap(row);
  }
  z_stream z{};
  if (deflateInit2(&z, kLevel, Z_DEFLATED, 15, 8, kStrategy) != Z_OK) return {};
  std::string packed(deflateBound(&z, uLong(filtered.size())), '\0');
  z.next_in = filtered.data();
  z.avail_in = uInt(filtered.size());
  z.next_out = reinterpret_cast<Bytef*>(packed.data());
  z.avail_out = uInt(packed.size());
  const int done = deflate(&z, Z_FINISH);
  packed.resize(z.total_out);
  deflateEnd(&z);
  if (done != Z_STREAM_END) return {};

  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string header;
  putBigEndian(header, std::uint32_t(width));
  putBigEndian(header, std::uint32_t(height));
  const char colourType = channels == 1 ? 0 : channels == 3 ? 2 : 6;
  header += {8, colourType, 0, 0, 0};  // bit depth, colour type, compression, filter, interlace
  putChunk(png, "IHDR", header);
  putChunk(png, "IDAT", packed);
  putChunk(png, "IEND", std::string());
  return png;
}

}  // namespace exofit
