// SPDX-License-Identifier: GPL-3.0-or-later
// The body measurements a parametric mannequin is built from, the ANSUR II presets behind
// `exofit mannequin --preset`, and the key table behind `--set key=value`. Lengths in mm.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "exofit/core/error.h"

namespace exofit::mannequin {

// The measurements of one mannequin, mm. The three segment lengths are joint-centre distances
// (the method's d1, d3, d4; docs/mannequin.md); the others are skin measures as ANSUR II
// defines them. The defaults are the male 50th-percentile preset.
struct Anthropometry {
  double statureMm = 1755.0;                // floor → vertex (sets heights and trunk proportions)
  double suprasternaleHeightMm = 1437.0;    // floor → jugular notch
  double acromialHeightMm = 1439.0;         // floor → top of the acromion
  double biacromialBreadthMm = 415.0;       // acromion → acromion, lateral edges
  double bideltoidBreadthMm = 509.0;        // widest across the deltoids with the arms hanging
  double clavicleLengthMm = 177.2;          // d1: SC joint centre → GH centre, coronal plane
  double upperArmLengthMm = 306.9;          // d3: GH centre → elbow centre
  double forearmLengthMm = 279.0;           // d4: elbow centre → wrist centre (P8)
  double handLengthMm = 193.0;              // wrist crease → tip of the middle finger
  double upperArmCircumferenceMm = 339.15;  // relaxed, halfway GH → elbow, ⊥ humeral axis
  double forearmCircumferenceMm = 300.7;    // largest girth of the forearm below the elbow
  double wristCircumferenceMm = 176.0;      // at the wrist centre P8, ⊥ forearm axis
  double chestBreadthMm = 289.0;            // torso width at nipple (bust) level, arms excluded
  double chestDepthMm = 251.4;              // torso front → back at the same level
  double waistBreadthMm = 297.7;            // torso width at the waist (omphalion level)
  double bustProminenceMm = 0.0;            // how far the breasts stand out of the chest wall
};

// One `--set` key: its name, the field it sets, a short description and the accepted range.
struct ParameterKey {
  std::string_view key;           // snake_case, as typed after --set (e.g. "upper_arm_length")
  double Anthropometry::*member;  // the field it sets, mm
  std::string_view description;   // one line, with the definition used
  double minMm = 0.0;             // smallest accepted value
  double maxMm = 0.0;             // largest accepted value
};

// Every key, in the order --help lists them.
std::span<const ParameterKey> parameterKeys();

// Sets `key` to `valueMm`. Errors: InvalidArgument (unknown key, naming the known ones;
// value outside the key's range, naming the range).
Status setParameter(Anthropometry& body, std::string_view key, double valueMm);

// The value of `key`, mm; nullopt for an unknown key.
std::optional<double> parameterValue(const Anthropometry& body, std::string_view key);

enum class Sex { Female, Male };

// A named preset: one sex and one percentile of ANSUR II, applied to every measure at once.
struct Preset {
  std::string_view name;  // "female_p5", …, "male_p95"
  Sex sex = Sex::Male;
  int percentile = 50;  // 5, 50 or 95
};

// The six presets (female/male × 5th/50th/95th percentile).
std::span<const Preset> presets();

// The preset's measurements. Errors: InvalidArgument (unknown name, naming the known ones).
Result<Anthropometry> presetAnthropometry(std::string_view name);

// The measures ANSUR II reports (skin landmarks, mm), as copied from the survey's summary.
struct AnsurMeasures {
  double stature, suprasternaleHeight, acromialHeight, biacromialBreadth, bideltoidBreadth;
  double acromionRadialeLength, radialeStylionLength, handLength;
  double bicepsCircumferenceFlexed, forearmCircumferenceFlexed, wristCircumference;
  double chestBreadth;
};

// ANSUR II's value of every measure at `percentile` (5, 50 or 95) for `sex`.
AnsurMeasures ansurPercentile(Sex sex, int percentile);

// Converts ANSUR's skin measures to the mannequin's measurements by the documented ratios
// (docs/mannequin.md): joint-centre lengths, relaxed circumferences, chest depth, waist, bust.
Anthropometry anthropometryFromAnsur(const AnsurMeasures& ansur, Sex sex);

// `body` with every measurement not named in `fixedKeys` multiplied by 1 + 0.02·z, z a
// standard normal variate truncated to ±2.5, drawn from `seed` in parameterKeys() order
// (bust prominence varies only when it is positive). Same seed, same result.
Anthropometry varyAnthropometry(const Anthropometry& body, std::uint64_t seed,
                                std::span<const std::string> fixedKeys);

}  // namespace exofit::mannequin
