// SPDX-License-Identifier: GPL-3.0-or-later
// Device sweeps, concave-hull volumes and intersections (docs/performance.md, "Workspace
// volumes").
//   build/bench/exofit_bench_workspace --benchmark_counters_tabular=true
// Sweeps: the Table 2 coronal model. Clouds: points uniform in a 300 mm ball with its sphere
// sampled at the same spacing.
#include <benchmark/benchmark.h>

#include <numbers>

#include "exofit/workspace/analytical_workspace.h"
#include "exofit/workspace/concave_hull.h"
#include "exofit/workspace/intersection.h"
#include "test_clouds.h"

namespace {

using namespace exofit;
using workspace::HullMethod;

const Vertices& cloud(long n, int which = 0) {
  static std::map<std::pair<long, int>, Vertices> cache;
  auto& c = cache[{n, which}];
  if (c.rows() == 0)
    c = test::sampleBall(n, 300.0, test::Boundary::Sampled,
                         Eigen::Vector3d(which * 200.0, which * 50.0, 0.0), 100 + which);
  return c;
}

// The device sweep alone (grid 10°: 327 600 poses; Sobol 10⁶ poses), all cores or one.
void BM_AnalyticalSweep(benchmark::State& state) {
  const kinematics::ExoskeletonModel model =
      kinematics::table2Model(kinematics::Variant::CoronalClavicle);
  workspace::SweepOptions o;
  if (state.range(0) == 1) {
    o.sampling = workspace::SweepSampling::QuasiRandom;
    o.samples = 1000000;
  } else {
    o.gridStepRad = 10.0 * std::numbers::pi / 180.0;
  }
  o.threads = static_cast<int>(state.range(1));
  long poses = 0;
  for (auto _ : state) {
    Result<workspace::AnalyticalWorkspace> w = workspace::computeAnalyticalWorkspace(model, o);
    if (!w) state.SkipWithError(w.error().message.c_str());
    poses = w->poses;
    benchmark::DoNotOptimize(w->cloud.points.data());
  }
  state.counters["poses"] = static_cast<double>(poses);
  state.SetItemsProcessed(state.iterations() * poses);
}
BENCHMARK(BM_AnalyticalSweep)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"sobol", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// The automatic R and the volume, surface included: what `exofit volume` does.
void BM_HullAutomaticR(benchmark::State& state) {
  const long n = state.range(0);
  const auto method = state.range(1) == 0 ? HullMethod::Paper : HullMethod::AlphaShape;
  const Vertices& p = cloud(n);
  double volume = 0.0, radius = 0.0;
  for (auto _ : state) {
    Result<workspace::Hull> h = workspace::computeConcaveHull(p, {.method = method});
    if (!h) state.SkipWithError(h.error().message.c_str());
    volume = h->volumeMm3;
    radius = h->alphaRadiusMm;
    benchmark::DoNotOptimize(volume);
  }
  state.counters["points"] = static_cast<double>(p.rows());
  state.counters["R_mm"] = radius;
  state.counters["volume_rel_err"] = volume / test::ballVolume(300.0) - 1.0;
}
BENCHMARK(BM_HullAutomaticR)
    ->ArgsProduct({{100000, 1000000}, {0, 1}})
    ->ArgNames({"n", "alpha"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// One fixed R (the same cells for both methods): triangulation plus the filter only, on all
// cores (parallel insertion) or on one.
void BM_HullFixedR(benchmark::State& state) {
  const long n = state.range(0);
  const auto method = state.range(1) == 0 ? HullMethod::Paper : HullMethod::AlphaShape;
  const int threads = static_cast<int>(state.range(2));
  const Vertices& p = cloud(n);
  const double spacing = std::cbrt(test::ballVolume(300.0) / static_cast<double>(n));
  for (auto _ : state) {
    Result<workspace::Hull> h =
        workspace::computeConcaveHull(p, {.method = method,
                                          .alphaRadiusMm = 2.0 * spacing,
                                          .surface = workspace::HullSurface::Skip,
                                          .threads = threads});
    if (!h) state.SkipWithError(h.error().message.c_str());
    benchmark::DoNotOptimize(h->volumeMm3);
  }
  state.counters["points"] = static_cast<double>(p.rows());
}
BENCHMARK(BM_HullFixedR)
    ->ArgsProduct({{100000, 1000000}, {0, 1}, {0, 1}})
    ->ArgNames({"n", "alpha", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// |R ∩ M| of two 10⁵-point workspaces: exact corefinement and the column estimate, on the
// hull surfaces (computed once, outside the timing).
void BM_Intersection(benchmark::State& state) {
  static const Mesh a = workspace::computeConcaveHull(cloud(100000, 0))->surface;
  static const Mesh b = workspace::computeConcaveHull(cloud(100000, 1))->surface;
  double volume = 0.0;
  for (auto _ : state) {
    if (state.range(0) == 0) {
      Result<workspace::SolidIntersection> x = workspace::intersectSolids(a, b);
      if (!x) state.SkipWithError(x.error().message.c_str());
      volume = x->volumeMm3;
    } else {
      volume = workspace::columnIntersectionVolume(a, b)->volumeMm3;
    }
    benchmark::DoNotOptimize(volume);
  }
  state.counters["faces"] = static_cast<double>(a.faceCount() + b.faceCount());
  state.counters["volume_m3"] = volume * 1e-9;
}
BENCHMARK(BM_Intersection)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("columns")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
