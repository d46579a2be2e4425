// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/mannequin/makehuman_morph.h"

#include <fmt/format.h>

#include <array>
#include <cmath>

namespace exofit::mannequin {

namespace {

// One axis of the macro interpolation: the names of its target tokens and their weights.
struct Factor {
  std::string token;
  double weight = 0.0;
};

// MakeHuman 1.x: a slider v in [0, 1] splits into min = max(0, 1 − 2v), max = max(0, 2v − 1)
// and, where the axis has one, average = 1 − min − max (apps/humanmodifier.py, re-derived in
// the asset folder's SOURCE.md).
std::vector<Factor> threeWay(double v, const char* minName, const char* averageName,
                             const char* maxName) {
  const double hi = std::max(0.0, 2.0 * v - 1.0);
  const double lo = std::max(0.0, 1.0 - 2.0 * v);
  return {{minName, lo}, {averageName, 1.0 - hi - lo}, {maxName, hi}};
}

std::vector<Factor> twoWay(double v, const char* minName, const char* maxName) {
  return {{minName, std::max(0.0, 1.0 - 2.0 * v)}, {maxName, std::max(0.0, 2.0 * v - 1.0)}};
}

Status checkSlider(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0 || value > 1.0)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("{} = {} is outside [0, 1]; MakeHuman's macro sliders run from 0 to 1",
                            name, value));
  return {};
}

}  // namespace

double ageYears(double age) { return age < 0.5 ? 1.0 + 48.0 * age : 25.0 + 130.0 * (age - 0.5); }

double ageFromYears(double years) { return 0.5 + (years - 25.0) / 130.0; }

bool inUpstreamAnomalyCorner(const MakeHumanMacros& m) {
  return m.age > 0.5 && m.muscle > 0.5 && m.weight > 0.5 && m.height < 0.5;
}

Result<std::vector<WeightedTarget>> macroTargets(const MakeHumanMacros& m, AnomalyPolicy anomaly) {
  const std::array<std::pair<double, const char*>, 9> sliders{{{m.gender, "gender"},
                                                               {m.age, "age"},
                                                               {m.muscle, "muscle"},
                                                               {m.weight, "weight"},
                                                               {m.height, "height"},
                                                               {m.proportions, "proportions"},
                                                               {m.african, "african"},
                                                               {m.asian, "asian"},
                                                               {m.caucasian, "caucasian"}}};
  for (const auto& [value, name] : sliders)
    if (Status s = checkSlider(value, name); !s) return std::unexpected(s.error());
  if (m.age < 0.5)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("age = {} ({:.0f} years) is below 0.5 (25 years): the child and baby "
                            "targets are not in this asset copy; use age ≥ 0.5",
                            m.age, ageYears(m.age)));
  const double raceSum = m.african + m.asian + m.caucasian;
  if (std::abs(raceSum - 1.0) > 1e-4)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("african + asian + caucasian = {:.6f}; the race shares must sum to 1",
                            raceSum));
  if (inUpstreamAnomalyCorner(m) && anomaly == AnomalyPolicy::Refuse)
    return fail(ErrorCode::InvalidArgument,
                "age > 0.5, muscle > 0.5, weight > 0.5 and height < 0.5 together select "
                "upstream's two nearly empty height targets (…-old-maxmuscle-maxweight-minheight), "
                "which give a partial, wrong shape; move one of the four sliders across 0.5 "
                "(or allow it explicitly)");

  const std::vector<Factor> gender{{"female", 1.0 - m.gender}, {"male", m.gender}};
  const double old = 2.0 * m.age - 1.0;
  const std::vector<Factor> age{{"young", 1.0 - old}, {"old", old}};
  const std::vector<Factor> muscle = threeWay(m.muscle, "minmuscle", "averagemuscle", "maxmuscle");
  const std::vector<Factor> weight = threeWay(m.weight, "minweight", "averageweight", "maxweight");
  const std::vector<Factor> height = twoWay(m.height, "minheight", "maxheight");
  const std::vector<Factor> proportions =
      twoWay(m.proportions, "uncommonproportions", "idealproportions");
  // Shares rounded for printing (0.333333 each) are renormalised, as MakeHuman keeps the sum 1.
  const std::vector<Factor> race{{"african", m.african / raceSum},
                                 {"asian", m.asian / raceSum},
                                 {"caucasian", m.caucasian / raceSum}};

  std::vector<WeightedTarget> out;
  auto add = [&out](std::string name, double w) {
    if (w > 0.0) out.push_back({std::move(name), w});
  };
  // Target weights are products of the factors named in the file name (SOURCE.md).
  for (const Factor& r : race)
    for (const Factor& g : gender)
      for (const Factor& a : age)
        add(fmt::format("macrodetails/{}-{}-{}.target", r.token, g.token, a.token),
            r.weight * g.weight * a.weight);
  for (const Factor& g : gender)
    for (const Factor& a : age)
      for (const Factor& mu : muscle)
        for (const Factor& w : weight) {
          const double base = g.weight * a.weight * mu.weight * w.weight;
          add(fmt::format("macrodetails/universal-{}-{}-{}-{}.target", g.token, a.token, mu.token,
                          w.token),
              base);
          for (const Factor& h : height)
            add(fmt::format("macrodetails/height/{}-{}-{}-{}-{}.target", g.token, a.token, mu.token,
                            w.token, h.token),
                base * h.weight);
          for (const Factor& p : proportions)
            add(fmt::format("macrodetails/proportions/{}-{}-{}-{}-{}.target", g.token, a.token,
                            mu.token, w.token, p.token),
                base * p.weight);
        }
  return out;
}

Result<std::vector<WeightedTarget>> modifierTargets(const MakeHumanAssets& assets,
                                                    const ModifierValue& modifier) {
  if (!std::isfinite(modifier.value) || modifier.value < -1.0 || modifier.value > 1.0)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("modifier {} = {} is outside [−1, 1] (−1 = fully decreased, 0 = none, "
                            "1 = fully increased)",
                            modifier.name, modifier.value));
  std::vector<WeightedTarget> out;
  for (const auto& [suffix, w] : {std::pair{"-decr", std::max(0.0, -modifier.value)},
                                  std::pair{"-incr", std::max(0.0, modifier.value)}}) {
    auto name = resolveTargetName(assets, modifier.name + suffix);
    if (!name)
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("modifier '{}': {}", modifier.name, name.error().message));
    if (w > 0.0) out.push_back({*name, w});
  }
  return out;
}

Result<std::vector<WeightedTarget>> combineTargets(const MakeHumanAssets& assets,
                                                   const std::vector<WeightedTarget>& targets) {
  std::vector<WeightedTarget> out;
  for (const WeightedTarget& t : targets) {
    if (!std::isfinite(t.weight))
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("target '{}' has a non-finite weight", t.name));
    auto name = resolveTargetName(assets, t.name);
    if (!name) return std::unexpected(name.error());
    const auto same = std::ranges::find(out, *name, &WeightedTarget::name);
    if (same != out.end())
      same->weight += t.weight;
    else
      out.push_back({*name, t.weight});
  }
  std::erase_if(out, [](const WeightedTarget& t) { return t.weight == 0.0; });
  return out;
}

Result<Vertices> morphVertices(const MakeHumanAssets& assets,
                               const std::vector<WeightedTarget>& targets,
                               const ProgressCallback& progress) {
  Vertices v = assets.baseDm;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const WeightedTarget& t = targets[k];
    if (progress) progress("morph", static_cast<double>(k) / static_cast<double>(targets.size()));
    const auto file = assets.targets.find(t.name);
    if (file == assets.targets.end())
      return fail(ErrorCode::InvalidArgument, fmt::format("target '{}' is not in {}", t.name,
                                                          (assets.directory / "targets").string()));
    auto target = readMorphTarget(file->second, assets.vertexCount());
    if (!target) return std::unexpected(target.error());
    // Raw rows (both matrices are row-major #×3): this loop also runs in Debug test builds.
    const double* offsets = target->offsetsDm.data();
    double* out = v.data();
    for (std::size_t i = 0; i < target->indices.size(); ++i)
      for (int c = 0; c < 3; ++c) out[3 * target->indices[i] + c] += t.weight * offsets[3 * i + c];
  }
  if (progress) progress("morph", 1.0);
  return v;
}

}  // namespace exofit::mannequin
