// SPDX-License-Identifier: GPL-3.0-or-later
// Accuracy study of landmark detection (docs/accuracy.md): every body is detected after a random
// rigid motion (and a unit change) with surface noise, under both readings of the P4 rule, and
// the errors against truth are summarised per landmark, joint centre, axis and segment length.
//
//   exofit_landmark_accuracy [--makehuman DIR] [--pair SCAN TRUTH.json]... [--transforms N]
//                            [--noise SIGMA_MM,...] [--seed N]
//
// Bodies: the MakeHuman posed samples (DIR/NAME.ply + NAME.json, truth = the rig's joints; P1 is
// compared with SC_skin_anterior and SC in the coronal plane only, see the data's SOURCE.md) and
// exofit truth files (exofit mannequin / simulate-scan).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "exofit/core/transform.h"
#include "exofit/io/mesh_io.h"
#include "exofit/io/truth_json.h"
#include "exofit/landmarks/detect_landmarks.h"

namespace {

using namespace exofit;
namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180.0;

struct Truth {
  std::string name;
  Mesh mesh;                                                   // mm
  Eigen::Matrix3d bodyFromMesh = Eigen::Matrix3d::Identity();  // rotation only
  Side side = Side::Left;
  std::map<std::string, Eigen::Vector3d> points;  // GH, elbow, wrist, SC, P1 (skin), …
  std::map<std::string, Eigen::Vector3d> axes;    // A3, A5 directions
};

Eigen::Vector3d mmOf(const nlohmann::json& j) {
  return Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()) * 1000.0;
}

std::vector<Truth> makehumanBodies(const fs::path& dir) {
  std::vector<Truth> out;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::ranges::sort(files);
  for (const auto& jpath : files) {
    const fs::path ply = fs::path(jpath).replace_extension(".ply");
    io::MeshReadOptions read;
    read.units = LengthUnit::Metre;
    read.requireManifold = false;
    auto loaded = io::readMesh(ply, read);
    if (!loaded) continue;
    const nlohmann::json j = nlohmann::json::parse(std::ifstream(jpath));
    const auto& l = j["ground_truth_posed"]["L"];
    Truth t;
    t.name = jpath.stem().string();
    t.mesh = loaded->mesh;
    t.bodyFromMesh << -1, 0, 0, 0, 0, 1, 0, 1, 0;  // +X left, +Y up, +Z anterior
    t.side = Side::Left;
    t.points["GH"] = mmOf(l["GH"]);
    t.points["elbow"] = mmOf(l["elbow"]);
    t.points["wrist"] = mmOf(l["wrist"]);
    t.points["SC"] = mmOf(l["SC"]);
    t.points["P1"] = mmOf(l["SC_skin_anterior"]["xyz"]);
    t.axes["A3"] = (t.points["elbow"] - t.points["GH"]).normalized();
    t.axes["A5"] = Eigen::Vector3d(l["elbow_flexion_axis"][0], l["elbow_flexion_axis"][1],
                                   l["elbow_flexion_axis"][2]);
    out.push_back(std::move(t));
  }
  return out;
}

std::optional<Truth> exofitBody(const fs::path& scan, const fs::path& truthPath) {
  auto truth = io::readTruth(truthPath);
  io::MeshReadOptions read;
  if (truth) read.units = truth->meshUnit;
  read.requireManifold = false;
  auto loaded = io::readMesh(scan, read);
  if (!truth || !loaded) return std::nullopt;
  Truth t;
  t.name = scan.stem().string();
  t.mesh = loaded->mesh;
  t.bodyFromMesh = truth->bodyFromMesh.linear();
  t.side = truth->side;
  t.points["GH"] = truth->joints.ghMm;
  t.points["elbow"] = truth->joints.elbowMm;
  t.points["wrist"] = truth->joints.wristMm;
  t.points["SC"] = truth->joints.scMm;
  for (const auto& [id, p] : truth->landmarksMm) t.points[std::string(landmarkName(id))] = p;
  if (truth->axes) {
    t.axes["A1"] = truth->axes->a1.direction;
    t.axes["A2"] = truth->axes->a2.direction;
    t.axes["A3"] = truth->axes->a3.direction;
    t.axes["A4"] = truth->axes->a4.direction;
    t.axes["A5"] = truth->axes->a5.direction;
  }
  return t;
}

// Each vertex moved along its normal by N(0, σ) (a stand-in for scanner depth noise).
Mesh withNoise(const Mesh& m, double sigma, std::mt19937& g) {
  if (sigma <= 0) return m;
  Mesh out = m;
  const Vertices n = vertexNormals(m);
  std::normal_distribution<double> d(0.0, sigma);
  for (Eigen::Index i = 0; i < m.vertexCount(); ++i) out.vertices.row(i) += d(g) * n.row(i);
  return out;
}

struct Stats {
  std::vector<double> v;
  int failures = 0;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::ranges::sort(v);
  const double pos = q * (v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<Truth> bodies;
  int transforms = 3;
  unsigned seed = 1;
  std::vector<double> noise{0.0, 1.0, 2.0};
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--makehuman" && i + 1 < argc) {
      auto more = makehumanBodies(argv[++i]);
      for (auto& b : more) bodies.push_back(std::move(b));
    } else if (k == "--pair" && i + 2 < argc) {
      if (auto b = exofitBody(argv[i + 1], argv[i + 2])) bodies.push_back(std::move(*b));
      i += 2;
    } else if (k == "--transforms" && i + 1 < argc) {
      transforms = std::atoi(argv[++i]);
    } else if (k == "--seed" && i + 1 < argc) {
      seed = static_cast<unsigned>(std::atoi(argv[++i]));
    } else if (k == "--noise" && i + 1 < argc) {
      noise.clear();
      std::string s = argv[++i];
      for (std::size_t p = 0; p < s.size();) {
        const std::size_t q = s.find(',', p);
        noise.push_back(std::stod(s.substr(p, q - p)));
        p = q == std::string::npos ? s.size() : q + 1;
      }
    } else {
      std::fprintf(stderr, "unknown or incomplete option %s\n", k.c_str());
      return 2;
    }
  }
  if (bodies.empty()) {
    std::fprintf(stderr, "no bodies (give --makehuman DIR or --pair SCAN TRUTH)\n");
    return 2;
  }
  for (const P4Reading reading : {P4Reading::Vertical, P4Reading::Midpoint}) {
    std::map<std::string, Stats> err;
    std::map<std::string, std::vector<double>> signedSeg;
    int runs = 0, failures = 0, wrongSide = 0;
    std::mt19937 g(seed);
    for (const Truth& b : bodies)
      for (double sigma : noise)
        for (int t = 0; t < transforms; ++t) {
          std::normal_distribution<double> n;
          Eigen::Quaterniond q(n(g), n(g), n(g), n(g));
          q.normalize();
          const Rigid3 moved =
              makeRigid(q.toRotationMatrix(), Eigen::Vector3d(n(g), n(g), n(g)) * 700.0);
          const Mesh scan = transformMesh(moved, withNoise(b.mesh, sigma, g));
          ++runs;
          LandmarkOptions options;
          options.p4 = reading;
          const auto found = landmarks::detectLandmarks(scan, options);
          if (!found) {
            ++failures;
            std::fprintf(stderr, "%s σ=%.1f #%d: %s\n", b.name.c_str(), sigma, t,
                         found.error().message.c_str());
            continue;
          }
          const LandmarkResult r = transformLandmarkResult(found->result, moved.inverse());
          if (r.frame.side != b.side) ++wrongSide;
          const auto point = [&](const std::string& name, const Eigen::Vector3d& p) {
            if (b.points.contains(name)) err[name].v.push_back((p - b.points.at(name)).norm());
          };
          point("GH", r.joints.ghMm);
          point("elbow", r.joints.elbowMm);
          point("wrist", r.joints.wristMm);
          for (const auto& [id, l] : r.landmarks)
            point(std::string(landmarkName(id)), l.positionMm);
          // SC in the coronal plane (the rig SC lies deep; the depth along A1 does not matter).
          const Eigen::Vector3d dsc = b.bodyFromMesh * (r.joints.scMm - b.points.at("SC"));
          err["SC (coronal)"].v.push_back(std::hypot(dsc.x(), dsc.z()));
          const auto axis = [&](const std::string& name, const Eigen::Vector3d& d) {
            if (b.axes.contains(name))
              err[name + " (deg)"].v.push_back(angleBetweenLines(d, b.axes.at(name)) / kDeg);
          };
          axis("A1", r.axes.a1.direction);
          axis("A2", r.axes.a2.direction);
          axis("A3", r.axes.a3.direction);
          axis("A4", r.axes.a4.direction);
          axis("A5", r.axes.a5.direction);
          const auto coronal = [&](const Eigen::Vector3d& v) {
            const Eigen::Vector3d w = b.bodyFromMesh * v;
            return std::hypot(w.x(), w.z());
          };
          signedSeg["d1"].push_back(coronal(r.joints.ghMm - r.joints.scMm) -
                                    coronal(b.points.at("GH") - b.points.at("SC")));
          signedSeg["d3"].push_back((r.joints.elbowMm - r.joints.ghMm).norm() -
                                    (b.points.at("elbow") - b.points.at("GH")).norm());
          signedSeg["d4"].push_back((r.joints.wristMm - r.joints.elbowMm).norm() -
                                    (b.points.at("wrist") - b.points.at("elbow")).norm());
        }
    std::printf("\n### P4 reading: %s\n\n", std::string(p4ReadingName(reading)).c_str());
    std::printf(
        "%d bodies × %zu noise levels × %d rigid motions = %d runs; %d failed (%.1f %%); "
        "side wrong %d times\n\n",
        static_cast<int>(bodies.size()), noise.size(), transforms, runs, failures,
        100.0 * failures / std::max(runs, 1), wrongSide);
    std::printf("| quantity | n | median | p95 | max |\n|---|---|---|---|---|\n");
    for (const auto& [name, s] : err)
      std::printf("| %s | %zu | %.1f | %.1f | %.1f |\n", name.c_str(), s.v.size(),
                  quantile(s.v, 0.5), quantile(s.v, 0.95), quantile(s.v, 1.0));
    std::printf(
        "\n| segment | n | mean error mm | 95 %% CI of the mean | inside ±5 mm (ISO 20685-1) |\n"
        "|---|---|---|---|---|\n");
    for (const auto& [name, v] : signedSeg) {
      double mean = 0, var = 0;
      for (double x : v) mean += x;
      mean /= std::max<std::size_t>(v.size(), 1);
      for (double x : v) var += (x - mean) * (x - mean);
      const double sd = v.size() > 1 ? std::sqrt(var / (v.size() - 1)) : 0.0;
      const double half = 1.96 * sd / std::sqrt(std::max<std::size_t>(v.size(), 1));
      std::printf("| %s | %zu | %+.1f | [%+.1f, %+.1f] | %s |\n", name.c_str(), v.size(), mean,
                  mean - half, mean + half,
                  (mean - half >= -5.0 && mean + half <= 5.0) ? "yes" : "no");
    }
  }
  return 0;
}
