// SPDX-License-Identifier: GPL-3.0-or-later
// MakeHuman's body shape: the macro parameters (gender, age, muscle, weight, height,
// proportions, races) turned into weighted morph targets by MakeHuman 1.x's interpolation rule,
// slider modifiers turned into their decr/incr target pair, and the morph itself
// V = V_base + Σ w_t Δ_t (docs/makehuman.md, "Building a subject").
#pragma once

#include <map>
#include <string>
#include <vector>

#include "exofit/core/error.h"
#include "exofit/core/mesh.h"
#include "exofit/core/progress.h"
#include "exofit/mannequin/makehuman_assets.h"

namespace exofit::mannequin {

// MakeHuman's macro sliders, each in [0, 1].
struct MakeHumanMacros {
  double gender = 0.5;       // 0 female … 1 male
  double age = 0.5;          // 0.5 = 25 y … 1 = 90 y (years = 25 + 130 (a − 0.5)); ≥ 0.5 only
  double muscle = 0.5;       // 0 minimal … 0.5 average … 1 maximal muscle tone
  double weight = 0.5;       // 0 minimal … 0.5 average … 1 maximal body mass
  double height = 0.5;       // 0 short … 1 tall (realistic adults ≈ 0.3–0.7, docs)
  double proportions = 0.5;  // 0 uncommon … 0.5 regular … 1 ideal proportions
  double african = 1.0 / 3.0;  // race shares; the three sum to 1
  double asian = 1.0 / 3.0;
  double caucasian = 1.0 / 3.0;
};

// Years of the age slider (25 + 130 (a − 0.5) for a ≥ 0.5; 1 + 48 a below).
double ageYears(double age);
// The age slider of `years` (≥ 25 y).
double ageFromYears(double years);

// A morph target with its weight; `name` is its path below targets/ with ".target", as
// MakeHuman names it
// ("macrodetails/height/male-young-averagemuscle-averageweight-maxheight.target").
struct WeightedTarget {
  std::string name = {};
  double weight = 0.0;
};

// What to do when the parameters fall in the corner where upstream's height targets are
// nearly empty (age > 0.5, muscle > 0.5, weight > 0.5 and height < 0.5; docs/makehuman.md).
enum class AnomalyPolicy { Refuse, Warn };

// The macro targets with non-zero weight, in a fixed order. Errors: InvalidArgument when a slider
// is outside [0, 1] or not finite, when age < 0.5 (the child and baby targets are not staged),
// when the races do not sum to 1 (within 1e-4; they are then renormalised), and — with
// AnomalyPolicy::Refuse — in the anomaly corner above.
Result<std::vector<WeightedTarget>> macroTargets(const MakeHumanMacros& macros,
                                                 AnomalyPolicy anomaly = AnomalyPolicy::Refuse);

// True in the anomaly corner (age > 0.5, muscle > 0.5, weight > 0.5, height < 0.5).
bool inUpstreamAnomalyCorner(const MakeHumanMacros& macros);

// A slider modifier ("measure-upperarm-length", "l-upperarm-fat", "torso-scale-horiz", …) and
// its value in [−1, 1].
struct ModifierValue {
  std::string name = {};
  double value = 0.0;
};

// The decr/incr target pair of a modifier: "NAME-decr" gets max(0, −v), "NAME-incr" max(0, v);
// the zero-weight one is left out. Errors: InvalidArgument (value outside [−1, 1], or no
// NAME-decr / NAME-incr target in the folder).
Result<std::vector<WeightedTarget>> modifierTargets(const MakeHumanAssets& assets,
                                                    const ModifierValue& modifier);

// Merges target lists: resolves every name in the folder's index (resolveTargetName), adds the
// weights of repeated names and drops zero weights. Error: InvalidArgument (unknown target,
// non-finite weight).
Result<std::vector<WeightedTarget>> combineTargets(const MakeHumanAssets& assets,
                                                   const std::vector<WeightedTarget>& targets);

// The morphed rest-pose vertices (all of them, helpers included), decimetres:
// V = V_base + Σ w_t Δ_t; `progress` hears "morph" after each target. Errors: InvalidArgument
// (a name not in the folder's index), those of readMorphTarget naming the file.
Result<Vertices> morphVertices(const MakeHumanAssets& assets,
                               const std::vector<WeightedTarget>& targets,
                               const ProgressCallback& progress = {});

}  // namespace exofit::mannequin
