// SPDX-License-Identifier: GPL-3.0-or-later
// Time to build one MakeHuman subject: load the assets, morph, pose the arm by LBS, measure the
// truth. Needs ../shared/data/makehuman-hm08; skips with a message when it is absent.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <optional>

#include "exofit/mannequin/makehuman_morph.h"
#include "exofit/mannequin/makehuman_pose.h"
#include "exofit/mannequin/makehuman_subject.h"

namespace {

using namespace exofit;
using namespace exofit::mannequin;

std::filesystem::path assetDir() {
  return std::filesystem::path(EXOFIT_SHARED_DATA_DIR) / "makehuman-hm08";
}

const MakeHumanAssets* assets() {
  static const std::optional<MakeHumanAssets> loaded = []() -> std::optional<MakeHumanAssets> {
    auto a = loadMakeHumanAssets(assetDir());
    if (!a) return std::nullopt;
    return std::move(*a);
  }();
  return loaded ? &*loaded : nullptr;
}

#define REQUIRE_ASSETS(state)                                                              \
  if (assets() == nullptr) {                                                               \
    state.SkipWithError(("MakeHuman assets not found at " + assetDir().string()).c_str()); \
    return;                                                                                \
  }

void BM_LoadAssets(benchmark::State& state) {
  REQUIRE_ASSETS(state);
  for (auto _ : state) {
    auto a = loadMakeHumanAssets(assetDir());
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_LoadAssets)->Unit(benchmark::kMillisecond);

// The posed sample m_avg: gender 1, everything else default (4 targets).
void BM_BuildSubjectDefaultMale(benchmark::State& state) {
  REQUIRE_ASSETS(state);
  const MakeHumanSubjectOptions o{.macros = {.gender = 1}};
  for (auto _ : state) {
    auto s = buildMakeHumanSubject(*assets(), o);
    if (!s) state.SkipWithError(s.error().message.c_str());
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_BuildSubjectDefaultMale)->Unit(benchmark::kMillisecond);

// A random body (seed 1): every macro off its midpoint, so ~60 targets plus 4 modifiers.
void BM_BuildSubjectRandom(benchmark::State& state) {
  REQUIRE_ASSETS(state);
  const MakeHumanSubjectOptions o = randomMakeHumanOptions(1);
  for (auto _ : state) {
    auto s = buildMakeHumanSubject(*assets(), o);
    if (!s) state.SkipWithError(s.error().message.c_str());
    benchmark::DoNotOptimize(s);
  }
  auto s = buildMakeHumanSubject(*assets(), o);
  if (s) state.counters["targets"] = static_cast<double>(s->appliedTargets.size());
}
BENCHMARK(BM_BuildSubjectRandom)->Unit(benchmark::kMillisecond);

// The stages of the random body separately.
void BM_MorphRandom(benchmark::State& state) {
  REQUIRE_ASSETS(state);
  const MakeHumanSubjectOptions o = randomMakeHumanOptions(1);
  auto targets = macroTargets(o.macros);
  for (auto _ : state) {
    auto v = morphVertices(*assets(), *targets);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_MorphRandom)->Unit(benchmark::kMillisecond);

void BM_PoseArm(benchmark::State& state) {
  REQUIRE_ASSETS(state);
  const Vertices rest = assets()->baseDm * 100.0;
  for (auto _ : state) {
    auto p = poseArm(*assets(), rest, Side::Left, {});
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_PoseArm)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
