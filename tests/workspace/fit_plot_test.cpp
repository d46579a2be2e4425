// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/workspace/fit_plot.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace exofit::workspace {
namespace {

namespace fs = std::filesystem;

const std::vector<FitCurve> kCurves{{"no clavicle", 0.70, 0.61},
                                    {"coronal clavicle", 0.82, 0.55},
                                    {"transverse <clavicle>", 0.82, 0.57}};

std::string contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(FitPlot, SvgHasEveryLineLabelAndValue) {
  const std::string svg = fitPlotSvg(kCurves);
  EXPECT_TRUE(svg.starts_with("<svg"));
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("no clavicle"), std::string::npos);
  EXPECT_NE(svg.find("transverse &lt;clavicle&gt;"), std::string::npos);  // escaped
  EXPECT_NE(svg.find("P(0) = 0.820, P(1) = 0.550"), std::string::npos);
  EXPECT_NE(svg.find("P(k)"), std::string::npos);
}

TEST(FitPlot, WritesPngAndSvgAndRefusesOtherFormats) {
  const fs::path dir = fs::temp_directory_path() / "exofit_fit_plot_test";
  fs::create_directories(dir);
  ASSERT_TRUE(writeFitPlot(dir / "p.svg", kCurves));
  EXPECT_EQ(contents(dir / "p.svg"), fitPlotSvg(kCurves));
  ASSERT_TRUE(writeFitPlot(dir / "p.png", kCurves, {.widthPx = 900, .heightPx = 600}));
  const std::string png = contents(dir / "p.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  auto be32 = [&](size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) |
           (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  EXPECT_EQ(be32(16), 900);  // IHDR width
  EXPECT_EQ(be32(20), 600);  // IHDR height
  EXPECT_EQ(writeFitPlot(dir / "p.jpg", kCurves).error().code, ErrorCode::UnsupportedFormat);
  EXPECT_EQ(writeFitPlot(dir / "q.svg", {}).error().code, ErrorCode::InvalidArgument);
  const std::vector<FitCurve> bad{{"x", 1.2, 0.5}};
  EXPECT_EQ(writeFitPlot(dir / "q.svg", bad).error().code, ErrorCode::InvalidArgument);
  EXPECT_FALSE(fs::exists(dir / "q.svg"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace exofit::workspace
