// SPDX-License-Identifier: GPL-3.0-or-later
// PNG files of 8-bit pictures (the landmark pictures, the P(k) plot), written with zlib. OpenCV's
// own encoder lives in its imgcodecs library, which on Debian 12 brings GDAL and some 120
// further shared libraries into every process that links it: 0.15 s of start-up each time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace exofit {

// The bytes of a PNG file (8 bits per channel, not interlaced) of a `width` × `height` picture
// whose rows start `rowBytes` apart at `pixels`, with 1 channel (grey), 3 (blue, green, red, as
// OpenCV holds them) or 4 (blue, green, red, alpha). Empty for another channel count, a size
// that is not positive or rows shorter than the width.
std::string encodePng(const std::uint8_t* pixels, int width, int height, int channels,
                      std::size_t rowBytes);

}  // namespace exofit
