// SPDX-License-Identifier: GPL-3.0-or-later
// Forward-kinematics throughput (poses/s): the closed form on a joint grid, the 4×4 chain on
// the same grid, and pose lists (trig per pose), on one thread and on two.
#include <benchmark/benchmark.h>

#include <random>

#include "exofit/kinematics/batch_fk.h"

namespace {

using namespace exofit;
using namespace exofit::kinematics;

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
  for (auto _ : state) {
    computeGridFkInto(model, grid, out, options);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(grid.poseCount()));
}
BENCHMARK(closedFormGrid)
    ->ArgNames({"threads", "variant"})
    ->Args({1, static_cast<int>(Variant::CoronalClavicle)})
    ->Args({2, static_cast<int>(Variant::CoronalClavicle)})
    ->Args({1, static_cast<int>(Variant::TransverseClavicle)})
    ->Args({2, static_cast<int>(Variant::TransverseClavicle)})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void chainGrid(benchmark::State& state) {
  const ExoskeletonModel model = table2Model(Variant::CoronalClavicle);
  const JointGrid grid = gridOverRanges(model, {5, 11, 11, 11, 64});  // 0.43 M poses
  Vertices out;
  const BatchFkOptions options{.method = FkMethod::Chain,
                               .threads = static_cast<int>(state.range(0))};
  computeGridFkInto(model, grid, out, options);
  for (auto _ : state) {
    computeGridFkInto(model, grid, out, options);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(grid.poseCount()));
}
BENCHMARK(chainGrid)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void poseList(benchmark::State& state) {
  const ExoskeletonModel model = table2Model(Variant::CoronalClavicle);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  PoseList poses(200000, 5);
  for (Eigen::Index i = 0; i < poses.rows(); ++i)
    for (int j = 0; j < 5; ++j) poses(i, j) = angle(rng);
  const BatchFkOptions options{.method = static_cast<FkMethod>(state.range(0)),
                               .threads = static_cast<int>(state.range(1))};
  for (auto _ : state) {
    Vertices out = computeBatchFk(model, poses, options);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * poses.rows());
}
BENCHMARK(poseList)
    ->ArgNames({"method", "threads"})
    ->Args({static_cast<int>(FkMethod::ClosedForm), 1})
    ->Args({static_cast<int>(FkMethod::ClosedForm), 2})
    ->Args({static_cast<int>(FkMethod::Chain), 1})
    ->Args({static_cast<int>(FkMethod::Chain), 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
