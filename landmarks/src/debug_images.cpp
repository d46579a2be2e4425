// SPDX-License-Identifier: GPL-3.0-or-later
// The debug pictures (OpenCV drawing and PNG encoding; this and image_analysis.cpp are the only
// translation units that include OpenCV).
#include "exofit/landmarks/debug_images.h"

#include <fmt/format.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "exofit/core/atomic_file.h"
#include "exofit/core/png.h"
#include "mesh_queries.h"

namespace exofit::landmarks {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

const cv::Scalar kRed(40, 40, 220), kGreen(60, 170, 40), kBlue(200, 90, 30), kOrange(0, 140, 255),
    kMagenta(200, 50, 200), kBlack(0, 0, 0), kCyan(200, 200, 0);

// Maps mm coordinates of an Image2 view to pixels of a picture drawn `scale` times larger.
struct Canvas {
  cv::Mat image;
  double uMin = 0.0, vMax = 0.0, mmPerPixel = 1.0;

  cv::Point at(const Vector2d& uv) const {
    return {static_cast<int>(std::lround((uv.x() - uMin) / mmPerPixel)),
            static_cast<int>(std::lround((vMax - uv.y()) / mmPerPixel))};
  }
  void line(const Vector2d& a, const Vector2d& b, const cv::Scalar& c, int t = 2) {
    cv::line(image, at(a), at(b), c, t, cv::LINE_AA);
  }
  void point(const Vector2d& p, const cv::Scalar& c, const std::string& label) {
    cv::circle(image, at(p), 6, c, cv::FILLED, cv::LINE_AA);
    cv::circle(image, at(p), 6, kBlack, 1, cv::LINE_AA);
    cv::putText(image, label, at(p) + cv::Point(9, -7), cv::FONT_HERSHEY_SIMPLEX, 0.6, kBlack, 3,
                cv::LINE_AA);
    cv::putText(image, label, at(p) + cv::Point(9, -7), cv::FONT_HERSHEY_SIMPLEX, 0.6, c, 1,
                cv::LINE_AA);
  }
  void title(const std::string& text, int row = 0) {
    cv::putText(image, text, cv::Point(10, 24 + 22 * row), cv::FONT_HERSHEY_SIMPLEX, 0.6, kBlack, 1,
                cv::LINE_AA);
  }
};

// A picture of a view raster, at least ~800 pixels wide.
Canvas canvasOf(const Image2& img, const std::function<cv::Vec3b(float)>& colour) {
  const int scale = std::max(1, static_cast<int>(std::ceil(800.0 / std::max(img.width, 1))));
  cv::Mat m(img.height, img.width, CV_8UC3);
  for (int r = 0; r < img.height; ++r)
    for (int c = 0; c < img.width; ++c)
      m.at<cv::Vec3b>(r, c) = colour(img.values[static_cast<std::size_t>(r) * img.width + c]);
  Canvas cv;
  cv::resize(m, cv.image, cv::Size(img.width * scale, img.height * scale), 0, 0, cv::INTER_NEAREST);
  cv.uMin = img.uMinMm;
  cv.vMax = img.vMaxMm;
  cv.mmPerPixel = img.pixelMm / scale;
  return cv;
}

Result<DebugPicture> encode(std::string name, const cv::Mat& image) {
  DebugPicture picture{std::move(name), image.cols, image.rows, {}};
  const std::string png = image.depth() == CV_8U ? encodePng(image.ptr(), image.cols, image.rows,
                                                             image.channels(), image.step)
                                                 : std::string();
  if (png.empty())
    return fail(ErrorCode::OutputWriteFailed, picture.name + ": PNG encoding failed");
  picture.png.assign(png.begin(), png.end());
  return picture;
}

Vector2d xz(const Vector3d& p) { return {p.x(), p.z()}; }

cv::Mat coronalPicture(const LandmarkDiagnostics& d, const std::optional<LandmarkResult>& result) {
  const CoronalDiagnostics& c = d.coronal;
  Canvas cv = canvasOf(c.silhouette, [](float v) {
    return v > 0.5f ? cv::Vec3b(215, 215, 215) : cv::Vec3b(255, 255, 255);
  });
  for (std::size_t i = 0; i + 1 < c.contour.size(); ++i)
    cv.line(c.contour[i], c.contour[i + 1], kBlue, 1);
  const double far = 150.0;
  cv.line(c.p2 - Vector2d(far, 0), c.p2 + Vector2d(far, 0), kGreen, 1);  // L1
  cv.line(c.p2, c.p2 + Vector2d(0, far), kGreen, 1);                     // L2
  cv.line(c.p2, c.p3, kOrange, 2);                                       // L3
  cv.point(c.p2, kRed, "P2");
  cv.point(c.p3, kRed, "P3");
  cv.point(c.p4, kMagenta, "P4");
  if (result && result->landmarks.contains(LandmarkId::P4Prime))
    cv.point(xz(d.workFromScan * result->landmarks.at(LandmarkId::P4Prime).positionMm), kOrange,
             "P4'");
  cv.title(
      "Coronal projection (front; scanned arm to the right): L1 horizontal, L2 vertical, L3 at 45 "
      "deg");
  cv.title(
      fmt::format("P4 reading: {}", result ? std::string(p4ReadingName(result->options.p4)) : "?"),
      1);
  return cv.image;
}

cv::Mat sternumPicture(const LandmarkDiagnostics& d) {
  const SternumDiagnostics& s = d.sternum;
  // Colour range: the 95th percentile of |relief|, so a few steep edges do not flatten the rest.
  std::vector<float> mags;
  for (float v : s.relief.values)
    if (std::isfinite(v)) mags.push_back(std::abs(v));
  float span = 1.0f;
  if (!mags.empty()) {
    std::nth_element(mags.begin(), mags.begin() + static_cast<long>(mags.size() * 95 / 100),
                     mags.end());
    span = std::max(mags[mags.size() * 95 / 100], 0.5f);
  }
  cv::Mat lut(1, 256, CV_8UC3);
  {
    cv::Mat grey(1, 256, CV_8U);
    for (int i = 0; i < 256; ++i) grey.at<unsigned char>(0, i) = static_cast<unsigned char>(i);
    cv::applyColorMap(grey, lut, cv::COLORMAP_JET);
  }
  Canvas cv = canvasOf(s.relief, [&](float v) {
    if (!std::isfinite(v)) return cv::Vec3b(255, 255, 255);
    const int i = std::clamp(static_cast<int>(127.5 + 127.5 * v / span), 0, 255);
    return lut.at<cv::Vec3b>(0, i);
  });
  cv.line({0.0, s.notchHeightMm - 90}, {0.0, s.notchHeightMm + 25}, kBlack, 1);
  cv.line({-70.0, s.notchHeightMm}, {70.0, s.notchHeightMm}, kBlack, 1);
  cv.point(s.bulgeOther, kCyan, "other SC");
  cv.point(s.bulgeScanned, kMagenta, "P1");
  cv.title(
      fmt::format("Sternum region R1, surface relief (blue -{0:.1f} mm, red +{0:.1f} mm); "
                  "lines: midline, jugular notch",
                  span));
  return cv.image;
}

cv::Mat elbowPicture(const LandmarkDiagnostics& d) {
  const ElbowDiagnostics& e = d.elbow;
  Canvas cv = canvasOf(e.silhouette, [](float v) {
    return v > 0.5f ? cv::Vec3b(215, 215, 215) : cv::Vec3b(255, 255, 255);
  });
  for (std::size_t i = 0; i + 1 < e.contour.size(); ++i)
    cv.line(e.contour[i], e.contour[i + 1], kBlue, 1);
  for (const auto& l : e.edgeLines) cv.line(l[0], l[1], kGreen, 1);
  cv.line({-220.0, 0.0}, {120.0, 0.0}, kOrange, 2);  // A3
  cv.line(e.p9, e.p10, kMagenta, 2);                 // L6
  cv.point(e.p9, kRed, "P9");
  cv.point(e.p10, kRed, "P10");
  cv.point(e.p11, kMagenta, "P11");
  cv.point({0.0, 0.0}, kOrange, "P7");
  cv.point(e.p8, kRed, "P8");
  cv.title("Shoulder rotation plane (A3 horizontal, orange; L6 magenta; arm edges green)");
  return cv.image;
}

// Shaded render of the scan in the working frame with landmarks and axes.
cv::Mat axesPicture(const Mesh& scan, const LandmarkDiagnostics& d, const LandmarkResult& r,
                    bool side) {
  using namespace detail;
  Mesh m = scan;
  m.vertices = (scan.vertices * d.workFromScan.linear().transpose()).rowwise() +
               d.workFromScan.translation().transpose();
  const View view = side ? View{Vector3d::UnitY(), Vector3d::UnitZ(), Vector3d::UnitX()}
                         : View{Vector3d::UnitX(), Vector3d::UnitZ(), Vector3d::UnitY()};
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (Eigen::Index i = 0; i < m.vertexCount(); ++i) {
    const Vector3d p = m.vertices.row(i).transpose();
    const Vector2d q(view.u.dot(p), view.v.dot(p));
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Grid2 grid = Grid2::covering(lo, hi, 1.0, 20.0, 900);
  const DepthImage img = renderDepth(m, view, grid);
  const Vertices normals = faceNormals(m);
  Image2 shade{
      grid.width,   grid.height,
      grid.uMin,    grid.vMax,
      grid.pixelMm, std::vector<float>(img.face.size(), std::numeric_limits<float>::quiet_NaN())};
  const Vector3d light = (view.depth + 0.4 * view.v + 0.3 * view.u).normalized();
  for (std::size_t i = 0; i < img.face.size(); ++i)
    if (img.face[i] >= 0)
      shade.values[i] = static_cast<float>(std::abs(Vector3d(normals.row(img.face[i])).dot(light)));
  Canvas cv = canvasOf(shade, [](float v) {
    if (!std::isfinite(v)) return cv::Vec3b(255, 255, 255);
    const auto g = static_cast<unsigned char>(70 + 170 * v);
    return cv::Vec3b(g, g, g);
  });
  const auto proj = [&](const Vector3d& scanPoint) {
    const Vector3d p = d.workFromScan * scanPoint;
    return Vector2d(view.u.dot(p), view.v.dot(p));
  };
  const Eigen::Matrix3d lin = d.workFromScan.linear();
  const auto axis = [&](const Axis& a, const cv::Scalar& c, const std::string& name) {
    const Vector3d dir = lin * a.direction;
    const Vector2d p = proj(a.pointMm), dd(view.u.dot(dir), view.v.dot(dir));
    cv.line(p - 120.0 * dd, p + 120.0 * dd, c, 2);
    cv.point(p + 120.0 * dd, c, name);
  };
  axis(r.axes.a1, kRed, "A1");
  axis(r.axes.a2, kGreen, "A2");
  axis(r.axes.a3, kBlue, "A3");
  axis(r.axes.a4, kOrange, "A4");
  axis(r.axes.a5, kMagenta, "A5");
  for (const auto& [id, l] : r.landmarks)
    cv.point(proj(l.positionMm), kCyan, std::string(landmarkName(id)));
  cv.title(side ? "Side view (anterior to the right) with A1-A5"
                : "Front view (scanned arm to the right) with A1-A5");
  cv.title(fmt::format("side {}, frame confidence {:.2f}, overall {:.2f}", sideName(r.frame.side),
                       r.frame.confidence, r.overallConfidence),
           1);
  return cv.image;
}

}  // namespace

Result<std::vector<DebugPicture>> renderDebugImages(const Mesh& scanMm,
                                                    const LandmarkDiagnostics& diagnostics,
                                                    const std::optional<LandmarkResult>& result) {
  std::vector<std::pair<std::string, cv::Mat>> images;
  if (diagnostics.coronal.silhouette.width > 0)
    images.emplace_back("coronal.png", coronalPicture(diagnostics, result));
  if (diagnostics.sternum.relief.width > 0)
    images.emplace_back("sternum.png", sternumPicture(diagnostics));
  if (diagnostics.elbow.silhouette.width > 0)
    images.emplace_back("elbow.png", elbowPicture(diagnostics));
  if (result) {
    images.emplace_back("axes_front.png", axesPicture(scanMm, diagnostics, *result, false));
    images.emplace_back("axes_side.png", axesPicture(scanMm, diagnostics, *result, true));
  }
  std::vector<DebugPicture> out;
  for (auto& [name, image] : images) {
    auto picture = encode(name, image);
    if (!picture) return std::unexpected(picture.error());
    out.push_back(std::move(*picture));
  }
  return out;
}

Status writeDebugPictures(const std::vector<DebugPicture>& pictures,
                          const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    return fail(ErrorCode::OutputWriteFailed,
                fmt::format("{}: cannot create the debug folder ({})", dir.string(), ec.message()));
  for (const DebugPicture& p : pictures)
    if (Status s = writeFileAtomically(
            dir / p.name,
            std::string_view(reinterpret_cast<const char*>(p.png.data()), p.png.size()));
        !s)
      return s;
  return {};
}

Status writeDebugImages(const Mesh& scanMm, const LandmarkDiagnostics& diagnostics,
                        const std::optional<LandmarkResult>& result,
                        const std::filesystem::path& dir) {
  auto pictures = renderDebugImages(scanMm, diagnostics, result);
  if (!pictures) return std::unexpected(pictures.error());
  return writeDebugPictures(*pictures, dir);
}

}  // namespace exofit::landmarks
