// SPDX-License-Identifier: GPL-3.0-or-later
// Debug pictures of a mannequin: shaded orthographic depth renders (front, side, back, top) with
// the truth's joint centres, landmarks and axes drawn on them, written as PNG. A software
// z-buffer rasteriser over the mesh; OpenCV only encodes the image and draws the marks.
//
//   mannequin_render OUT_DIR [--preset NAME] [--side left|right] [--pose ABD,FLEX,ROT]
//                    [--resolution MM] [--seed N] [--scale PX_PER_MM] [--marks]
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "exofit/mannequin/mannequin.h"

namespace {

using namespace exofit;
using Vec3 = Eigen::Vector3d;

// An orthographic view: image column/row axes and the axis toward the viewer, in mesh frame.
struct View {
  std::string name;
  Vec3 right, down, toViewer;
};

struct Projection {
  const View& view;
  Eigen::AlignedBox2d box;  // in (right, down) coordinates, mm
  double scale;             // px per mm
  Eigen::Vector2d pixel(const Vec3& p) const {
    return {(p.dot(view.right) - box.min().x()) * scale,
            (p.dot(view.down) - box.min().y()) * scale};
  }
};

// Renders the whole mesh, or only the square of half-size `cropMm` around `centre` when
// cropMm > 0.
cv::Mat render(const Mesh& mesh, const View& view, double scale, Projection*& outProj,
               std::vector<Projection>& keep, const Vec3& centre = Vec3::Zero(),
               double cropMm = 0.0) {
  Eigen::AlignedBox2d box;
  if (cropMm > 0) {
    const Eigen::Vector2d c(centre.dot(view.right), centre.dot(view.down));
    box.extend(c - Eigen::Vector2d(cropMm, cropMm));
    box.extend(c + Eigen::Vector2d(cropMm, cropMm));
  } else {
    for (Eigen::Index i = 0; i < mesh.vertexCount(); ++i) {
      const Vec3 p = mesh.vertices.row(i);
      box.extend(Eigen::Vector2d(p.dot(view.right), p.dot(view.down)));
    }
    box.extend(box.min() - Eigen::Vector2d(20, 20));
    box.extend(box.max() + Eigen::Vector2d(20, 20));
  }
  keep.push_back(Projection{view, box, scale});
  outProj = &keep.back();
  const Projection& pr = keep.back();
  const int w = static_cast<int>(box.sizes().x() * scale) + 1;
  const int h = static_cast<int>(box.sizes().y() * scale) + 1;
  std::vector<double> depth(static_cast<size_t>(w) * h, -std::numeric_limits<double>::infinity());
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const Vec3 light = (view.toViewer * 0.8 - view.down * 0.5 - view.right * 0.3).normalized();
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f) {
    const Vec3 a = mesh.vertices.row(mesh.faces(f, 0)), b = mesh.vertices.row(mesh.faces(f, 1)),
               c = mesh.vertices.row(mesh.faces(f, 2));
    const Vec3 n = (b - a).cross(c - a).normalized();
    if (n.dot(view.toViewer) <= 0) continue;
    const Eigen::Vector2d pa = pr.pixel(a), pb = pr.pixel(b), pc = pr.pixel(c);
    const double da = a.dot(view.toViewer), db = b.dot(view.toViewer), dc = c.dot(view.toViewer);
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({pa.x(), pb.x(), pc.x()}))));
    const int x1 = std::min(w - 1, static_cast<int>(std::ceil(std::max({pa.x(), pb.x(), pc.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({pa.y(), pb.y(), pc.y()}))));
    const int y1 = std::min(h - 1, static_cast<int>(std::ceil(std::max({pa.y(), pb.y(), pc.y()}))));
    const double area = (pb - pa).x() * (pc - pa).y() - (pb - pa).y() * (pc - pa).x();
    if (std::abs(area) < 1e-12) continue;
    const double shade = 0.25 + 0.75 * std::max(0.0, n.dot(light));
    const cv::Vec3b colour(static_cast<uchar>(150 * shade + 40),
                           static_cast<uchar>(175 * shade + 40),
                           static_cast<uchar>(210 * shade + 40));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d p(x + 0.5, y + 0.5);
        const double w0 = ((pb - p).x() * (pc - p).y() - (pb - p).y() * (pc - p).x()) / area;
        const double w1 = ((pc - p).x() * (pa - p).y() - (pc - p).y() * (pa - p).x()) / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double d = w0 * da + w1 * db + w2 * dc;
        double& z = depth[static_cast<size_t>(y) * w + x];
        if (d <= z) continue;
        z = d;
        img.at<cv::Vec3b>(y, x) = colour;
      }
  }
  return img;
}

// A view whose viewer sits along `toViewer`, image up as close to +z as possible.
View obliqueView(const Vec3& toViewer) {
  const Vec3 v = toViewer.normalized();
  const Vec3 up = (Vec3::UnitZ() - Vec3::UnitZ().dot(v) * v).normalized();
  return View{"", up.cross(v), -up, v};
}

void mark(cv::Mat& img, const Projection& pr, const Vec3& p, const std::string& label,
          const cv::Scalar& colour) {
  const Eigen::Vector2d q = pr.pixel(p);
  const cv::Point c(static_cast<int>(q.x()), static_cast<int>(q.y()));
  cv::circle(img, c, 4, colour, cv::FILLED, cv::LINE_AA);
  cv::putText(img, label, c + cv::Point(5, -4), cv::FONT_HERSHEY_SIMPLEX, 0.4, colour, 1,
              cv::LINE_AA);
}

void axis(cv::Mat& img, const Projection& pr, const Axis& a, const std::string& label,
          const cv::Scalar& colour) {
  const Eigen::Vector2d p = pr.pixel(a.pointMm - 120 * a.direction);
  const Eigen::Vector2d q = pr.pixel(a.pointMm + 120 * a.direction);
  cv::line(img, cv::Point(int(p.x()), int(p.y())), cv::Point(int(q.x()), int(q.y())), colour, 1,
           cv::LINE_AA);
  cv::putText(img, label, cv::Point(int(q.x()) + 3, int(q.y())), cv::FONT_HERSHEY_SIMPLEX, 0.4,
              colour, 1, cv::LINE_AA);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: mannequin_render OUT_DIR [--preset NAME] [--side left|right] "
                 "[--pose A,F,R] [--resolution MM] [--seed N] [--scale PX] [--marks]\n");
    return 2;
  }
  const std::filesystem::path out = argv[1];
  std::string preset = "male_p50";
  mannequin::MannequinOptions o;
  o.resolutionMm = 2.0;
  double scale = 1.0;
  bool marks = false, grid = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() { return std::string(i + 1 < argc ? argv[++i] : ""); };
    if (a == "--preset")
      preset = next();
    else if (a == "--side")
      o.side = next() == "left" ? Side::Left : Side::Right;
    else if (a == "--resolution")
      o.resolutionMm = std::stod(next());
    else if (a == "--seed")
      o.seed = std::stoull(next());
    else if (a == "--scale")
      scale = std::stod(next());
    else if (a == "--marks")
      marks = true;
    else if (a == "--grid")
      grid = true;
    else if (a == "--pose") {
      double v[3];
      if (std::sscanf(next().c_str(), "%lf,%lf,%lf", &v[0], &v[1], &v[2]) != 3) return 2;
      const double k = std::numbers::pi / 180;
      o.pose = {v[0] * k, v[1] * k, v[2] * k};
    }
  }
  auto body = mannequin::presetAnthropometry(preset);
  if (!body) {
    std::fprintf(stderr, "%s\n", body.error().message.c_str());
    return 2;
  }
  o.body = *body;
  auto m = mannequin::makeMannequin(o);
  if (!m) {
    std::fprintf(stderr, "error: %s\n", m.error().message.c_str());
    return 4;
  }
  for (const auto& w : m->warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::filesystem::create_directories(out);
  const std::vector<View> views{
      {"front", -Vec3::UnitX(), -Vec3::UnitZ(), Vec3::UnitY()},
      {"side", Vec3::UnitY(), -Vec3::UnitZ(), Vec3::UnitX()},
      {"back", Vec3::UnitX(), -Vec3::UnitZ(), -Vec3::UnitY()},
      {"top", -Vec3::UnitX(), -Vec3::UnitY(), Vec3::UnitZ()},
      {"left", -Vec3::UnitY(), -Vec3::UnitZ(), -Vec3::UnitX()},
  };
  std::vector<Projection> keep;
  keep.reserve(views.size() + 8);
  std::vector<cv::Mat> images;
  const SubjectTruth& t = m->truth;
  for (const View& v : views) {
    Projection* pr = nullptr;
    cv::Mat img = render(m->mesh, v, scale, pr, keep);
    // A 100 mm grid in the image plane through the origin.
    if (grid) {
      const Eigen::Vector2d origin = pr->pixel(Vec3::Zero());
      const double step = 100.0 * scale;
      for (double x = std::fmod(origin.x(), step); x < img.cols; x += step)
        cv::line(img, cv::Point(int(x), 0), cv::Point(int(x), img.rows), cv::Scalar(200, 200, 200));
      for (double y = std::fmod(origin.y(), step); y < img.rows; y += step)
        cv::line(img, cv::Point(0, int(y)), cv::Point(img.cols, int(y)), cv::Scalar(200, 200, 200));
    }
    if (marks) {
      const cv::Scalar red(40, 40, 220), blue(200, 80, 30), green(40, 150, 40);
      mark(img, *pr, t.joints.scMm, "SC", red);
      mark(img, *pr, t.joints.ghMm, "GH", red);
      mark(img, *pr, t.joints.elbowMm, "E", red);
      mark(img, *pr, t.joints.wristMm, "W", red);
      for (const auto& [id, p] : t.landmarksMm)
        if (id != LandmarkId::P4 && id != LandmarkId::P4Prime && id != LandmarkId::P8 &&
            id != LandmarkId::P11)
          mark(img, *pr, p, std::string(landmarkName(id)), blue);
      for (const auto& [name, p] : t.pointsMm) mark(img, *pr, p, name, green);
      if (t.axes) {
        axis(img, *pr, t.axes->a3, "A3", red);
        axis(img, *pr, t.axes->a4, "A4", green);
        axis(img, *pr, t.axes->a5, "A5", blue);
      }
    }
    cv::imwrite((out / (v.name + ".png")).string(), img);
    images.push_back(img);
  }
  // One contact sheet: front, side, back, top side by side.
  int height = 0, width = 0;
  for (size_t i = 0; i < 4; ++i) {
    height = std::max(height, images[i].rows);
    width += images[i].cols;
  }
  cv::Mat sheet(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  int x = 0;
  for (size_t i = 0; i < 4; ++i) {
    images[i].copyTo(sheet(cv::Rect(x, 0, images[i].cols, images[i].rows)));
    x += images[i].cols;
  }
  cv::imwrite((out / "sheet.png").string(), sheet);
  // Close-ups: the notch and SC bulges, the armpit, and the elbow seen along A5.
  if (t.axes) {
    const Vec3 a5 = t.axes->a5.direction, a3 = t.axes->a3.direction;
    const Vec3 elbowDown = (a3 - a3.dot(a5) * a5).normalized();
    const std::vector<std::tuple<std::string, View, Vec3, double>> details{
        {"detail_notch", views[0], t.pointsMm.at("jugular_notch"), 70.0},
        {"detail_notch_oblique", obliqueView(Vec3(0.35, 0.75, 0.55)),
         t.pointsMm.at("jugular_notch"), 70.0},
        {"detail_shoulder_oblique", obliqueView(Vec3(0.5, 0.6, 0.6)),
         t.joints.ghMm - Vec3(60, 0, 30), 140.0},
        {"detail_armpit", views[0], t.joints.ghMm - Vec3(0, 0, 60), 110.0},
        {"detail_back", views[2], t.pointsMm.at("back_plate") - Vec3(0, 0, 150), 110.0},
        {"detail_elbow", {"", a5.cross(elbowDown), elbowDown, a5}, t.joints.elbowMm, 110.0},
    };
    for (const auto& [name, view, centre, half] : details) {
      Projection* pr = nullptr;
      cv::Mat img = render(m->mesh, view, 4.0, pr, keep, centre, half);
      if (marks)
        for (const auto& [id, p] : t.landmarksMm)
          mark(img, *pr, p, std::string(landmarkName(id)), cv::Scalar(200, 80, 30));
      cv::imwrite((out / (name + ".png")).string(), img);
    }
  }
  for (const auto& [k, v] : t.parameters) std::printf("  %s = %.3f\n", k.c_str(), v);
  if (t.dimensions)
    std::printf("  d1 %.2f d2 %.2f d3 %.2f d4 %.2f t %.2f\n", t.dimensions->d1Mm,
                t.dimensions->d2Mm, t.dimensions->d3Mm, t.dimensions->d4Mm, t.dimensions->tMm);
  std::printf("%lld active voxels, %lld evaluations\n", m->stats.activeVoxels, m->stats.evaluations);
  std::printf("%lld vertices, %lld faces; fill %.2f s, mesh %.2f s\n",
              static_cast<long long>(m->mesh.vertexCount()),
              static_cast<long long>(m->mesh.faceCount()), m->stats.fillSeconds,
              m->stats.meshSeconds);
  return 0;
}
