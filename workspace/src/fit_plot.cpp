// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/workspace/fit_plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cctype>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "exofit/core/atomic_file.h"
#include "exofit/core/png.h"

namespace exofit::workspace {

namespace {

// Colour-blind-safe palette (Okabe–Ito), as RGB.
constexpr std::array<std::array<int, 3>, 7> kPalette{{{0, 114, 178},
                                                      {213, 94, 0},
                                                      {0, 158, 115},
                                                      {204, 121, 167},
                                                      {230, 159, 0},
                                                      {86, 180, 233},
                                                      {0, 0, 0}}};

// Plot area and value range shared by both renderers.
struct Layout {
  double left, right, top, bottom;  // plot area in pixels
  double yMin, yMax;                // P range shown
  double yStep;                     // tick step
  double px(double k) const { return left + k * (right - left); }
  double py(double p) const { return bottom - (p - yMin) / (yMax - yMin) * (bottom - top); }
};

Layout layoutFor(std::span<const FitCurve> curves, const FitPlotOptions& o) {
  double lo = 1.0, hi = 0.0;
  for (const FitCurve& c : curves) {
    lo = std::min({lo, c.p0, c.p1});
    hi = std::max({hi, c.p0, c.p1});
  }
  Layout l;
  l.yMin = std::max(0.0, std::floor((lo - 0.05) * 10.0) / 10.0);
  l.yMax = std::min(1.0, std::ceil((hi + 0.05) * 10.0) / 10.0);
  if (l.yMax - l.yMin < 0.2) l.yMax = std::min(1.0, l.yMin + 0.2);
  if (l.yMax - l.yMin < 0.2) l.yMin = l.yMax - 0.2;
  l.yStep = l.yMax - l.yMin > 0.5 ? 0.1 : 0.05;
  l.left = 0.10 * o.widthPx;
  l.right = 0.66 * o.widthPx;
  l.top = 0.12 * o.heightPx;
  l.bottom = 0.86 * o.heightPx;
  return l;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else
      out += c;
  }
  return out;
}

std::string legendText(const FitCurve& c) {
  return fmt::format("{}: P(0) = {:.3f}, P(1) = {:.3f}", c.label, c.p0, c.p1);
}

cv::Scalar bgr(size_t i) {
  const auto& c = kPalette[i % kPalette.size()];
  return cv::Scalar(c[2], c[1], c[0]);
}

std::vector<unsigned char> renderPng(std::span<const FitCurve> curves, const FitPlotOptions& o) {
  const Layout l = layoutFor(curves, o);
  cv::Mat img(o.heightPx, o.widthPx, CV_8UC3, cv::Scalar(255, 255, 255));
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double scale = o.heightPx / 1400.0;
  const int thin = std::max(1, o.heightPx / 800);
  auto text = [&](const std::string& s, cv::Point at, double size, cv::Scalar colour, bool centre) {
    int base = 0;
    const cv::Size sz = cv::getTextSize(s, font, size, thin * 2, &base);
    if (centre) at.x -= sz.width / 2;
    cv::putText(img, s, at, font, size, colour, thin * 2, cv::LINE_AA);
  };
  const cv::Scalar grey(200, 200, 200), black(0, 0, 0);
  for (double p = l.yMin; p <= l.yMax + 1e-9; p += l.yStep) {
    const int y = static_cast<int>(std::lround(l.py(p)));
    cv::line(img, {static_cast<int>(l.left), y}, {static_cast<int>(l.right), y}, grey, thin);
    text(fmt::format("{:.2f}", p),
         {static_cast<int>(l.left) - static_cast<int>(80 * scale * 2), y + 8}, scale * 1.3, black,
         false);
  }
  for (int i = 0; i <= 10; ++i) {
    const double k = i / 10.0;
    const int x = static_cast<int>(std::lround(l.px(k)));
    cv::line(img, {x, static_cast<int>(l.top)}, {x, static_cast<int>(l.bottom)}, grey, thin);
    text(fmt::format("{:.1f}", k),
         {x, static_cast<int>(l.bottom) + static_cast<int>(40 * scale * 2)}, scale * 1.3, black,
         true);
  }
  cv::rectangle(img, {static_cast<int>(l.left), static_cast<int>(l.top)},
                {static_cast<int>(l.right), static_cast<int>(l.bottom)}, black, thin * 2);
  for (size_t i = 0; i < curves.size(); ++i)
    cv::line(img, {static_cast<int>(l.px(0)), static_cast<int>(l.py(curves[i].p0))},
             {static_cast<int>(l.px(1)), static_cast<int>(l.py(curves[i].p1))}, bgr(i), thin * 4,
             cv::LINE_AA);
  text(o.title, {o.widthPx / 2, static_cast<int>(0.07 * o.heightPx)}, scale * 2.0, black, true);
  text("k (0: share of the user's workspace covered, 1: share of the device's usable)",
       {static_cast<int>((l.left + l.right) / 2), static_cast<int>(0.95 * o.heightPx)}, scale * 1.1,
       black, true);
  text("P(k)", {static_cast<int>(0.02 * o.widthPx), static_cast<int>(l.top) - 20}, scale * 1.5,
       black, false);
  for (size_t i = 0; i < curves.size(); ++i) {
    const int y = static_cast<int>(l.top + 40 + 60 * scale * 2 * static_cast<double>(i));
    const int x = static_cast<int>(l.right + 0.02 * o.widthPx);
    cv::line(img, {x, y - 8}, {x + 40, y - 8}, bgr(i), thin * 4, cv::LINE_AA);
    text(curves[i].label, {x + 50, y}, scale * 1.2, black, false);
    text(fmt::format("P(0) = {:.3f}, P(1) = {:.3f}", curves[i].p0, curves[i].p1),
         {x + 50, y + static_cast<int>(28 * scale * 2)}, scale * 1.0, black, false);
  }
  const std::string png = encodePng(img.ptr(), img.cols, img.rows, img.channels(), img.step);
  return std::vector<unsigned char>(png.begin(), png.end());
}

}  // namespace

std::string fitPlotSvg(std::span<const FitCurve> curves, const FitPlotOptions& o) {
  assert(!curves.empty());
  const Layout l = layoutFor(curves, o);
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} "
      "{1}\" font-family=\"Helvetica, Arial, sans-serif\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      o.widthPx, o.heightPx);
  const double fs = o.heightPx / 40.0;
  s +=
      fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n",
                  o.widthPx / 2, 0.07 * o.heightPx, fs * 1.3, escape(o.title));
  for (double p = l.yMin; p <= l.yMax + 1e-9; p += l.yStep) {
    s += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#ccc\"/>\n"
        "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"{:.1f}\" text-anchor=\"end\">{:.2f}</text>\n",
        l.left, l.py(p), l.right, l.py(p), l.left - 10, l.py(p) + fs / 3, fs, p);
  }
  for (int i = 0; i <= 10; ++i) {
    const double k = i / 10.0;
    s += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#ccc\"/>\n"
        "<text x=\"{0:.1f}\" y=\"{3:.1f}\" font-size=\"{4:.1f}\" "
        "text-anchor=\"middle\">{5:.1f}</text>\n",
        l.px(k), l.top, l.bottom, l.bottom + fs * 1.4, fs, k);
  }
  s += fmt::format(
      "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" "
      "stroke=\"black\" stroke-width=\"2\"/>\n",
      l.left, l.top, l.right - l.left, l.bottom - l.top);
  s += fmt::format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"{:.1f}\" text-anchor=\"middle\">k (0: share of "
      "the user's workspace covered; 1: share of the device's workspace usable)</text>\n",
      (l.left + l.right) / 2, 0.95 * o.heightPx, fs * 0.9);
  s += fmt::format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"{:.1f}\" text-anchor=\"middle\" "
      "transform=\"rotate(-90 {:.1f} {:.1f})\">P(k)</text>\n",
      0.035 * o.widthPx, (l.top + l.bottom) / 2, fs * 1.1, 0.035 * o.widthPx,
      (l.top + l.bottom) / 2);
  for (size_t i = 0; i < curves.size(); ++i) {
    const auto& c = kPalette[i % kPalette.size()];
    const std::string colour = fmt::format("rgb({},{},{})", c[0], c[1], c[2]);
    s += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" "
        "stroke-width=\"4\"><title>{}</title></line>\n",
        l.px(0), l.py(curves[i].p0), l.px(1), l.py(curves[i].p1), colour,
        escape(legendText(curves[i])));
    const double y = l.top + 20 + i * fs * 3.2, x = l.right + 0.02 * o.widthPx;
    s += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" "
        "stroke-width=\"4\"/>\n"
        "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"{:.1f}\">{}</text>\n"
        "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"{:.1f}\">P(0) = {:.3f}, P(1) = "
        "{:.3f}</text>\n",
        x, y, x + 40, y, colour, x + 50, y + fs / 3, fs, escape(curves[i].label), x + 50,
        y + fs * 1.4, fs * 0.85, curves[i].p0, curves[i].p1);
  }
  s += "</svg>\n";
  return s;
}

Status writeFitPlot(const std::filesystem::path& path, std::span<const FitCurve> curves,
                    const FitPlotOptions& options) {
  if (curves.empty()) return fail(ErrorCode::InvalidArgument, "a P(k) plot needs a device");
  for (const FitCurve& c : curves)
    if (!(c.p0 >= 0.0 && c.p0 <= 1.0 && c.p1 >= 0.0 && c.p1 <= 1.0))
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("P values of '{}' are outside [0, 1]", c.label));
  std::string ext = path.extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".svg") return writeFileAtomically(path, fitPlotSvg(curves, options));
  if (ext == ".png") {
    const std::vector<unsigned char> png = renderPng(curves, options);
    return writeFileAtomically(
        path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  }
  return fail(ErrorCode::UnsupportedFormat,
              fmt::format("{}: a plot is written as .svg or .png", path.string()));
}

}  // namespace exofit::workspace
