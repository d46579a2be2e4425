// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/png.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <vector>

namespace exofit {
namespace {

// A picture with flat areas, gradients and noise, so that every filter gets chosen somewhere.
cv::Mat picture(int rows, int cols, int type, unsigned seed) {
  cv::Mat m(rows, cols, type);
  std::mt19937 rng(seed);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      for (int k = 0; k < m.channels(); ++k) {
        const int v = r < rows / 3 ? 200 : r < 2 * rows / 3 ? (r + 3 * c + 40 * k) % 256 : int(rng() % 256);
        m.ptr<std::uint8_t>(r)[c * m.channels() + k] = std::uint8_t(v);
      }
  return m;
}

// OpenCV's decoder (libpng) reads back every pixel, channels in OpenCV's order.
TEST(Png, DecodesBackToTheSamePixelsInEveryChannelLayout) {
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4}) {
    const cv::Mat m = picture(61, 97, type, 7u + unsigned(type));
    const std::string png = encodePng(m.ptr(), m.cols, m.rows, m.channels(), m.step);
    ASSERT_FALSE(png.empty());
    const std::vector<std::uint8_t> bytes(png.begin(), png.end());
    const cv::Mat back = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(back.type(), type) << "channels " << m.channels();
    EXPECT_EQ(cv::norm(back, m, cv::NORM_INF), 0.0) << "channels " << m.channels();
  }
}

// Rows further apart than the width (a view into a larger picture) are read row by row.
TEST(Png, ReadsRowsThatStartFurtherApartThanTheWidth) {
  const cv::Mat whole = picture(40, 80, CV_8UC3, 3u);
  const cv::Mat view = whole(cv::Rect(5, 7, 33, 21));
  ASSERT_FALSE(view.isContinuous());
  const std::string png = encodePng(view.ptr(), view.cols, view.rows, 3, view.step);
  const cv::Mat back =
      cv::imdecode(std::vector<std::uint8_t>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.size(), view.size());
  EXPECT_EQ(cv::norm(back, view, cv::NORM_INF), 0.0);
}

TEST(Png, RefusesWhatItCannotWrite) {
  const std::vector<std::uint8_t> pixels(64, 0);
  EXPECT_TRUE(encodePng(nullptr, 4, 4, 3, 12).empty());
  EXPECT_TRUE(encodePng(pixels.data(), 4, 4, 2, 8).empty()) << "two channels";
  EXPECT_TRUE(encodePng(pixels.data(), 0, 4, 1, 4).empty());
  EXPECT_TRUE(encodePng(pixels.data(), 4, -1, 1, 4).empty());
  EXPECT_TRUE(encodePng(pixels.data(), 4, 4, 3, 11).empty()) << "rows shorter than the width";
  EXPECT_FALSE(encodePng(pixels.data(), 4, 4, 4, 16).empty());
}

}  // namespace
}  // namespace exofit
