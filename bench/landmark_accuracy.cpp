// SPDX-License-Identifier: GPL-3.0-or-later
// Accuracy study of landmark detection (docs/accuracy.md): every body is detected after a random
// rigid motion (and a unit change) with surface noise, under both readings of the P4 rule, and
// the errors against truth are summarised per landmark, joint centre, axis and segment length.
//
//   exofit_landmark_accuracy [--makehuman DIR] [--pair SCAN TRUTH.json]... [--transforms N]
//                            [--noise SIGMA_MM,...] [--seed N] [--simulate] [--spacing MM]
//                            [--verbose] [--readings vertical,midpoint]
//                            [--gh deltoid_midpoint|humerus_axis] [--elbow fold_line|axes_crossing]
//                            [--wrist section_centroid|forearm_axis] [--debug DIR]
//
// Bodies: the MakeHuman posed samples (DIR/NAME.ply + NAME.json, truth = the rig's joints; P1 is
// compared with SC_skin_anterior and SC in the coronal plane only, see the data's SOURCE.md) and
// exofit truth files (exofit mannequin / simulate-scan).
// Scans: with --simulate each run is a scan made by the scan simulator (exofit simulate-scan's
// library: ray casting, TSDF fusion, holes, correlated depth noise σ, a random rigid frame, the
// head cropped on every other run) and handed to the landmark stage in metres on every other run
// (the unit then inferred); without it, the body mesh itself after a random rigid motion with
// per-vertex noise along the normals.
#include <fmt/format.h>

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
#include "exofit/landmarks/landmark_stage.h"
#include "exofit/mannequin/scan_simulator.h"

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
  SubjectTruth truth;                             // for the scan simulator (joints, frame, side)
};

// The truth after the body moved by `newFromOld` (mm).
Truth moved(const Truth& b, const Rigid3& newFromOld) {
  Truth t = b;
  t.bodyFromMesh = b.bodyFromMesh * newFromOld.linear().transpose();
  for (auto& [name, p] : t.points) p = newFromOld * p;
  for (auto& [name, d] : t.axes) d = newFromOld.linear() * d;
  return t;
}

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
    t.truth.subjectId = t.name;
    t.truth.side = Side::Left;
    t.truth.meshUnit = LengthUnit::Metre;
    t.truth.bodyFromMesh = makeRigid(t.bodyFromMesh, Eigen::Vector3d::Zero());
    t.truth.joints = {.scMm = t.points["SC"],
                      .ghMm = t.points["GH"],
                      .elbowMm = t.points["elbow"],
                      .wristMm = t.points["wrist"]};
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
  t.truth = *truth;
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
  bool simulate = false, verbose = false;
  double spacing = 2.0;
  std::vector<P4Reading> readings{P4Reading::Vertical, P4Reading::Midpoint};
  LandmarkOptions base;
  fs::path debugDir;  // the debug pictures of every run, DIR/<body>_<run>_<reading>/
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
    } else if (k == "--simulate") {
      simulate = true;
    } else if (k == "--verbose") {
      verbose = true;
    } else if (k == "--spacing" && i + 1 < argc) {
      spacing = std::atof(argv[++i]);
    } else if (k == "--readings" && i + 1 < argc) {
      readings.clear();
      const std::string list = argv[++i];
      for (std::size_t p = 0; p < list.size();) {
        const std::size_t q = list.find(',', p);
        const auto r = parseP4Reading(list.substr(p, q - p));
        if (!r) {
          std::fprintf(stderr, "--readings: vertical or midpoint\n");
          return 2;
        }
        readings.push_back(*r);
        p = q == std::string::npos ? list.size() : q + 1;
      }
    } else if (k == "--gh" && i + 1 < argc) {
      const auto r = parseGhRule(argv[++i]);
      if (!r) {
        std::fprintf(stderr, "--gh: deltoid_midpoint or humerus_axis\n");
        return 2;
      }
      base.gh = *r;
    } else if (k == "--elbow" && i + 1 < argc) {
      const auto r = parseElbowRule(argv[++i]);
      if (!r) {
        std::fprintf(stderr, "--elbow: fold_line or axes_crossing\n");
        return 2;
      }
      base.elbow = *r;
    } else if (k == "--wrist" && i + 1 < argc) {
      const auto r = parseWristRule(argv[++i]);
      if (!r) {
        std::fprintf(stderr, "--wrist: section_centroid or forearm_axis\n");
        return 2;
      }
      base.wrist = *r;
    } else if (k == "--debug" && i + 1 < argc) {
      debugDir = argv[++i];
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
  struct Tally {
    std::map<std::string, Stats> err;
    std::map<std::string, std::vector<double>> signedSeg;
    int runs = 0, failures = 0, wrongSide = 0;
  };
  std::map<P4Reading, Tally> tallies;
  std::mt19937 g(seed);
  int scanIndex = 0;
  for (const Truth& body : bodies)
    for (double sigma : noise)
      for (int t = 0; t < transforms; ++t, ++scanIndex) {
        Mesh scan;
        Truth b;
        bool inMetres = false;
        if (simulate) {
          mannequin::ScanSimulatorOptions so;
          so.noiseMm = sigma;
          so.spacingMm = spacing;
          so.seed = seed * 1000u + static_cast<unsigned>(scanIndex);
          if (scanIndex % 2 == 1) so.crop = {mannequin::CropRegion::Head};
          const auto simulated = mannequin::simulateScan(body.mesh, body.truth, so);
          if (!simulated) {
            std::fprintf(stderr, "%s σ=%.1f #%d: scan simulation failed: %s\n", body.name.c_str(),
                         sigma, t, simulated.error().message.c_str());
            continue;
          }
          scan = simulated->mesh;
          b = moved(body, simulated->scanFromInput);
          inMetres = scanIndex % 2 == 1;
        } else {
          std::normal_distribution<double> n;
          Eigen::Quaterniond q(n(g), n(g), n(g), n(g));
          q.normalize();
          const Rigid3 motion =
              makeRigid(q.toRotationMatrix(), Eigen::Vector3d(n(g), n(g), n(g)) * 700.0);
          scan = transformMesh(motion, withNoise(body.mesh, sigma, g));
          b = moved(body, motion);
        }
        if (inMetres) scan.vertices /= 1000.0;
        for (const P4Reading reading : readings) {
          Tally& tally = tallies[reading];
          auto& err = tally.err;
          auto& signedSeg = tally.signedSeg;
          ++tally.runs;
          landmarks::LandmarkStageOptions options;
          options.detection = base;
          options.detection.p4 = reading;
          if (!debugDir.empty()) {
            options.pictures = landmarks::DebugPictures::Files;
            options.debugDir =
                debugDir / fmt::format("{}_{}_{}", b.name, scanIndex, p4ReadingName(reading));
          }
          const auto found = landmarks::runLandmarkStage(scan, options);
          if (!found) {
            ++tally.failures;
            std::fprintf(stderr, "%s σ=%.1f #%d (%s): %s\n", b.name.c_str(), sigma, t,
                         std::string(p4ReadingName(reading)).c_str(),
                         found.error().message.c_str());
            continue;
          }
          const LandmarkResult& r = found->result;
          if (r.frame.side != b.side) ++tally.wrongSide;
          if (verbose) {
            // Signed errors in the arm's own frame: along A3 (distal), along A5, and the third
            // direction (in the shoulder rotation plane, toward the forearm).
            const Eigen::Vector3d u = (b.points.at("elbow") - b.points.at("GH")).normalized();
            Eigen::Vector3d n = u.cross(b.points.at("wrist") - b.points.at("elbow")).normalized();
            const Eigen::Vector3d v = n.cross(u);
            const auto arm = [&](const Eigen::Vector3d& e) {
              return fmt::format("({:+.1f} {:+.1f} {:+.1f})", e.dot(u), e.dot(v), e.dot(n));
            };
            const Eigen::Vector3d eg = r.joints.ghMm - b.points.at("GH"),
                                  ee = r.joints.elbowMm - b.points.at("elbow"),
                                  ew = r.joints.wristMm - b.points.at("wrist");
            const Eigen::Vector3d egBody = b.bodyFromMesh * eg;
            std::fprintf(stderr,
                         "%s σ=%.1f #%d (%s)%s: GH %.1f body(x y z)=(%+.1f %+.1f %+.1f) | elbow "
                         "%.1f arm(u v n)=%s | wrist %.1f arm=%s\n",
                         b.name.c_str(), sigma, t, std::string(p4ReadingName(reading)).c_str(),
                         inMetres ? " [m]" : "", eg.norm(), egBody.x(), egBody.y(), egBody.z(),
                         ee.norm(), arm(ee).c_str(), ew.norm(), arm(ew).c_str());
          }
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
      }
  for (const P4Reading reading : readings) {
    const Tally& tally = tallies[reading];
    const auto& err = tally.err;
    const auto& signedSeg = tally.signedSeg;
    const int runs = tally.runs, failures = tally.failures, wrongSide = tally.wrongSide;
    std::printf("\n### P4 reading: %s (GH rule %s, elbow rule %s, wrist rule %s)\n\n",
                std::string(p4ReadingName(reading)).c_str(),
                std::string(ghRuleName(base.gh)).c_str(),
                std::string(elbowRuleName(base.elbow)).c_str(),
                std::string(wristRuleName(base.wrist)).c_str());
    std::printf(
        "%d bodies × %zu noise levels × %d %s = %d runs; %d failed (%.1f %%); "
        "side wrong %d times\n\n",
        static_cast<int>(bodies.size()), noise.size(), transforms,
        simulate ? "simulated scans" : "rigid motions", runs, failures,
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
