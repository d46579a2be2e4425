// SPDX-License-Identifier: GPL-3.0-or-later
// The reproduction study of [PM18] Tables 6–7 (docs/reproduction.md): device volumes of the
// three variants against sampling, elbow range, clavicle range and R; a human workspace
// derived from the Seth et al. 2019 recordings and normative ranges of motion; P(0)/P(1)
// and the Fig. 13 plot. Prints markdown tables; every number in docs/reproduction.md is one.
//   build/bench/exofit_reproduction_study [--quick] [--plots DIR] [SHARED_DATA_DIR]
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "exofit/io/mocap_io.h"
#include "exofit/kinematics/batch_fk.h"
#include "exofit/kinematics/exoskeleton_model.h"
#include "exofit/workspace/analytical_workspace.h"
#include "exofit/workspace/concave_hull.h"
#include "exofit/workspace/fit_plot.h"
#include "exofit/workspace/fitting_index.h"
#include "exofit/workspace/low_discrepancy.h"

namespace {

using namespace exofit;
namespace fs = std::filesystem;
using kinematics::Variant;

double rad(double d) { return d * std::numbers::pi / 180.0; }
double deg(double r) { return r * 180.0 / std::numbers::pi; }
double m3(double mm3) { return mm3 * 1e-9; }

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

constexpr std::array<Variant, 3> kVariants{Variant::NoClavicle, Variant::CoronalClavicle,
                                           Variant::TransverseClavicle};
const std::map<Variant, double> kPaperVolume{{Variant::NoClavicle, 0.3137},
                                             {Variant::CoronalClavicle, 0.4123},
                                             {Variant::TransverseClavicle, 0.3936}};
const std::map<Variant, std::pair<double, double>> kPaperP{
    {Variant::NoClavicle, {0.70, 0.61}},
    {Variant::CoronalClavicle, {0.82, 0.55}},
    {Variant::TransverseClavicle, {0.82, 0.57}}};

std::string label(Variant v) {
  switch (v) {
    case Variant::NoClavicle:
      return "no clavicle";
    case Variant::CoronalClavicle:
      return "coronal clavicle";
    case Variant::TransverseClavicle:
      return "transverse clavicle";
  }
  return "";
}

kinematics::ExoskeletonModel withRange(Variant v, int joint, double minDeg, double maxDeg) {
  kinematics::ModelSpec spec = kinematics::table2Model(v).spec();
  spec.jointRanges[static_cast<size_t>(joint)] = {rad(minDeg), rad(maxDeg)};
  return *kinematics::ExoskeletonModel::create(spec);
}

struct Measured {
  double volume = 0.0, convex = 0.0, radius = 0.0, seconds = 0.0;
  long points = 0;
  int evaluations = 0;  // of the automatic R search
};

Measured hullOf(const Vertices& points, std::optional<double> radius = std::nullopt,
                int maxEvaluations = workspace::AutoRadiusOptions{}.maxEvaluations) {
  const auto t0 = std::chrono::steady_clock::now();
  workspace::HullOptions o{.alphaRadiusMm = radius, .surface = workspace::HullSurface::Skip};
  o.autoRadius.maxEvaluations = maxEvaluations;
  Result<workspace::Hull> h = workspace::computeConcaveHull(points, o);
  if (!h) {
    // Grid clouds can defeat the automatic R: reported as "no acceptable R" with the convex
    // hull (R = ∞) so the row still says something, not fatal.
    fmt::print(stderr, "hull failed ({} points): {}\n", points.rows(), h.error().message);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Result<workspace::Hull> convex = workspace::computeConcaveHull(
        points, {.alphaRadiusMm = 1e30, .surface = workspace::HullSurface::Skip});
    return {nan,
            convex ? m3(convex->convexHullVolumeMm3) : nan,
            nan,
            seconds(t0),
            static_cast<long>(points.rows()),
            maxEvaluations};
  }
  return {m3(h->volumeMm3), m3(h->convexHullVolumeMm3),       h->alphaRadiusMm,
          seconds(t0),      static_cast<long>(points.rows()), h->radiusEvaluations};
}

// "R auto" column text: the radius, or why there is none.
std::string radiusText(const Measured& h) {
  return std::isnan(h.radius) ? fmt::format("no acceptable R in {} evaluations", h.evaluations)
                              : fmt::format("{:.1f}", h.radius);
}
std::string volumeText(double v) { return std::isnan(v) ? "—" : fmt::format("{:.4f}", v); }

Vertices sweep(const kinematics::ExoskeletonModel& model, const workspace::SweepOptions& o,
               std::string* description = nullptr) {
  Result<workspace::AnalyticalWorkspace> w = workspace::computeAnalyticalWorkspace(model, o);
  if (!w) {
    fmt::print(stderr, "sweep failed: {}\n", w.error().message);
    std::exit(1);
  }
  if (description) *description = w->sampling;
  return std::move(w->cloud.points);
}

workspace::SweepOptions sobol(long n) {
  return {.sampling = workspace::SweepSampling::QuasiRandom, .samples = n};
}
workspace::SweepOptions grid(double stepDeg) {
  return {.sampling = workspace::SweepSampling::Grid, .gridStepRad = rad(stepDeg)};
}

// ---------------------------------------------------------------------------------------
// What the Seth et al. 2019 recordings say about the shoulder: the largest humeral elevation
// per task and how far the glenohumeral centre rises (as an angle about IJ in the coronal
// plane) at each elevation: the clavicle/scapula motion the coronal clavicle joint imitates.
struct ShoulderMeasurements {
  double abductionMaxDeg = 0.0;  // median over the ABD trials of each trial's largest elevation
  double flexionMaxDeg = 0.0;    // the same over the FLX trials
  double flexionPlaneDeg = 0.0;  // plane of elevation at the FLX peaks (0 lateral, 90 forward)
  double abductionPlaneDeg = 0.0;
  double ghAngleMinDeg = 0.0;         // lowest coronal angle of GH about IJ (depressed)
  std::vector<double> ghAngleMaxDeg;  // per 10° bin of elevation, the highest angle reached at
                                      // that elevation or below (cumulative)
  int trials = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

std::optional<ShoulderMeasurements> measureSeth(const fs::path& dir) {
  if (!fs::exists(dir)) return std::nullopt;
  ShoulderMeasurements s;
  std::vector<double> abd, flx, abdPlane, flxPlane;
  std::vector<double> binMax(19, -90.0);
  s.ghAngleMinDeg = 90.0;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".trc") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    Result<io::LoadedMocap> m = io::readMocap(f);
    if (!m) continue;
    const MarkerTrajectories& t = m->trajectories;
    const Eigen::Index gu = *findMarker(t, "gu"), el = *findMarker(t, "centelbow"),
                       ij = *findMarker(t, "ij");
    double peak = 0.0, peakPlane = 0.0;
    for (Eigen::Index i = 0; i < t.frameCount(); ++i) {
      // The files' thorax frame: +X anterior, +Y superior, +Z right (SOURCE.md).
      const Eigen::Vector3d g = t.position(i, gu), e = t.position(i, el), o = t.position(i, ij);
      const Eigen::Vector3d u = (e - g).normalized();
      const double elevation = deg(std::acos(std::clamp(-u.y(), -1.0, 1.0)));
      const double plane = deg(std::atan2(u.x(), u.z()));
      const Eigen::Vector3d r = g - o;
      const double coronal = deg(std::atan2(r.y(), r.z()));
      if (elevation > peak) {
        peak = elevation;
        peakPlane = plane;
      }
      const size_t bin = std::min<size_t>(18, static_cast<size_t>(elevation / 10.0));
      binMax[bin] = std::max(binMax[bin], coronal);
      s.ghAngleMinDeg = std::min(s.ghAngleMinDeg, coronal);
    }
    const std::string name = f.filename().string();
    if (name.starts_with("ABD")) abd.push_back(peak), abdPlane.push_back(peakPlane);
    if (name.starts_with("FLX")) flx.push_back(peak), flxPlane.push_back(peakPlane);
    ++s.trials;
  }
  s.abductionMaxDeg = median(abd);
  s.flexionMaxDeg = median(flx);
  s.abductionPlaneDeg = median(abdPlane);
  s.flexionPlaneDeg = median(flxPlane);
  double running = -90.0;
  for (double b : binMax) s.ghAngleMaxDeg.push_back(running = std::max(running, b));
  return s;
}

// The human arm as the same serial chain (the paper's subject: Table 2 lengths) limited by
// anatomical ranges of motion: humeral elevation below an envelope over the plane of
// elevation, the GH rise (γ1) below what the recordings reached at that elevation, axial
// rotation and elbow ranges from the norms.
struct HumanRom {
  double abductionMaxDeg = 150.0;       // plane 0° (measured)
  double flexionMaxDeg = 150.0;         // plane 90° (measured)
  double extensionMaxDeg = 60.0;        // plane −90°: AAOS norm (Greene & Heckman 1994)
  double horizontalFlexionDeg = 135.0;  // how far forward-medial the arm reaches at 90° elevation
  double crossBodyMaxDeg = 45.0;  // elevation reachable across the front of the body (plane 180°)
  double internalRotationDeg = 70.0;  // AAOS
  double externalRotationDeg = 90.0;  // AAOS
  double elbowMaxDeg = 145.0;         // AAOS 150; 145 as for the device
  double ghAngleMinDeg = -10.0;       // measured
  std::vector<double> ghAngleMaxDeg;  // measured, per 10° of elevation (empty: no GH motion)
};

// Piecewise-linear envelope of the largest humeral elevation over the plane of elevation.
double elevationLimitDeg(const HumanRom& r, double planeDeg) {
  const std::array<std::pair<double, double>, 7> knots{{{-180.0, r.crossBodyMaxDeg},
                                                        {-90.0, r.extensionMaxDeg},
                                                        {0.0, r.abductionMaxDeg},
                                                        {90.0, r.flexionMaxDeg},
                                                        {r.horizontalFlexionDeg, 90.0},
                                                        {180.0, r.crossBodyMaxDeg},
                                                        {180.0, r.crossBodyMaxDeg}}};
  for (size_t i = 0; i + 1 < knots.size(); ++i)
    if (planeDeg <= knots[i + 1].first) {
      const double t =
          (planeDeg - knots[i].first) / std::max(1e-9, knots[i + 1].first - knots[i].first);
      return knots[i].second + t * (knots[i + 1].second - knots[i].second);
    }
  return r.crossBodyMaxDeg;
}

struct HumanCloud {
  Vertices points;
  long sampled = 0;
  double internalSign = 1.0;  // +1 when γ4 > 0 turns the forearm medially (internal rotation)
};

HumanCloud humanWorkspace(const HumanRom& r, long samples) {
  const kinematics::ExoskeletonModel arm = kinematics::table2Model(Variant::CoronalClavicle);
  kinematics::ModelSpec doubled = arm.spec();
  doubled.dimensions.mMm *= 2.0;
  const kinematics::ExoskeletonModel arm2 = *kinematics::ExoskeletonModel::create(doubled);
  // Which sign of γ4 is internal rotation: with the elbow at 90° the forearm points forward;
  // internal rotation turns it medially (toward −x).
  kinematics::PoseList probe(2, kJointCount);
  probe << 0, 0, 0, 0, rad(90), 0, 0, 0, rad(30), rad(90);
  const Vertices p = kinematics::computeBatchFk(arm, probe);
  HumanCloud out;
  out.internalSign = p(1, 0) < p(0, 0) ? 1.0 : -1.0;
  const double rotMin = out.internalSign > 0 ? -r.externalRotationDeg : -r.internalRotationDeg;
  const double rotMax = out.internalSign > 0 ? r.internalRotationDeg : r.externalRotationDeg;
  const double g1Max = r.ghAngleMaxDeg.empty() ? 0.0 : r.ghAngleMaxDeg.back();
  const double g1Min = r.ghAngleMaxDeg.empty() ? 0.0 : r.ghAngleMinDeg;
  // The box of chain angles that holds every humerus direction (γ2 ∈ ±180°, γ3 ∈ ±90°).
  const std::array<std::pair<double, double>, kJointCount> box{
      {{g1Min, g1Max}, {-180.0, 180.0}, {-90.0, 90.0}, {rotMin, rotMax}, {0.0, r.elbowMaxDeg}}};
  const Eigen::MatrixXd u =
      workspace::quasiRandomPoints(workspace::QuasiRandomSequence::Sobol, samples, kJointCount);
  kinematics::PoseList poses(samples, kJointCount), straight(samples, kJointCount);
  for (int j = 0; j < kJointCount; ++j)
    poses.col(j) =
        (rad(box[j].first) + u.col(j).array() * rad(box[j].second - box[j].first)).matrix();
  straight = poses;
  straight.col(4).setZero();
  const Vertices wrist = kinematics::computeBatchFk(arm, poses);
  const Vertices a = kinematics::computeBatchFk(arm, straight),
                 b = kinematics::computeBatchFk(arm2, straight);
  const double m = arm.dimensions().mMm;
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < samples; ++i) {
    // Humerus direction from two straight-arm poses: P = GH + (d3 + m)·u.
    const Eigen::Vector3d h = (b.row(i) - a.row(i)).transpose() / m;
    const double elevation = deg(std::acos(std::clamp(-h.z(), -1.0, 1.0)));
    const double plane = deg(std::atan2(h.y(), h.x()));
    if (elevation > elevationLimitDeg(r, plane)) continue;
    if (!r.ghAngleMaxDeg.empty()) {
      const size_t bin =
          std::min<size_t>(r.ghAngleMaxDeg.size() - 1, static_cast<size_t>(elevation / 10.0));
      if (deg(poses(i, 0)) > r.ghAngleMaxDeg[bin]) continue;
    }
    kept.push_back(i);
  }
  out.points.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t k = 0; k < kept.size(); ++k)
    out.points.row(static_cast<Eigen::Index>(k)) = wrist.row(kept[k]);
  out.sampled = samples;
  return out;
}

// The paper's hull of `cloud` at each radius (one triangulation); the last radius should be
// kConvexR so the convex hull comes with it.
constexpr double kConvexR = 1e30;
std::vector<workspace::RadiusSample> atRadii(const Vertices& cloud, const std::vector<double>& r) {
  Result<std::vector<workspace::RadiusSample>> s = workspace::sweepHullRadius(cloud, r);
  if (!s) {
    fmt::print(stderr, "radius sweep failed: {}\n", s.error().message);
    std::exit(1);
  }
  return *s;
}

std::string cell(const workspace::RadiusSample& s) {
  return fmt::format("{:.4f}{}", m3(s.volumeMm3), s.topology.acceptable() ? "" : "*");
}
std::string radiusLabel(double r) {
  return r >= kConvexR ? "∞ (convex)" : fmt::format("{:.0f}", r);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string only;     // comma-separated section names; empty: all
  int humanModels = 4;  // how many of the human variants to build (the first is the reference)
  fs::path plots, data = fs::path(EXOFIT_SOURCE_DIR) / ".." / "shared" / "data";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0)
      quick = true;
    else if (std::strcmp(argv[i], "--plots") == 0 && i + 1 < argc)
      plots = argv[++i];
    else if (std::strcmp(argv[i], "--only") == 0 && i + 1 < argc)
      only = argv[++i];
    else if (std::strcmp(argv[i], "--human-models") == 0 && i + 1 < argc)
      humanModels = std::max(1, std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--help") == 0) {
      fmt::print(
          "exofit_reproduction_study [--quick] [--only SECTIONS] [--human-models N] [--plots DIR] "
          "[SHARED_DATA_DIR]\n"
          "  sections: sampling, elbow, clavicle, radius, match, human, fit (fit needs human)\n");
      return 0;
    } else
      data = argv[i];
  }
  auto wanted = [&](std::string_view name) {
    return only.empty() ||
           ("," + only + ",").find("," + std::string(name) + ",") != std::string::npos;
  };
  const auto tStudy = std::chrono::steady_clock::now();
  auto section = [&](std::string_view name) {
    fmt::print(stderr, "[{:.0f} s] {}\n", seconds(tStudy), name);
  };
  const long nMain = quick ? 100000 : 300000;
  // The automatic R on a grid cloud rarely succeeds (lattice slivers); cap its search so a
  // failing row costs a bounded number of boundary evaluations.
  const int gridEvaluations = 20;

  // 1. Device volumes against sampling ([PM18] Table 6).
  if (wanted("sampling")) {
    section("sampling");
    fmt::print(
        "## Device volumes against sampling (Table 2 dimensions, Table 4 ranges, elbow "
        "0–145°)\n\n");
    fmt::print(
        "| variant | sampling | points | R auto mm | concave m³ | convex m³ | paper m³ | time s "
        "|\n|---|---|---|---|---|---|---|---|\n");
    // The 10° grid (327 600 poses for a clavicle variant) costs minutes per row and its
    // automatic R fails anyway: full study only.
    std::vector<workspace::SweepOptions> samplings{grid(15.0), sobol(100000), sobol(300000)};
    if (!quick) samplings.insert(samplings.begin() + 1, grid(10.0));
    if (!quick) samplings.push_back(sobol(1000000));
    std::map<std::string, std::map<Variant, Measured>> bySampling;
    for (const workspace::SweepOptions& s : samplings)
      for (Variant v : kVariants) {
        std::string description;
        const Vertices cloud = sweep(kinematics::table2Model(v), s, &description);
        const bool isGrid = s.sampling == workspace::SweepSampling::Grid;
        const Measured h = isGrid ? hullOf(cloud, std::nullopt, gridEvaluations) : hullOf(cloud);
        // The grid's pose count differs between variants: key by the sampling rule alone.
        bySampling[description.substr(0, description.find(" ("))][v] = h;
        fmt::print("| {} | {} | {} | {} | {} | {:.4f} | {:.4f} | {:.1f} |\n", label(v), description,
                   h.points, radiusText(h), volumeText(h.volume), h.convex, kPaperVolume.at(v),
                   h.seconds);
        std::fflush(stdout);
      }
    fmt::print(
        "\n| sampling | coronal / none | transverse / none | (paper 1.314, 1.255) "
        "|\n|---|---|---|---|\n");
    for (const auto& [name, row] : bySampling)
      fmt::print(
          "| {} | {} | {} | |\n", name,
          volumeText(row.at(Variant::CoronalClavicle).volume / row.at(Variant::NoClavicle).volume),
          volumeText(row.at(Variant::TransverseClavicle).volume /
                     row.at(Variant::NoClavicle).volume));
  }

  // 2. Elbow range.
  if (wanted("elbow")) {
    section("elbow");
    fmt::print(
        "\n## Elbow range (Sobol {} poses)\n\n| elbow | variant | R auto mm | concave m³ | convex "
        "m³ "
        "|\n|---|---|---|---|---|\n",
        nMain);
    for (auto [lo, hi] :
         std::vector<std::pair<double, double>>{{0, 90}, {0, 120}, {0, 145}, {0, 160}, {-10, 145}})
      for (Variant v : kVariants) {
        workspace::SweepOptions o = sobol(nMain);
        o.elbowRangeRad = JointRange{rad(lo), rad(hi)};
        const Measured h = hullOf(sweep(kinematics::table2Model(v), o));
        fmt::print("| {:.0f}…{:.0f}° | {} | {} | {} | {:.4f} |\n", lo, hi, label(v), radiusText(h),
                   volumeText(h.volume), h.convex);
        std::fflush(stdout);
      }
  }

  // 3. Clavicle (SC) range.
  if (wanted("clavicle")) {
    section("clavicle");
    fmt::print(
        "\n## Clavicle range (Sobol {} poses, elbow 0–145°)\n\n| SC range | variant | R auto mm | "
        "concave m³ | convex m³ |\n|---|---|---|---|---|\n",
        nMain);
    for (auto [lo, hi] :
         std::vector<std::pair<double, double>>{{-5, 15}, {-5, 25}, {-10, 30}, {0, 40}})
      for (Variant v : {Variant::CoronalClavicle, Variant::TransverseClavicle}) {
        const Measured h = hullOf(sweep(withRange(v, 0, lo, hi), sobol(nMain)));
        fmt::print("| {:.0f}…{:.0f}° | {} | {} | {} | {:.4f} |\n", lo, hi, label(v), radiusText(h),
                   volumeText(h.volume), h.convex);
        std::fflush(stdout);
      }
  }

  // 4. One common R for the three devices (Table 4 ranges, elbow 0–145°).
  const std::vector<double> radii{40, 60, 80, 100, 120, 150, 200, 300, 500, kConvexR};
  std::map<Variant, Vertices> deviceCloud;
  for (Variant v : kVariants) deviceCloud[v] = sweep(kinematics::table2Model(v), sobol(nMain));
  std::map<Variant, std::vector<workspace::RadiusSample>> deviceAtR;
  if (wanted("radius")) {
    section("common R");
    fmt::print(
        "\n## One common R for the three devices (Sobol {} poses, elbow 0–145°; * = boundary "
        "not closed/manifold/one piece at that R)\n\n| R mm | no clavicle m³ | coronal m³ | "
        "transverse m³ | coronal / none | transverse / none |\n|---|---|---|---|---|---|\n",
        nMain);
    for (Variant v : kVariants) deviceAtR[v] = atRadii(deviceCloud[v], radii);
    for (size_t k = 0; k < radii.size(); ++k) {
      const double none = deviceAtR[Variant::NoClavicle][k].volumeMm3;
      fmt::print("| {} | {} | {} | {} | {:.3f} | {:.3f} |\n", radiusLabel(radii[k]),
                 cell(deviceAtR[Variant::NoClavicle][k]),
                 cell(deviceAtR[Variant::CoronalClavicle][k]),
                 cell(deviceAtR[Variant::TransverseClavicle][k]),
                 deviceAtR[Variant::CoronalClavicle][k].volumeMm3 / none,
                 deviceAtR[Variant::TransverseClavicle][k].volumeMm3 / none);
    }
    fmt::print("| paper | 0.3137 | 0.4123 | 0.3936 | 1.314 | 1.255 |\n");
    std::fflush(stdout);
  }

  // 5. Which elbow range, clavicle travel and common R match the paper's three rows together.
  if (wanted("match")) {
    section("match search");
    const std::vector<double> elbows{120, 145, 160};
    const std::vector<double> travels{20, 30, 40};  // SC −5…(−5 + travel)
    const std::vector<double> mr{60, 80, 100, 120, 150, 200, 300, kConvexR};
    struct Row {
      double elbow, travel, radius, none, coronal, transverse, score;
      bool acceptable;
    };
    std::vector<Row> rows;
    for (double e : elbows) {
      workspace::SweepOptions o = sobol(nMain);
      o.elbowRangeRad = JointRange{0.0, rad(e)};
      const auto none = atRadii(sweep(kinematics::table2Model(Variant::NoClavicle), o), mr);
      for (double t : travels) {
        const auto cor = atRadii(sweep(withRange(Variant::CoronalClavicle, 0, -5, -5 + t), o), mr);
        const auto tra =
            atRadii(sweep(withRange(Variant::TransverseClavicle, 0, -5, -5 + t), o), mr);
        for (size_t k = 0; k < mr.size(); ++k) {
          Row r{e,
                t,
                mr[k],
                m3(none[k].volumeMm3),
                m3(cor[k].volumeMm3),
                m3(tra[k].volumeMm3),
                0.0,
                none[k].topology.acceptable() && cor[k].topology.acceptable() &&
                    tra[k].topology.acceptable()};
          r.score = std::max({std::abs(r.none / 0.3137 - 1.0), std::abs(r.coronal / 0.4123 - 1.0),
                              std::abs(r.transverse / 0.3936 - 1.0)});
          rows.push_back(r);
        }
      }
      section(fmt::format("match search: elbow {} done", e));
    }
    std::sort(rows.begin(), rows.end(),
              [](const Row& a, const Row& b) { return a.score < b.score; });
    fmt::print(
        "\n## Elbow range × clavicle travel × common R against the paper's three volumes (Sobol "
        "{} poses; SC −5…(−5 + travel); {} combinations; the 12 closest, worst relative error "
        "over the three rows)\n\n| elbow max ° | SC travel ° | R mm | no clavicle m³ | coronal m³ "
        "| "
        "transverse m³ | worst error | all boundaries acceptable "
        "|\n|---|---|---|---|---|---|---|---|\n",
        nMain, rows.size());
    for (size_t i = 0; i < std::min<size_t>(12, rows.size()); ++i) {
      const Row& r = rows[i];
      fmt::print("| {:.0f} | {:.0f} | {} | {:.4f} | {:.4f} | {:.4f} | {:.1f} % | {} |\n", r.elbow,
                 r.travel, radiusLabel(r.radius), r.none, r.coronal, r.transverse, 100.0 * r.score,
                 r.acceptable ? "yes" : "no");
    }
    const auto best20 =
        std::find_if(rows.begin(), rows.end(), [](const Row& r) { return r.travel == 20; });
    if (best20 != rows.end())
      fmt::print(
          "\nClosest with Table 4's 20° travel: elbow 0…{:.0f}°, R {}: {:.4f} / {:.4f} / {:.4f} "
          "m³, worst error {:.1f} %.\n",
          best20->elbow, radiusLabel(best20->radius), best20->none, best20->coronal,
          best20->transverse, 100.0 * best20->score);
    std::fflush(stdout);
  }

  if (!wanted("human")) {
    section("done");
    return 0;
  }

  // 6. The human workspace.
  section("human");
  fmt::print("\n## Human workspace\n\n");
  const std::optional<ShoulderMeasurements> seth =
      measureSeth(data / "thoracoscapular-seth2019-trc");
  HumanRom rom;
  if (seth) {
    rom.abductionMaxDeg = seth->abductionMaxDeg;
    rom.flexionMaxDeg = seth->flexionMaxDeg;
    rom.ghAngleMinDeg = seth->ghAngleMinDeg;
    rom.ghAngleMaxDeg = seth->ghAngleMaxDeg;
    fmt::print(
        "Seth et al. 2019, {} trials: largest humeral elevation {:.1f}° in abduction (plane "
        "{:.0f}°), "
        "{:.1f}° in flexion (plane {:.0f}°); GH angle about IJ from {:.1f}°; highest GH angle per "
        "10° of elevation:",
        seth->trials, seth->abductionMaxDeg, seth->abductionPlaneDeg, seth->flexionMaxDeg,
        seth->flexionPlaneDeg, seth->ghAngleMinDeg);
    for (double a : seth->ghAngleMaxDeg) fmt::print(" {:.1f}", a);
    fmt::print("\n\n");
  } else {
    fmt::print(
        "(Seth et al. 2019 data not found: measured inputs replaced by 150°, no GH motion)\n\n");
  }
  const long nHuman = quick ? 400000 : 1500000;
  struct HumanCase {
    std::string name;
    HumanRom rom;
  };
  std::vector<HumanCase> humans{{"measured elevation + GH rise, AAOS rotation/extension", rom}};
  {
    HumanRom fixedGh = rom;
    fixedGh.ghAngleMaxDeg.clear();
    humans.push_back({"same, GH fixed (no clavicle/scapula motion)", fixedGh});
    HumanRom aaos = rom;
    aaos.abductionMaxDeg = aaos.flexionMaxDeg = 180.0;
    humans.push_back({"AAOS 180° elevation + measured GH rise", aaos});
    HumanRom small = rom;
    small.extensionMaxDeg = 45.0;
    small.internalRotationDeg = small.externalRotationDeg = 45.0;
    humans.push_back({"measured, extension and rotations 45°", small});
  }
  humans.resize(std::min(humans.size(), static_cast<size_t>(humanModels)));
  fmt::print(
      "| human model | sampled | kept | R auto mm | volume m³ | convex m³ "
      "|\n|---|---|---|---|---|---|\n");
  std::vector<Vertices> humanClouds;
  std::vector<std::optional<workspace::WorkspaceSolid>> humanSolids;  // automatic R
  const workspace::FitOptions autoFit;
  for (const HumanCase& c : humans) {
    HumanCloud h = humanWorkspace(c.rom, nHuman);
    Result<workspace::WorkspaceSolid> w = workspace::prepareWorkspace(h.points, autoFit);
    if (w)
      fmt::print("| {} | {} | {} | {:.1f}{} | {:.4f} | {:.4f} |\n", c.name, h.sampled,
                 h.points.rows(), w->hull.alphaRadiusMm, w->wrapped ? " (wrapped)" : "",
                 m3(w->volumeMm3()), m3(w->hull.convexHullVolumeMm3));
    else
      fmt::print("| {} | {} | {} | {} | — | — |\n", c.name, h.sampled, h.points.rows(),
                 w.error().message);
    std::fflush(stdout);
    humanClouds.push_back(std::move(h.points));
    humanSolids.push_back(w ? std::optional(std::move(*w)) : std::nullopt);
  }
  fmt::print(
      "\nPaper: 0.2756 m³ ([PM18] Table 6); [C19]: 0.350 m³ free, 0.223 m³ with "
      "protraction/retraction held at zero.\n");

  if (!wanted("fit") || !humanSolids.front()) {
    section("done");
    return 0;
  }

  // 7. P(k) ([PM18] Table 7, Fig. 13): automatic R per cloud, then one common R.
  section("fit");
  std::map<Variant, workspace::WorkspaceSolid> autoDevices;
  for (Variant v : kVariants) {
    Result<workspace::WorkspaceSolid> d = workspace::prepareWorkspace(deviceCloud[v], autoFit);
    if (!d) {
      fmt::print(stderr, "{}: {}\n", label(v), d.error().message);
      return 1;
    }
    autoDevices.emplace(v, std::move(*d));
  }
  std::vector<double> commonCandidates(radii.begin(), radii.end() - 1);
  double commonR = 0.0;
  const auto humanAtR = deviceAtR.empty() ? std::vector<workspace::RadiusSample>{}
                                          : atRadii(humanClouds.front(), commonCandidates);
  for (size_t k = 0; k < humanAtR.size() && commonR == 0.0; ++k)
    if (humanAtR[k].topology.acceptable() &&
        std::all_of(kVariants.begin(), kVariants.end(),
                    [&](Variant v) { return deviceAtR[v][k].topology.acceptable(); }))
      commonR = commonCandidates[k];
  struct FitSetting {
    std::string name;
    std::optional<double> radius;
  };
  std::vector<FitSetting> settings{{"automatic R per cloud", std::nullopt}};
  if (commonR > 0.0)
    settings.push_back({fmt::format("common R = {:.0f} mm (smallest of the list at which all four "
                                    "boundaries pass)",
                                    commonR),
                        commonR});
  else if (!deviceAtR.empty())
    fmt::print("\nNo R of the list passes the criterion for all four clouds.\n");
  std::vector<std::vector<workspace::FitCurve>> curvesBySetting;
  for (const FitSetting& setting : settings) {
    fmt::print(
        "\n## Fitting index, {} (human model 1, devices Sobol {} poses)\n\n| workspace | volume m³ "
        "| "
        "R mm | ∩ human m³ (exact) | ∩ columns m³ | P(0) | P(1) | paper ∩ m³ | paper P(0) | "
        "paper P(1) |\n|---|---|---|---|---|---|---|---|---|---|\n",
        setting.name, nMain);
    workspace::FitOptions fit;
    fit.hull.alphaRadiusMm = setting.radius;
    Result<workspace::WorkspaceSolid> human =
        setting.radius ? workspace::prepareWorkspace(humanClouds.front(), fit)
                       : Result<workspace::WorkspaceSolid>(*humanSolids.front());
    if (!human) {
      fmt::print(stderr, "human hull: {}\n", human.error().message);
      return 1;
    }
    fmt::print("| human model 1 | {:.4f} | {:.1f}{} | | | | | | | |\n", m3(human->volumeMm3()),
               human->hull.alphaRadiusMm, human->wrapped ? " (wrapped)" : "");
    const std::map<Variant, double> paperIntersection{{Variant::NoClavicle, 0.1931},
                                                      {Variant::CoronalClavicle, 0.2267},
                                                      {Variant::TransverseClavicle, 0.2264}};
    std::vector<workspace::FitCurve> curves;
    for (Variant v : kVariants) {
      Result<workspace::WorkspaceSolid> device =
          setting.radius ? workspace::prepareWorkspace(deviceCloud[v], fit)
                         : Result<workspace::WorkspaceSolid>(autoDevices.at(v));
      Result<workspace::WorkspaceFit> f =
          device ? workspace::fitWorkspaces(*human, *device, fit) : std::unexpected(device.error());
      if (!f) {
        fmt::print(stderr, "{}: {}\n", label(v), f.error().message);
        return 1;
      }
      fmt::print(
          "| {} | {:.4f} | {:.1f}{} | {:.4f} | {:.4f} | {:.3f} | {:.3f} | {:.4f} | {:.2f} | {:.2f} "
          "|\n",
          label(v), m3(f->index.deviceMm3), device->hull.alphaRadiusMm,
          device->wrapped ? " (wrapped)" : "", m3(f->index.intersectionMm3),
          m3(f->columnIntersectionMm3), f->index.p0(), f->index.p1(), paperIntersection.at(v),
          kPaperP.at(v).first, kPaperP.at(v).second);
      std::fflush(stdout);
      curves.push_back({label(v), f->index.p0(), f->index.p1()});
    }
    curvesBySetting.push_back(curves);
  }

  // 8. P(0)/P(1) against each human model (automatic R): how the human assumptions move them.
  section("fit per human model");
  fmt::print(
      "\n## P(0) / P(1) against each human model (automatic R per cloud)\n\n| human model | "
      "human m³ | no clavicle | coronal | transverse |\n|---|---|---|---|---|\n");
  {
    for (size_t h = 0; h < humans.size(); ++h) {
      if (!humanSolids[h]) {
        fmt::print("| {} | no hull | | | |\n", humans[h].name);
        continue;
      }
      const workspace::WorkspaceSolid& human = *humanSolids[h];
      fmt::print("| {} | {:.4f} |", humans[h].name, m3(human.volumeMm3()));
      for (Variant v : kVariants) {
        Result<workspace::WorkspaceFit> f =
            workspace::fitWorkspaces(human, autoDevices.at(v), autoFit);
        if (f)
          fmt::print(" {:.3f} / {:.3f} |", f->index.p0(), f->index.p1());
        else
          fmt::print(" {} |", f.error().message);
      }
      fmt::print("\n");
      std::fflush(stdout);
    }
    fmt::print("| paper | 0.2756 | 0.70 / 0.61 | 0.82 / 0.55 | 0.82 / 0.57 |\n");
  }

  if (!plots.empty()) {
    fs::create_directories(plots);
    std::vector<workspace::FitCurve> withPaper = curvesBySetting.front();
    for (Variant v : kVariants)
      withPaper.push_back({"[PM18] " + label(v), kPaperP.at(v).first, kPaperP.at(v).second});
    for (const char* ext : {"svg", "png"}) {
      const fs::path p = plots / fmt::format("reproduction_fig13.{}", ext);
      if (Status s = workspace::writeFitPlot(
              p, withPaper, {.title = "P(k): Table 2 devices vs human model, and [PM18]"});
          !s)
        fmt::print(stderr, "{}\n", s.error().message);
      if (curvesBySetting.size() > 1) {
        const fs::path q = plots / fmt::format("reproduction_fig13_common_r.{}", ext);
        if (Status s = workspace::writeFitPlot(
                q, curvesBySetting[1],
                {.title = fmt::format("P(k) at one common R = {:.0f} mm", commonR)});
            !s)
          fmt::print(stderr, "{}\n", s.error().message);
      }
    }
  }
  section("done");
  fmt::print("\nStudy time: {:.0f} s wall.\n", seconds(tStudy));
  return 0;
}
