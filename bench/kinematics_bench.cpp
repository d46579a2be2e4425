// SPDX-License-Identifier: GPL-3.0-or-later
// Forward-kinematics throughput (poses/s): the closed form on a joint grid, the 4×4 chain on
// the same grid, and pose lists (trig per pose), on one thread and on two.
#include <benchmark/benchmark.h>

#include <ctime>
#include <random>

#include "exofit/kinematics/batch_fk.h"

namespace {

using namespace exofit;
using namespace exofit::kinematics;

// CPU seconds of the whole process (all threads).
double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Reports poses per wall-clock second (items_per_second) and per CPU-second of all threads
// (poses_per_core_s): on a shared machine the second is the per-core figure that does not
// depend on how much of the machine the run got.
void reportThroughput(benchmark::State& state, std::size_t posesPerIteration, double cpuSeconds) {
  const double poses =
      static_cast<double>(state.iterations()) * static_cast<double>(posesPerIteration);
  state.SetItemsProcessed(static_cast<int64_t>(poses));
  state.counters["poses_per_core_s"] = poses / cpuSeconds;
}

// 9 × 21 × 21 × 21 × 64 ≈ 5.3 M poses (127 MB of output), a workspace sweep at ~10° steps
// on the shoulder and ~2.3° on the elbow.
JointGrid benchGrid(const ExoskeletonModel& model) {
  return gridOverRanges(model, {9, 21, 21, 21, 64});
}

void closedFormGrid(benchmark::State& state) {
  const ExoskeletonModel model = table2Model(static_cast<Variant>(state.range(1)));
  const JointGrid grid = benchGrid(model);
  Vertices out;
  const BatchFkOptions options{.method = FkMethod::ClosedForm,
                               .threads = static_cast<int>(state.range(0))};
  computeGridFkInto(model, grid, out, options);  // first touch of the buffer outside the timing
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    computeGridFkInto(model, grid, out, options);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  reportThroughput(state, grid.poseCount(), processCpuSeconds() - cpu0);
}
BENCHMARK(closedFormGrid)
    ->ArgNames({"threads", "variant"})
    ->Args({1, static_cast<int>(Variant::CoronalClavicle)})
    ->Args({2, static_cast<int>(Variant::CoronalClavicle)})
    ->Args({1, static_cast<int>(Variant::TransverseClavicle)})
    ->Args({2, static_cast<int>(Variant::TransverseClavicle)})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

void chainGrid(benchmark::State& state) {
  const ExoskeletonModel model = table2Model(Variant::CoronalClavicle);
  const JointGrid grid = gridOverRanges(model, {5, 11, 11, 11, 64});  // 0.43 M poses
  Vertices out;
  const BatchFkOptions options{.method = FkMethod::Chain,
                               .threads = static_cast<int>(state.range(0))};
  computeGridFkInto(model, grid, out, options);
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    computeGridFkInto(model, grid, out, options);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  reportThroughput(state, grid.poseCount(), processCpuSeconds() - cpu0);
}
BENCHMARK(chainGrid)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

void poseList(benchmark::State& state) {
  const ExoskeletonModel model = table2Model(Variant::CoronalClavicle);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  PoseList poses(200000, 5);
  for (Eigen::Index i = 0; i < poses.rows(); ++i)
    for (int j = 0; j < 5; ++j) poses(i, j) = angle(rng);
  const BatchFkOptions options{.method = static_cast<FkMethod>(state.range(0)),
                               .threads = static_cast<int>(state.range(1))};
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    Vertices out = computeBatchFk(model, poses, options);
    benchmark::DoNotOptimize(out.data());
  }
  reportThroughput(state, static_cast<std::size_t>(poses.rows()), processCpuSeconds() - cpu0);
}
BENCHMARK(poseList)
    ->ArgNames({"method", "threads"})
    ->Args({static_cast<int>(FkMethod::ClosedForm), 1})
    ->Args({static_cast<int>(FkMethod::ClosedForm), 2})
    ->Args({static_cast<int>(FkMethod::Chain), 1})
    ->Args({static_cast<int>(FkMethod::Chain), 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
