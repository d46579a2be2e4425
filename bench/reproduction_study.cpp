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
};

Measured hullOf(const Vertices& points, std::optional<double> radius = std::nullopt) {
  const auto t0 = std::chrono::steady_clock::now();
  Result<workspace::Hull> h = workspace::computeConcaveHull(
      points, {.alphaRadiusMm = radius, .surface = workspace::HullSurface::Skip});
  if (!h) {
    // Reported as NaN in the tables (grid clouds can defeat the automatic R), not fatal.
    fmt::print(stderr, "hull failed ({} points): {}\n", points.rows(), h.error().message);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan, seconds(t0), static_cast<long>(points.rows())};
  }
  return {m3(h->volumeMm3), m3(h->convexHullVolumeMm3), h->alphaRadiusMm, seconds(t0),
          static_cast<long>(points.rows())};
}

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

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  fs::path plots, data = fs::path(EXOFIT_SOURCE_DIR) / ".." / "shared" / "data";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0)
      quick = true;
    else if (std::strcmp(argv[i], "--plots") == 0 && i + 1 < argc)
      plots = argv[++i];
    else
      data = argv[i];
  }
  const long nMain = quick ? 100000 : 300000;

  // 1. Device volumes against sampling ([PM18] Table 6).
  fmt::print(
      "## Device volumes against sampling (Table 2 dimensions, Table 4 ranges, elbow 0–145°)\n\n");
  fmt::print(
      "| variant | sampling | points | R auto mm | concave m³ | convex m³ | paper m³ | time s "
      "|\n|---|---|---|---|---|---|---|---|\n");
  std::vector<workspace::SweepOptions> samplings{grid(15.0), grid(10.0), sobol(100000),
                                                 sobol(300000)};
  if (!quick) samplings.push_back(sobol(1000000));
  std::map<std::string, std::map<Variant, Measured>> bySampling;
  for (const workspace::SweepOptions& s : samplings)
    for (Variant v : kVariants) {
      std::string description;
      const Vertices cloud = sweep(kinematics::table2Model(v), s, &description);
      const Measured h = hullOf(cloud);
      // The grid's pose count differs between variants: key by the sampling rule alone.
      bySampling[description.substr(0, description.find(" ("))][v] = h;
      fmt::print("| {} | {} | {} | {:.1f} | {:.4f} | {:.4f} | {:.4f} | {:.1f} |\n", label(v),
                 description, h.points, h.radius, h.volume, h.convex, kPaperVolume.at(v),
                 h.seconds);
      std::fflush(stdout);
    }
  fmt::print(
      "\n| sampling | coronal / none | transverse / none | (paper 1.314, 1.255) "
      "|\n|---|---|---|---|\n");
  for (const auto& [name, row] : bySampling)
    fmt::print("| {} | {:.3f} | {:.3f} | |\n", name,
               row.at(Variant::CoronalClavicle).volume / row.at(Variant::NoClavicle).volume,
               row.at(Variant::TransverseClavicle).volume / row.at(Variant::NoClavicle).volume);

  // 2. Elbow range.
  fmt::print(
      "\n## Elbow range (Sobol {} poses)\n\n| elbow | variant | concave m³ | convex m³ "
      "|\n|---|---|---|---|\n",
      nMain);
  for (auto [lo, hi] :
       std::vector<std::pair<double, double>>{{0, 90}, {0, 120}, {0, 145}, {0, 160}, {-10, 145}})
    for (Variant v : kVariants) {
      workspace::SweepOptions o = sobol(nMain);
      o.elbowRangeRad = JointRange{rad(lo), rad(hi)};
      const Measured h = hullOf(sweep(kinematics::table2Model(v), o));
      fmt::print("| {:.0f}…{:.0f}° | {} | {:.4f} | {:.4f} |\n", lo, hi, label(v), h.volume,
                 h.convex);
      std::fflush(stdout);
    }

  // 3. Clavicle (SC) range.
  fmt::print(
      "\n## Clavicle range (Sobol {} poses, elbow 0–145°)\n\n| SC range | variant | concave m³ | "
      "convex m³ |\n|---|---|---|---|\n",
      nMain);
  for (auto [lo, hi] :
       std::vector<std::pair<double, double>>{{-5, 15}, {-5, 25}, {-10, 30}, {0, 40}})
    for (Variant v : {Variant::CoronalClavicle, Variant::TransverseClavicle}) {
      const Measured h = hullOf(sweep(withRange(v, 0, lo, hi), sobol(nMain)));
      fmt::print("| {:.0f}…{:.0f}° | {} | {:.4f} | {:.4f} |\n", lo, hi, label(v), h.volume,
                 h.convex);
      std::fflush(stdout);
    }

  // 4. R.
  fmt::print(
      "\n## Hull radius R (coronal, Sobol {} poses)\n\n| R mm | volume m³ | boundary pieces | "
      "manifold |\n|---|---|---|---|\n",
      nMain);
  {
    const Vertices cloud = sweep(kinematics::table2Model(Variant::CoronalClavicle), sobol(nMain));
    const Measured automatic = hullOf(cloud);
    std::vector<double> radii{automatic.radius * 0.5,
                              automatic.radius,
                              automatic.radius * 2.0,
                              50.0,
                              100.0,
                              200.0,
                              400.0,
                              1e7};
    std::sort(radii.begin(), radii.end());
    Result<std::vector<workspace::RadiusSample>> s = workspace::sweepHullRadius(cloud, radii);
    for (const workspace::RadiusSample& r : *s)
      fmt::print("| {:.1f}{} | {:.4f} | {} | {} |\n", r.alphaRadiusMm,
                 std::abs(r.alphaRadiusMm - automatic.radius) < 1e-9 ? " (auto)" : "",
                 m3(r.volumeMm3), r.topology.components, r.topology.manifold() ? "yes" : "no");
  }

  // 5. The human workspace.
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
  fmt::print("| human model | sampled | kept | R auto mm | volume m³ |\n|---|---|---|---|---|\n");
  std::vector<Vertices> humanClouds;
  for (const HumanCase& c : humans) {
    HumanCloud h = humanWorkspace(c.rom, nHuman);
    const Measured v = hullOf(h.points);
    fmt::print("| {} | {} | {} | {:.1f} | {:.4f} |\n", c.name, h.sampled, h.points.rows(), v.radius,
               v.volume);
    std::fflush(stdout);
    humanClouds.push_back(std::move(h.points));
  }
  fmt::print(
      "\nPaper: 0.2756 m³ ([PM18] Table 6); [C19]: 0.350 m³ free, 0.223 m³ with "
      "protraction/retraction held at zero.\n");

  // 6. P(k) against the first human model ([PM18] Table 7, Fig. 13).
  fmt::print("\n## Fitting index against the human model (Sobol {} device poses)\n\n", nMain);
  fmt::print(
      "| variant | device m³ | ∩ human m³ (exact) | ∩ columns m³ | P(0) | P(1) | paper P(0) | "
      "paper P(1) |\n|---|---|---|---|---|---|---|---|\n");
  workspace::FitOptions fit;
  Result<workspace::WorkspaceSolid> human = workspace::prepareWorkspace(humanClouds.front(), fit);
  if (!human) {
    fmt::print(stderr, "human hull: {}\n", human.error().message);
    return 1;
  }
  std::vector<workspace::FitCurve> curves;
  for (Variant v : kVariants) {
    Result<workspace::WorkspaceSolid> device =
        workspace::prepareWorkspace(sweep(kinematics::table2Model(v), sobol(nMain)), fit);
    Result<workspace::WorkspaceFit> f =
        device ? workspace::fitWorkspaces(*human, *device, fit) : std::unexpected(device.error());
    if (!f) {
      fmt::print(stderr, "{}: {}\n", label(v), f.error().message);
      return 1;
    }
    fmt::print("| {} | {:.4f} | {:.4f} | {:.4f} | {:.3f} | {:.3f} | {:.2f} | {:.2f} |\n", label(v),
               m3(f->index.deviceMm3), m3(f->index.intersectionMm3), m3(f->columnIntersectionMm3),
               f->index.p0(), f->index.p1(), kPaperP.at(v).first, kPaperP.at(v).second);
    std::fflush(stdout);
    curves.push_back({label(v), f->index.p0(), f->index.p1()});
  }
  fmt::print("\nhuman: {:.4f} m³ (R = {:.1f} mm){}\n", m3(human->volumeMm3()),
             human->hull.alphaRadiusMm, human->wrapped ? ", wrapped" : "");
  if (!plots.empty()) {
    fs::create_directories(plots);
    for (const char* ext : {"svg", "png"}) {
      const fs::path p = plots / fmt::format("reproduction_fig13.{}", ext);
      if (Status s = workspace::writeFitPlot(
              p, curves, {.title = "P(k): Table 2 devices against the human model"});
          !s)
        fmt::print(stderr, "{}\n", s.error().message);
    }
  }
  return 0;
}
