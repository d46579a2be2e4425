// SPDX-License-Identifier: GPL-3.0-or-later
// Accuracy study of landmark detection (docs/accuracy.md): every body is detected after a random
// rigid motion (and a unit change) with surface noise, under each reading of the P4 rule and each
// set of landmark rules, and the errors against truth are summarised per landmark, joint centre,
// axis, segment length, t and back plate, for every noise level and over all of them.
//
//   exofit_landmark_accuracy [--makehuman DIR] [--pair SCAN TRUTH.json]...
//                            [--mannequins N [--resolution MM] [--first I]]
//                            [--makehuman-random N ASSETS_DIR [--first I]]
//                            [--transforms N] [--noise SIGMA_MM,...]
//                            [--sweep-noise SIGMA_MM,... [--sweep-bodies K]] [--seed N]
//                            [--simulate] [--spacing MM] [--arm-ring-step MM] [--threads N]
//                            [--verbose]
//                            [--records FILE.jsonl] [--summarize FILE.jsonl]...
//                            [--readings vertical,midpoint] [--rules spec,candidate,GH/ELBOW/WRIST]
//                            [--gh deltoid_midpoint|humerus_axis] [--elbow fold_line|axes_crossing]
//                            [--wrist section_centroid|forearm_axis] [--gh-depth F]
//                            [--debug DIR]
//                            [--save-scans DIR]
//
// Bodies: the MakeHuman posed samples (DIR/NAME.ply + NAME.json, truth = the rig's joints; P1 is
// compared with SC_skin_anterior and SC in the coronal plane only, see the data's SOURCE.md),
// exofit truth files (exofit mannequin / simulate-scan), and with --mannequins N the virtual
// subjects of part (a), built in memory by the mannequin library (what `exofit mannequin` runs):
// subject i has preset i mod 6, the side alternating (balanced within every preset), a pose drawn
// uniformly in the protocol range (abduction 30–40°, elbow 80–100°, internal rotation 0–20°) and
// the mannequin's shape variation seeded with i + 1. Nothing is written to disk.
// --makehuman-random N ASSETS_DIR builds N further MakeHuman bodies from the hm08 assets in memory
// (what `exofit subject --seed` builds): body i is randomMakeHumanOptions(i + 1), i.e. a random
// shape, age, race mix, arm proportions, side and scan pose (docs/makehuman.md lists the ranges),
// with the rig's truth.
// Scans: with --simulate each run is a scan made by the scan simulator (exofit simulate-scan's
// library: ray casting, TSDF fusion, holes, correlated depth noise σ, a random rigid frame; the
// head cropped on a fair coin per scan) and handed to the landmark stage in metres on another
// coin (the unit then inferred); without it, the body mesh itself after a random rigid
// motion with per-vertex noise along the normals. Every scan is detected under every rule set
// and P4 reading (the same scan for all of them). Without --rules the one rule set is the
// detector's default (humerus_axis/axes_crossing/forearm_axis) as changed by --gh, --elbow and
// --wrist; `--rules spec` is the paper's (deltoid_midpoint/fold_line/section_centroid).
// --gh-depth F places P4′ at F of the way from P6 to P5 under every rule set (default: the
// detector's, the paper's midpoint 0.5).
// --noise levels are run on every body, then --sweep-noise levels on the bodies numbered below
// --sweep-bodies.
// --records appends every run (errors and the signed per-run line) to a JSON-lines file;
// --summarize prints the tables of such files, so a long study can run in pieces (--first).
// --save-scans DIR writes each simulated scan (mm, before any unit change) and its truth there, as
// NAME_SCAN.ply and NAME_SCAN.truth.json, so one run can be repeated with `exofit landmarks`.
// --threads runs bodies in parallel; the scans and results do not depend on it.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "exofit/core/transform.h"
#include "exofit/io/mesh_io.h"
#include "exofit/io/truth_json.h"
#include "exofit/landmarks/detect_landmarks.h"
#include "exofit/landmarks/landmark_stage.h"
#include "exofit/mannequin/anthropometry.h"
#include "exofit/mannequin/makehuman_subject.h"
#include "exofit/mannequin/mannequin.h"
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
  std::optional<double> tMm;                      // upper-arm half-thickness (mannequins)
  SubjectTruth truth;                             // for the scan simulator (joints, frame, side)
};

// The truth after the body moved by `newFromOld` (mm).
Truth moved(const Truth& b, const Rigid3& newFromOld) {
  Truth t = b;
  t.mesh = Mesh{};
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

// A body with an exofit truth (mannequin, simulated scan): joints, landmarks, axes, t, back plate.
Truth fromSubjectTruth(std::string name, Mesh mesh, const SubjectTruth& truth) {
  Truth t;
  t.name = std::move(name);
  t.mesh = std::move(mesh);
  t.bodyFromMesh = truth.bodyFromMesh.linear();
  t.side = truth.side;
  t.truth = truth;
  t.points["GH"] = truth.joints.ghMm;
  t.points["elbow"] = truth.joints.elbowMm;
  t.points["wrist"] = truth.joints.wristMm;
  t.points["SC"] = truth.joints.scMm;
  for (const auto& [id, p] : truth.landmarksMm) t.points[std::string(landmarkName(id))] = p;
  if (const auto bp = truth.pointsMm.find("back_plate"); bp != truth.pointsMm.end())
    t.points["back plate"] = bp->second;
  // The spec's P4 (reading b) constructed on the mannequin's exact silhouette: how far the
  // construction itself is from GH on this body model, whatever the detector does.
  if (const auto p4b = truth.pointsMm.find("P4b_coronal"); p4b != truth.pointsMm.end())
    t.points["P4b exact"] = p4b->second;
  if (truth.axes) {
    t.axes["A1"] = truth.axes->a1.direction;
    t.axes["A2"] = truth.axes->a2.direction;
    t.axes["A3"] = truth.axes->a3.direction;
    t.axes["A4"] = truth.axes->a4.direction;
    t.axes["A5"] = truth.axes->a5.direction;
  }
  if (truth.dimensions) t.tMm = truth.dimensions->tMm;
  return t;
}

std::optional<Truth> exofitBody(const fs::path& scan, const fs::path& truthPath) {
  auto truth = io::readTruth(truthPath);
  io::MeshReadOptions read;
  if (truth) read.units = truth->meshUnit;
  read.requireManifold = false;
  auto loaded = io::readMesh(scan, read);
  if (!truth || !loaded) return std::nullopt;
  return fromSubjectTruth(scan.stem().string(), loaded->mesh, *truth);
}

// What virtual subject i of part (a) is: preset, side, pose and shape seed.
mannequin::MannequinOptions virtualSubject(int i, unsigned seed, double resolutionMm) {
  const auto presets = mannequin::presets();
  const auto& preset = presets[static_cast<std::size_t>(i) % presets.size()];
  mannequin::MannequinOptions o;
  o.body = *mannequin::presetAnthropometry(preset.name);
  o.side = ((i + i / static_cast<int>(presets.size())) % 2 == 0) ? Side::Right : Side::Left;
  std::mt19937_64 g(seed * 7919u + static_cast<unsigned>(i));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  o.pose.abductionRad = (30.0 + 10.0 * u(g)) * kDeg;
  o.pose.elbowFlexionRad = (80.0 + 20.0 * u(g)) * kDeg;
  o.pose.internalRotationRad = (20.0 * u(g)) * kDeg;
  o.resolutionMm = resolutionMm;
  o.seed = static_cast<std::uint64_t>(i) + 1u;
  o.subjectId = fmt::format("v{:02d}_{}_{}_{:.0f}_{:.0f}_{:.0f}", i, preset.name,
                            o.side == Side::Right ? "R" : "L", o.pose.abductionRad / kDeg,
                            o.pose.elbowFlexionRad / kDeg, o.pose.internalRotationRad / kDeg);
  return o;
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

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::ranges::sort(v);
  const double pos = q * (v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

// One set of landmark rules (P4′, P11, P8); by default the detector's.
struct RuleSet {
  GhRule gh = LandmarkOptions{}.gh;
  ElbowRule elbow = LandmarkOptions{}.elbow;
  WristRule wrist = LandmarkOptions{}.wrist;
};

std::string ruleSetName(const RuleSet& r) {
  return fmt::format("{}/{}/{}", ghRuleName(r.gh), elbowRuleName(r.elbow), wristRuleName(r.wrist));
}

// "spec", "candidate" or GH/ELBOW/WRIST rule names.
std::optional<RuleSet> parseRuleSet(const std::string& text) {
  if (text == "spec")
    return RuleSet{GhRule::DeltoidMidpoint, ElbowRule::FoldLine, WristRule::SectionCentroid};
  if (text == "candidate")
    return RuleSet{GhRule::HumerusAxis, ElbowRule::AxesCrossing, WristRule::ForearmAxis};
  const std::size_t a = text.find('/');
  const std::size_t b = a == std::string::npos ? a : text.find('/', a + 1);
  if (b == std::string::npos) return std::nullopt;
  const auto gh = parseGhRule(text.substr(0, a));
  const auto elbow = parseElbowRule(text.substr(a + 1, b - a - 1));
  const auto wrist = parseWristRule(text.substr(b + 1));
  if (!gh || !elbow || !wrist) return std::nullopt;
  return RuleSet{*gh, *elbow, *wrist};
}

// The outcome of one detection (one scan, one rule set, one P4 reading).
struct RunRecord {
  std::string rules;    // rule-set name, GH/ELBOW/WRIST
  std::string reading;  // P4 reading
  double sigma = 0.0;
  bool failed = false;
  bool wrongSide = false;
  bool cropped = false;                     // head cropped off the scan
  bool inMetres = false;                    // handed over in metres
  std::map<std::string, double> err;        // unsigned errors, mm or degrees
  std::map<std::string, double> signedSeg;  // d1, d3, d4, t: detected − truth, mm
  std::string line;                         // the signed per-run line (--verbose) or the error
};

struct Config {
  RuleSet rules;
  P4Reading reading = P4Reading::Vertical;
};

struct StudyOptions {
  std::vector<Config> configs;
  std::vector<double> noise{0.0, 1.0, 2.0};
  std::vector<double> sweepNoise;
  int sweepBodies = 1 << 30;
  int transforms = 3;
  unsigned seed = 1;
  bool simulate = false;
  double spacing = 2.0;
  double armRingStepMm = 0.0;  // the scan simulator's rings of views round the forearm (0: none)
  double ghDepthFraction = LandmarkOptions{}.ghDepthFraction;  // --gh-depth
  fs::path debugDir;
  fs::path saveDir;  // --save-scans: every simulated scan (mm) and its truth, to rerun one by hand
};

// Where a body comes from: loaded already, or virtual subject i or MakeHuman body i built on
// demand.
struct BodySource {
  std::optional<Truth> loaded = {};
  std::optional<mannequin::MannequinOptions> mannequin = {};
  std::optional<mannequin::MakeHumanSubjectOptions> makehuman = {};
  const mannequin::MakeHumanAssets* assets = nullptr;  // with `makehuman`
  int index = 0;  // sets the scan seeds and sweep membership: the subject number for mannequins
  bool sweep = false;  // this job runs the --sweep-noise levels (else the --noise levels)
};

// One detection's errors against truth `b` (scan frame, mm).
void score(const LandmarkResult& r, const Truth& b, RunRecord& rec) {
  auto& err = rec.err;
  const auto point = [&](const std::string& name, const Eigen::Vector3d& p) {
    if (b.points.contains(name)) err[name] = (p - b.points.at(name)).norm();
  };
  point("GH", r.joints.ghMm);
  point("elbow", r.joints.elbowMm);
  point("wrist", r.joints.wristMm);
  for (const auto& [id, l] : r.landmarks) point(std::string(landmarkName(id)), l.positionMm);
  // GH in the coronal plane and in depth; and the construction's own floor (truth only).
  {
    const Eigen::Vector3d dgh = b.bodyFromMesh * (r.joints.ghMm - b.points.at("GH"));
    err["GH (coronal)"] = std::hypot(dgh.x(), dgh.z());
    err["GH (depth)"] = std::abs(dgh.y());
    if (b.points.contains("P4b exact")) {
      const Eigen::Vector3d f = b.bodyFromMesh * (b.points.at("P4b exact") - b.points.at("GH"));
      err["GH floor: P4 (b) on the exact silhouette (coronal)"] = std::hypot(f.x(), f.z());
    }
  }
  // SC in the coronal plane (the rig SC lies deep; the depth along A1 does not matter).
  const Eigen::Vector3d dsc = b.bodyFromMesh * (r.joints.scMm - b.points.at("SC"));
  err["SC (coronal)"] = std::hypot(dsc.x(), dsc.z());
  const auto axis = [&](const std::string& name, const Eigen::Vector3d& d) {
    if (b.axes.contains(name)) err[name + " (deg)"] = angleBetweenLines(d, b.axes.at(name)) / kDeg;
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
  rec.signedSeg["d1"] =
      coronal(r.joints.ghMm - r.joints.scMm) - coronal(b.points.at("GH") - b.points.at("SC"));
  rec.signedSeg["d3"] =
      (r.joints.elbowMm - r.joints.ghMm).norm() - (b.points.at("elbow") - b.points.at("GH")).norm();
  rec.signedSeg["d4"] = (r.joints.wristMm - r.joints.elbowMm).norm() -
                        (b.points.at("wrist") - b.points.at("elbow")).norm();
  if (r.parameterMeasures) {
    if (b.tMm) rec.signedSeg["t"] = r.parameterMeasures->upperArmHalfThicknessMm - *b.tMm;
    if (b.points.contains("back plate")) {
      const Eigen::Vector3d d = r.parameterMeasures->backPlateMm - b.points.at("back plate");
      err["back plate"] = d.norm();
      rec.signedSeg["back plate y (anterior)"] = (b.bodyFromMesh * d).y();
    }
  }
}

// Every scan of one body under every configuration.
std::vector<RunRecord> runBody(const BodySource& src, const StudyOptions& so,
                               const std::vector<Config>& configs, std::string& progressName) {
  std::vector<RunRecord> out;
  // A body that could not be built: one failed record per configuration.
  const auto failedBody = [&](const std::string& line) {
    RunRecord rec;
    rec.failed = true;
    rec.sigma = so.noise.empty() ? 0.0 : so.noise.front();
    rec.line = line;
    for (const Config& c : configs) {
      rec.rules = ruleSetName(c.rules);
      rec.reading = p4ReadingName(c.reading);
      out.push_back(rec);
    }
    return out;
  };
  Truth body;
  if (src.loaded) {
    body = *src.loaded;
  } else if (src.makehuman) {
    auto made = mannequin::buildMakeHumanSubject(*src.assets, *src.makehuman);
    if (!made)
      return failedBody(fmt::format("{}: MakeHuman body failed: {}", src.makehuman->subjectId,
                                    made.error().message));
    body = fromSubjectTruth(src.makehuman->subjectId, std::move(made->mesh), made->truth);
  } else {
    auto made = mannequin::makeMannequin(*src.mannequin);
    if (!made)
      return failedBody(
          fmt::format("{}: mannequin failed: {}", src.mannequin->subjectId, made.error().message));
    body = fromSubjectTruth(src.mannequin->subjectId, std::move(made->mesh), made->truth);
  }
  progressName = body.name;
  const std::vector<double>& levels = src.sweep ? so.sweepNoise : so.noise;
  // Scan numbers depend on the body's index only, so a run split with --first gives the same scans.
  int scanIndex =
      src.index * so.transforms * static_cast<int>(so.noise.size() + so.sweepNoise.size()) +
      (src.sweep ? so.transforms * static_cast<int>(so.noise.size()) : 0);
  for (double sigma : levels)
    for (int t = 0; t < so.transforms; ++t, ++scanIndex) {
      Mesh scan;
      Truth b;
      // Head crop and metres each on a fair coin of the scan's seed, independent of preset, side
      // and pose.
      std::mt19937 coin(so.seed * 7717u + static_cast<unsigned>(scanIndex));
      const bool cropped = so.simulate && std::bernoulli_distribution(0.5)(coin);
      const bool inMetres = so.simulate && std::bernoulli_distribution(0.5)(coin);
      std::string failure;
      if (so.simulate) {
        mannequin::ScanSimulatorOptions sim;
        sim.noiseMm = sigma;
        sim.spacingMm = so.spacing;
        sim.armRingStepMm = so.armRingStepMm;
        sim.seed = so.seed * 1000u + static_cast<unsigned>(scanIndex);
        if (cropped) sim.crop = {mannequin::CropRegion::Head};
        const auto simulated = mannequin::simulateScan(body.mesh, body.truth, sim);
        if (!simulated) {
          failure = "scan simulation failed: " + simulated.error().message;
        } else {
          scan = simulated->mesh;
          b = moved(body, simulated->scanFromInput);
          if (!so.saveDir.empty()) {
            const std::string stem = fmt::format("{}_{}", body.name, scanIndex);
            std::error_code ec;
            fs::create_directories(so.saveDir, ec);
            const Status ws = io::writeMesh(so.saveDir / (stem + ".ply"), scan);
            const Status wt = io::writeTruth(so.saveDir / (stem + ".truth.json"), simulated->truth);
            if (!ws || !wt)
              std::fprintf(stderr, "--save-scans: cannot write %s in %s\n", stem.c_str(),
                           so.saveDir.c_str());
          }
        }
      } else {
        std::mt19937 g(so.seed * 1000u + static_cast<unsigned>(scanIndex));
        std::normal_distribution<double> n;
        Eigen::Quaterniond q(n(g), n(g), n(g), n(g));
        q.normalize();
        const Rigid3 motion =
            makeRigid(q.toRotationMatrix(), Eigen::Vector3d(n(g), n(g), n(g)) * 700.0);
        scan = transformMesh(motion, withNoise(body.mesh, sigma, g));
        b = moved(body, motion);
      }
      if (inMetres) scan.vertices /= 1000.0;
      const std::string tag = fmt::format("{} σ={:.1f} #{}{}{}", body.name, sigma, scanIndex,
                                          inMetres ? " [m]" : "", cropped ? " [head cropped]" : "");
      for (std::size_t c = 0; c < configs.size(); ++c) {
        RunRecord rec;
        const Config& cfg = configs[c];
        rec.rules = ruleSetName(cfg.rules);
        rec.reading = p4ReadingName(cfg.reading);
        rec.sigma = sigma;
        rec.cropped = cropped;
        rec.inMetres = inMetres;
        const std::string cfgName =
            fmt::format("{} {}", ruleSetName(cfg.rules), p4ReadingName(cfg.reading));
        if (!failure.empty()) {
          rec.failed = true;
          rec.line = fmt::format("{} ({}): {}", tag, cfgName, failure);
          out.push_back(std::move(rec));
          continue;
        }
        landmarks::LandmarkStageOptions options;
        options.detection.gh = cfg.rules.gh;
        options.detection.elbow = cfg.rules.elbow;
        options.detection.wrist = cfg.rules.wrist;
        options.detection.p4 = cfg.reading;
        options.detection.ghDepthFraction = so.ghDepthFraction;
        if (!so.debugDir.empty()) {
          options.pictures = landmarks::DebugPictures::Files;
          options.debugDir =
              so.debugDir / fmt::format("{}_{}_{}", b.name, scanIndex, p4ReadingName(cfg.reading));
        }
        const auto found = landmarks::runLandmarkStage(scan, options);
        if (!found) {
          rec.failed = true;
          rec.line = fmt::format("{} ({}): FAILED {}", tag, cfgName, found.error().message);
          out.push_back(std::move(rec));
          continue;
        }
        const LandmarkResult& r = found->result;
        rec.wrongSide = r.frame.side != b.side;
        score(r, b, rec);
        // Signed errors: GH in the body frame (x = subject's right, y anterior, z up), elbow and
        // wrist in the arm's frame: u along GH → elbow, v toward the forearm in the shoulder
        // rotation plane, n along the elbow axis.
        const Eigen::Vector3d u = (b.points.at("elbow") - b.points.at("GH")).normalized();
        const Eigen::Vector3d n = u.cross(b.points.at("wrist") - b.points.at("elbow")).normalized();
        const Eigen::Vector3d v = n.cross(u);
        const auto arm = [&](const Eigen::Vector3d& e) {
          return fmt::format("({:+.1f} {:+.1f} {:+.1f})", e.dot(u), e.dot(v), e.dot(n));
        };
        const Eigen::Vector3d eg = r.joints.ghMm - b.points.at("GH"),
                              ee = r.joints.elbowMm - b.points.at("elbow"),
                              ew = r.joints.wristMm - b.points.at("wrist");
        const Eigen::Vector3d egBody = b.bodyFromMesh * eg;
        rec.line = fmt::format(
            "{} ({}){}: GH {:.1f} body(x y z)=({:+.1f} {:+.1f} {:+.1f}) | elbow {:.1f} arm(u v "
            "n)={} | wrist {:.1f} arm={} | A3 {:.1f}°",
            tag, cfgName, rec.wrongSide ? " WRONG SIDE" : "", eg.norm(), egBody.x(), egBody.y(),
            egBody.z(), ee.norm(), arm(ee), ew.norm(), arm(ew),
            rec.err.contains("A3 (deg)") ? rec.err.at("A3 (deg)") : NAN);
        out.push_back(std::move(rec));
      }
    }
  return out;
}

void printTables(const std::vector<const RunRecord*>& recs, const std::string& title,
                 const std::string& what) {
  std::map<std::string, std::vector<double>> err, seg;
  int failures = 0, wrongSide = 0, cropped = 0, metres = 0;
  for (const RunRecord* r : recs) {
    cropped += r->cropped;
    metres += r->inMetres;
    if (r->failed) {
      ++failures;
      continue;
    }
    if (r->wrongSide) ++wrongSide;
    for (const auto& [k, v] : r->err) err[k].push_back(v);
    for (const auto& [k, v] : r->signedSeg) seg[k].push_back(v);
  }
  std::printf(
      "\n### %s\n\n%s: %zu runs (%d head-cropped, %d in metres); %d failed (%.1f %%); side "
      "wrong %d times\n\n",
      title.c_str(), what.c_str(), recs.size(), cropped, metres, failures,
      100.0 * failures / std::max<std::size_t>(recs.size(), 1), wrongSide);
  std::printf("| quantity | n | median | p95 | max |\n|---|---|---|---|---|\n");
  for (const auto& [name, v] : err)
    std::printf("| %s | %zu | %.1f | %.1f | %.1f |\n", name.c_str(), v.size(), quantile(v, 0.5),
                quantile(v, 0.95), quantile(v, 1.0));
  std::printf(
      "\n| signed error (detected − truth) | n | mean mm | 95 %% CI of the mean | inside ±5 mm "
      "(ISO 20685-1) |\n|---|---|---|---|---|\n");
  for (const auto& [name, v] : seg) {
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

// The (rules, P4 reading) configurations of a run in first-seen order, and its noise levels
// ascending.
struct ConfigsAndLevels {
  std::vector<std::pair<std::string, std::string>> configs;
  std::vector<double> levels;
};

ConfigsAndLevels configsAndLevels(const std::vector<RunRecord>& all) {
  ConfigsAndLevels out;
  for (const RunRecord& r : all) {
    if (std::ranges::find(out.configs, std::pair{r.rules, r.reading}) == out.configs.end())
      out.configs.emplace_back(r.rules, r.reading);
    if (std::ranges::find(out.levels, r.sigma) == out.levels.end()) out.levels.push_back(r.sigma);
  }
  std::ranges::sort(out.levels);
  return out;
}

// One line per configuration and noise level: the figures the targets name.
void printSweep(const std::vector<RunRecord>& all) {
  const auto [configs, levels] = configsAndLevels(all);
  std::printf(
      "\n### By noise level\n\n| rules | P4 | σ mm | runs | failed | side wrong | GH median / "
      "p95 | elbow median / p95 | wrist median / p95 | A3 median ° |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [rules, reading] : configs)
    for (double sigma : levels) {
      std::map<std::string, std::vector<double>> err;
      int runs = 0, failed = 0, wrong = 0;
      for (const RunRecord& r : all) {
        if (r.rules != rules || r.reading != reading || r.sigma != sigma) continue;
        ++runs;
        if (r.failed) {
          ++failed;
          continue;
        }
        if (r.wrongSide) ++wrong;
        for (const auto& [k, v] : r.err) err[k].push_back(v);
      }
      if (runs == 0) continue;
      const auto mp = [&](const std::string& k) {
        return fmt::format("{:.1f} / {:.1f}", quantile(err[k], 0.5), quantile(err[k], 0.95));
      };
      std::printf("| %s | %s | %.1f | %d | %d | %d | %s | %s | %s | %.1f |\n", rules.c_str(),
                  reading.c_str(), sigma, runs, failed, wrong, mp("GH").c_str(),
                  mp("elbow").c_str(), mp("wrist").c_str(), quantile(err["A3 (deg)"], 0.5));
    }
}

// Every table: per configuration, per noise level and over all levels, then the sweep.
void printAll(const std::vector<RunRecord>& all, const std::string& what) {
  const auto [configs, levels] = configsAndLevels(all);
  for (const auto& [rules, reading] : configs) {
    const std::string cfg = fmt::format("rules {}, P4 reading {}", rules, reading);
    for (double sigma : levels) {
      std::vector<const RunRecord*> recs;
      for (const RunRecord& r : all)
        if (r.rules == rules && r.reading == reading && r.sigma == sigma) recs.push_back(&r);
      if (!recs.empty()) printTables(recs, fmt::format("{}; σ = {:.1f} mm", cfg, sigma), what);
    }
    if (levels.size() > 1) {
      std::vector<const RunRecord*> recs;
      for (const RunRecord& r : all)
        if (r.rules == rules && r.reading == reading) recs.push_back(&r);
      printTables(recs, fmt::format("{}; all noise levels", cfg), what);
    }
  }
  printSweep(all);
}

nlohmann::json recordJson(const RunRecord& r) {
  return {{"rules", r.rules},     {"reading", r.reading},      {"sigma", r.sigma},
          {"failed", r.failed},   {"wrong_side", r.wrongSide}, {"err", r.err},
          {"cropped", r.cropped}, {"metres", r.inMetres},      {"signed", r.signedSeg},
          {"line", r.line}};
}

RunRecord recordFrom(const nlohmann::json& j) {
  RunRecord r;
  r.rules = j.at("rules").get<std::string>();
  r.reading = j.at("reading").get<std::string>();
  r.sigma = j.at("sigma").get<double>();
  r.failed = j.at("failed").get<bool>();
  r.wrongSide = j.at("wrong_side").get<bool>();
  r.cropped = j.value("cropped", false);
  r.inMetres = j.value("metres", false);
  r.err = j.at("err").get<std::map<std::string, double>>();
  r.signedSeg = j.at("signed").get<std::map<std::string, double>>();
  r.line = j.at("line").get<std::string>();
  return r;
}

std::vector<double> parseList(const std::string& s) {
  std::vector<double> out;
  for (std::size_t p = 0; p < s.size();) {
    const std::size_t q = s.find(',', p);
    out.push_back(std::stod(s.substr(p, q - p)));
    p = q == std::string::npos ? s.size() : q + 1;
  }
  return out;
}

std::vector<std::string> splitCommas(const std::string& s) {
  std::vector<std::string> out;
  for (std::size_t p = 0; p < s.size();) {
    const std::size_t q = s.find(',', p);
    out.push_back(s.substr(p, q - p));
    p = q == std::string::npos ? s.size() : q + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<BodySource> bodies;
  StudyOptions so;
  bool verbose = false;
  fs::path recordsPath;                  // every run appended as one JSON line
  std::vector<fs::path> summarizePaths;  // print the tables of earlier --records files
  int mannequins = 0, first = 0, threads = 1;
  int makehumanRandom = 0;  // --makehuman-random N ASSETS_DIR
  fs::path makehumanAssetsDir;
  std::optional<mannequin::MakeHumanAssets> makehumanAssets;
  double resolution = 2.0;
  std::vector<P4Reading> readings{P4Reading::Vertical, P4Reading::Midpoint};
  RuleSet base;
  std::vector<RuleSet> ruleSets;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--makehuman" && i + 1 < argc) {
      for (auto& b : makehumanBodies(argv[++i]))
        bodies.push_back({.loaded = std::move(b), .index = static_cast<int>(bodies.size())});
    } else if (k == "--pair" && i + 2 < argc) {
      if (auto b = exofitBody(argv[i + 1], argv[i + 2])) {
        bodies.push_back({.loaded = std::move(*b), .index = static_cast<int>(bodies.size())});
      } else {
        std::fprintf(stderr, "--pair %s %s: cannot read the scan or its truth\n", argv[i + 1],
                     argv[i + 2]);
        return 3;
      }
      i += 2;
    } else if (k == "--makehuman-random" && i + 2 < argc) {
      makehumanRandom = std::atoi(argv[++i]);
      makehumanAssetsDir = argv[++i];
    } else if (k == "--mannequins" && i + 1 < argc) {
      mannequins = std::atoi(argv[++i]);
    } else if (k == "--records" && i + 1 < argc) {
      recordsPath = argv[++i];
    } else if (k == "--summarize" && i + 1 < argc) {
      summarizePaths.emplace_back(argv[++i]);
    } else if (k == "--first" && i + 1 < argc) {
      first = std::atoi(argv[++i]);
    } else if (k == "--resolution" && i + 1 < argc) {
      resolution = std::atof(argv[++i]);
    } else if (k == "--threads" && i + 1 < argc) {
      threads = std::max(1, std::atoi(argv[++i]));
    } else if (k == "--transforms" && i + 1 < argc) {
      so.transforms = std::atoi(argv[++i]);
    } else if (k == "--simulate") {
      so.simulate = true;
    } else if (k == "--verbose") {
      verbose = true;
    } else if (k == "--spacing" && i + 1 < argc) {
      so.spacing = std::atof(argv[++i]);
    } else if (k == "--arm-ring-step" && i + 1 < argc) {
      so.armRingStepMm = std::atof(argv[++i]);
    } else if (k == "--readings" && i + 1 < argc) {
      readings.clear();
      for (const std::string& s : splitCommas(argv[++i])) {
        const auto r = parseP4Reading(s);
        if (!r) {
          std::fprintf(stderr, "--readings: vertical or midpoint\n");
          return 2;
        }
        readings.push_back(*r);
      }
    } else if (k == "--rules" && i + 1 < argc) {
      for (const std::string& s : splitCommas(argv[++i])) {
        const auto r = parseRuleSet(s);
        if (!r) {
          std::fprintf(stderr,
                       "--rules: spec, candidate or GH/ELBOW/WRIST rule names, e.g. "
                       "humerus_axis/axes_crossing/section_centroid\n");
          return 2;
        }
        ruleSets.push_back(*r);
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
    } else if (k == "--gh-depth" && i + 1 < argc) {
      so.ghDepthFraction = std::atof(argv[++i]);
      if (!(so.ghDepthFraction >= 0.0 && so.ghDepthFraction <= 1.0)) {
        std::fprintf(stderr, "--gh-depth: a fraction from P6 (0) to P5 (1)\n");
        return 2;
      }
    } else if (k == "--save-scans" && i + 1 < argc) {
      so.saveDir = argv[++i];
    } else if (k == "--debug" && i + 1 < argc) {
      so.debugDir = argv[++i];
    } else if (k == "--seed" && i + 1 < argc) {
      so.seed = static_cast<unsigned>(std::atoi(argv[++i]));
    } else if (k == "--noise" && i + 1 < argc) {
      so.noise = parseList(argv[++i]);
    } else if (k == "--sweep-noise" && i + 1 < argc) {
      so.sweepNoise = parseList(argv[++i]);
    } else if (k == "--sweep-bodies" && i + 1 < argc) {
      so.sweepBodies = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "unknown or incomplete option %s\n", k.c_str());
      return 2;
    }
  }
  if (!(resolution >= mannequin::kMinResolutionMm && resolution <= mannequin::kMaxResolutionMm)) {
    std::fprintf(stderr, "--resolution: 0.5–3 mm\n");
    return 2;
  }
  if (!summarizePaths.empty()) {
    std::vector<RunRecord> all;
    for (const fs::path& path : summarizePaths) {
      std::ifstream in(path);
      if (!in) {
        std::fprintf(stderr, "--summarize %s: cannot read it\n", path.c_str());
        return 3;
      }
      for (std::string line; std::getline(in, line);)
        if (!line.empty()) all.push_back(recordFrom(nlohmann::json::parse(line)));
    }
    printAll(all, fmt::format("{} records", all.size()));
    return 0;
  }
  for (int i = first; i < first + mannequins; ++i)
    bodies.push_back({.mannequin = virtualSubject(i, so.seed, resolution), .index = i});
  if (makehumanRandom > 0) {
    auto loaded = mannequin::loadMakeHumanAssets(makehumanAssetsDir);
    if (!loaded) {
      std::fprintf(stderr, "--makehuman-random: %s\n", loaded.error().message.c_str());
      return 3;
    }
    makehumanAssets = std::move(*loaded);
    for (int i = first; i < first + makehumanRandom; ++i) {
      mannequin::MakeHumanSubjectOptions o =
          mannequin::randomMakeHumanOptions(static_cast<std::uint64_t>(i) + 1u);
      const mannequin::ArmPose& pose = *o.pose;
      o.subjectId =
          fmt::format("mh{:02d}_{}_{}_{:.0f}_{:.0f}_{:.0f}", i, o.macros.gender < 0.5 ? "f" : "m",
                      o.side == Side::Right ? "R" : "L", pose.abductionRad / kDeg,
                      pose.elbowFlexionRad / kDeg, pose.internalRotationRad / kDeg);
      bodies.push_back({.makehuman = std::move(o), .assets = &*makehumanAssets, .index = i});
    }
  }
  if (bodies.empty()) {
    std::fprintf(stderr,
                 "no bodies (give --makehuman DIR, --pair SCAN TRUTH, --mannequins N or "
                 "--makehuman-random N ASSETS_DIR)\n");
    return 2;
  }
  // The sweep levels run after every body's --noise levels (a study stopped early then has the
  // main figures for all bodies).
  for (std::size_t i = 0, n = bodies.size(); i < n; ++i)
    if (bodies[i].index < so.sweepBodies && !so.sweepNoise.empty()) {
      BodySource again = bodies[i];
      again.sweep = true;
      bodies.push_back(std::move(again));
    }
  if (ruleSets.empty()) ruleSets.push_back(base);
  for (const RuleSet& r : ruleSets)
    for (const P4Reading p : readings) so.configs.push_back({r, p});

  // Bodies run in parallel (--threads); the scans depend on the body, not on the thread.
  std::vector<std::vector<RunRecord>> perBody(bodies.size());
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex printMutex;
  std::ofstream records;
  if (!recordsPath.empty()) {
    records.open(recordsPath, std::ios::app);
    if (!records) {
      std::fprintf(stderr, "--records %s: cannot open it for appending\n", recordsPath.c_str());
      return 3;
    }
  }
  const auto started = std::chrono::steady_clock::now();
  const auto worker = [&] {
    for (std::size_t i; (i = next++) < bodies.size();) {
      std::string name;
      perBody[i] = runBody(bodies[i], so, so.configs, name);
      const std::lock_guard lock(printMutex);
      for (const RunRecord& r : perBody[i]) {
        if (verbose || r.failed) std::fprintf(stderr, "%s\n", r.line.c_str());
        if (records) records << recordJson(r).dump() << '\n';
      }
      records.flush();
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      std::fprintf(stderr, "[%d/%zu jobs, %.0f s] %s\n", ++done, bodies.size(), s, name.c_str());
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min<int>(threads, static_cast<int>(bodies.size())); ++t)
    pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  std::vector<RunRecord> all;
  for (auto& v : perBody)
    for (auto& r : v) all.push_back(std::move(r));
  printAll(all,
           fmt::format("{} bodies, {} {} per noise level",
                       std::ranges::count_if(bodies, [](const BodySource& b) { return !b.sweep; }),
                       so.transforms, so.simulate ? "simulated scans" : "motions"));
  std::fprintf(stderr, "%.0f s\n",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  return 0;
}
