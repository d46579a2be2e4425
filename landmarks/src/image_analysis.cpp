// SPDX-License-Identifier: GPL-3.0-or-later
#include "image_analysis.h"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace exofit::landmarks::detail {

namespace {

cv::Mat closeMask(const cv::Mat& mask, double closeMm, double pixelMm) {
  const int r = std::max(1, static_cast<int>(std::lround(closeMm / pixelMm / 2.0)));
  const cv::Mat kernel =
      cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
  cv::Mat out;
  cv::morphologyEx(mask, out, cv::MORPH_CLOSE, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
                   cv::Scalar(0));
  return out;
}

}  // namespace

int LabelImage::at(const Eigen::Vector2d& uvMm) const {
  const Eigen::Vector2d p = grid.toPixel(uvMm);
  const int c = static_cast<int>(std::floor(p.x())), r = static_cast<int>(std::floor(p.y()));
  if (c < 0 || r < 0 || c >= grid.width || r >= grid.height) return -1;
  return label[static_cast<std::size_t>(r) * grid.width + c];
}

SectionBlobs sectionBlobs(const std::vector<Segment2>& segments, double pixelMm, double closeMm) {
  SectionBlobs out;
  if (segments.empty()) return out;
  Eigen::Vector2d lo = segments.front()[0], hi = lo;
  for (const Segment2& s : segments)
    for (const auto& p : s) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  const Grid2 g = Grid2::covering(lo, hi, pixelMm, closeMm + 4 * pixelMm, 2048);
  cv::Mat mask = cv::Mat::zeros(g.height, g.width, CV_8U);
  for (const Segment2& s : segments) {
    const Eigen::Vector2d a = g.toPixel(s[0]), b = g.toPixel(s[1]);
    cv::line(mask, cv::Point(static_cast<int>(a.x()), static_cast<int>(a.y())),
             cv::Point(static_cast<int>(b.x()), static_cast<int>(b.y())), cv::Scalar(255), 1);
  }
  mask = closeMask(mask, closeMm, g.pixelMm);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::Mat labels(g.height, g.width, CV_32S, cv::Scalar(-1));
  for (const auto& contour : contours) {
    std::vector<cv::Point> hull;
    cv::convexHull(contour, hull);
    const double areaPx = cv::contourArea(hull);
    if (areaPx < 4.0) continue;
    Blob b;
    b.areaMm2 = areaPx * g.pixelMm * g.pixelMm;
    const cv::Moments m = cv::moments(hull);
    b.centroidMm = g.toMm(m.m10 / m.m00 + 0.5, m.m01 / m.m00 + 0.5);
    for (const cv::Point& p : hull) {
      const Eigen::Vector2d q = g.toMm(p.x + 0.5, p.y + 0.5);
      b.hullMm.push_back(q);
      b.box.extend(q);
    }
    const int id = static_cast<int>(out.blobs.size());
    cv::fillConvexPoly(labels, hull, cv::Scalar(id));
    out.blobs.push_back(std::move(b));
  }
  out.labels.grid = g;
  out.labels.label.assign(labels.begin<int>(), labels.end<int>());
  return out;
}

bool Silhouette::inside(const Eigen::Vector2d& uvMm) const {
  const Eigen::Vector2d p = grid.toPixel(uvMm);
  const int c = static_cast<int>(std::floor(p.x())), r = static_cast<int>(std::floor(p.y()));
  if (c < 0 || r < 0 || c >= grid.width || r >= grid.height) return false;
  return mask[static_cast<std::size_t>(r) * grid.width + c] != 0;
}

Silhouette silhouetteOf(const DepthImage& image, double closeMm) {
  Silhouette s;
  s.grid = image.grid;
  cv::Mat mask = cv::Mat::zeros(image.grid.height, image.grid.width, CV_8U);
  for (int r = 0; r < image.grid.height; ++r)
    for (int c = 0; c < image.grid.width; ++c)
      if (image.covered(c, r)) mask.at<std::uint8_t>(r, c) = 255;
  mask = closeMask(mask, closeMm, image.grid.pixelMm);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::Mat filled = cv::Mat::zeros(mask.size(), CV_8U);
  int best = -1;
  double bestArea = 0.0;
  for (int i = 0; i < static_cast<int>(contours.size()); ++i) {
    const double a = cv::contourArea(contours[static_cast<std::size_t>(i)]);
    if (a > bestArea) {
      bestArea = a;
      best = i;
    }
  }
  if (best >= 0) {
    cv::drawContours(filled, contours, best, cv::Scalar(1), cv::FILLED);
    for (const cv::Point& p : contours[static_cast<std::size_t>(best)])
      s.contourMm.push_back(image.grid.toMm(p.x + 0.5, p.y + 0.5));
  }
  s.mask.assign(filled.begin<std::uint8_t>(), filled.end<std::uint8_t>());
  return s;
}

std::vector<float> smoothMissing(const std::vector<float>& values, int width, int height,
                                 double sigmaPixels) {
  cv::Mat v(height, width, CV_32F), w(height, width, CV_32F);
  for (int i = 0; i < width * height; ++i) {
    const float x = values[static_cast<std::size_t>(i)];
    const bool ok = std::isfinite(x);
    v.at<float>(i / width, i % width) = ok ? x : 0.0f;
    w.at<float>(i / width, i % width) = ok ? 1.0f : 0.0f;
  }
  cv::Mat vs, ws;
  cv::GaussianBlur(v, vs, cv::Size(0, 0), sigmaPixels, sigmaPixels, cv::BORDER_CONSTANT);
  cv::GaussianBlur(w, ws, cv::Size(0, 0), sigmaPixels, sigmaPixels, cv::BORDER_CONSTANT);
  std::vector<float> out(values.size(), std::numeric_limits<float>::quiet_NaN());
  for (int i = 0; i < width * height; ++i) {
    const float wi = ws.at<float>(i / width, i % width);
    if (wi > 0.2f && std::isfinite(values[static_cast<std::size_t>(i)]))
      out[static_cast<std::size_t>(i)] = vs.at<float>(i / width, i % width) / wi;
  }
  return out;
}

}  // namespace exofit::landmarks::detail
