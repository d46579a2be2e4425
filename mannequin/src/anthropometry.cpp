// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/mannequin/anthropometry.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "mannequin_random.h"

namespace exofit::mannequin {

namespace {

using A = Anthropometry;

constexpr std::array kKeys{
    ParameterKey{"stature", &A::statureMm, "floor to vertex; scales heights and trunk lengths",
                 1200, 2200},
    ParameterKey{"suprasternale_height", &A::suprasternaleHeightMm,
                 "floor to the jugular notch (the body frame's origin)", 950, 1850},
    ParameterKey{"acromial_height", &A::acromialHeightMm, "floor to the top of the acromion", 950,
                 1850},
    ParameterKey{"biacromial_breadth", &A::biacromialBreadthMm,
                 "between the lateral edges of the two acromions", 280, 520},
    ParameterKey{"bideltoid_breadth", &A::bideltoidBreadthMm,
                 "widest across the deltoids, arms hanging (sets deltoid bulk)", 340, 680},
    ParameterKey{"clavicle_length", &A::clavicleLengthMm,
                 "d1: SC joint centre to GH centre in the coronal plane", 110, 260},
    ParameterKey{"upper_arm_length", &A::upperArmLengthMm, "d3: GH centre to elbow centre", 200,
                 420},
    ParameterKey{"forearm_length", &A::forearmLengthMm, "d4: elbow centre to wrist centre P8", 160,
                 360},
    ParameterKey{"hand_length", &A::handLengthMm, "wrist crease to the tip of the middle finger",
                 130, 250},
    ParameterKey{"upper_arm_circumference", &A::upperArmCircumferenceMm,
                 "relaxed, halfway GH to elbow, perpendicular to the humeral axis", 200, 520},
    ParameterKey{"forearm_circumference", &A::forearmCircumferenceMm,
                 "largest girth of the forearm below the elbow", 170, 420},
    ParameterKey{"wrist_circumference", &A::wristCircumferenceMm,
                 "at the wrist centre P8, perpendicular to the forearm axis", 110, 240},
    ParameterKey{"chest_breadth", &A::chestBreadthMm,
                 "torso width at nipple (bust) level, arms excluded", 200, 420},
    ParameterKey{"chest_depth", &A::chestDepthMm, "torso front to back at nipple (bust) level", 170,
                 400},
    ParameterKey{"waist_breadth", &A::waistBreadthMm, "torso width at the waist", 200, 460},
    ParameterKey{"bust_prominence", &A::bustProminenceMm,
                 "how far the breasts stand out of the chest wall (0 = none)", 0, 90},
};

constexpr std::array kPresets{
    Preset{"female_p5", Sex::Female, 5},   Preset{"female_p50", Sex::Female, 50},
    Preset{"female_p95", Sex::Female, 95}, Preset{"male_p5", Sex::Male, 5},
    Preset{"male_p50", Sex::Male, 50},     Preset{"male_p95", Sex::Male, 95},
};

// ANSUR II (Gordon et al. 2014, NATICK/TR-15/007), public release as distributed by the Penn
// State OPEN Design Lab; values copied from ../shared/data/ansur-ii-upperlimb/summary_by_sex.csv
// (unweighted, linear-interpolated percentiles of 4082 men and 1986 women), columns stature,
// suprasternaleheight, acromialheight, biacromialbreadth, bideltoidbreadth,
// acromionradialelength, radialestylionlength, handlength, bicepscircumferenceflexed,
// forearmcircumferenceflexed, wristcircumference, chestbreadth. Rows p5, p50, p95.
constexpr AnsurMeasures kAnsurFemale[3] = {
    {1525.0, 1236.2, 1242.0, 335.0, 406.0, 283.2, 218.0, 165.0, 259.0, 235.0, 142.2, 241.0},
    {1626.0, 1326.5, 1332.0, 365.0, 450.0, 311.0, 240.5, 180.0, 304.0, 263.0, 154.0, 268.0},
    {1740.0, 1427.8, 1433.8, 396.0, 499.0, 340.0, 268.0, 199.0, 360.0, 296.0, 168.0, 302.0},
};
constexpr AnsurMeasures kAnsurMale[3] = {
    {1648.0, 1341.0, 1339.0, 384.0, 459.0, 307.0, 244.0, 177.0, 303.0, 275.0, 162.0, 261.0},
    {1755.0, 1437.0, 1439.0, 415.0, 509.0, 335.0, 267.0, 193.0, 357.0, 310.0, 176.0, 289.0},
    {1870.0, 1540.0, 1546.0, 447.0, 567.0, 365.0, 295.0, 210.0, 418.0, 347.9, 191.0, 320.0},
};

std::string knownKeys() {
  std::string out;
  for (const ParameterKey& k : kKeys) out += (out.empty() ? "" : ", ") + std::string(k.key);
  return out;
}

std::string knownPresets() {
  std::string out;
  for (const Preset& p : kPresets) out += (out.empty() ? "" : ", ") + std::string(p.name);
  return out;
}

}  // namespace

std::span<const ParameterKey> parameterKeys() { return kKeys; }

Status setParameter(Anthropometry& body, std::string_view key, double valueMm) {
  for (const ParameterKey& k : kKeys) {
    if (k.key != key) continue;
    if (!std::isfinite(valueMm) || valueMm < k.minMm || valueMm > k.maxMm)
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("--set {}={}: out of range; {} ({}) must lie in {}–{} mm", key,
                              valueMm, key, k.description, k.minMm, k.maxMm));
    body.*k.member = valueMm;
    return {};
  }
  return fail(ErrorCode::InvalidArgument,
              fmt::format("--set {}: unknown parameter; known keys: {}", key, knownKeys()));
}

std::optional<double> parameterValue(const Anthropometry& body, std::string_view key) {
  for (const ParameterKey& k : kKeys)
    if (k.key == key) return body.*k.member;
  return std::nullopt;
}

std::span<const Preset> presets() { return kPresets; }

AnsurMeasures ansurPercentile(Sex sex, int percentile) {
  const int row = percentile <= 5 ? 0 : percentile >= 95 ? 2 : 1;
  return sex == Sex::Female ? kAnsurFemale[row] : kAnsurMale[row];
}

Anthropometry anthropometryFromAnsur(const AnsurMeasures& m, Sex sex) {
  Anthropometry b;
  b.statureMm = m.stature;
  b.suprasternaleHeightMm = m.suprasternaleHeight;
  b.acromialHeightMm = m.acromialHeight;
  b.biacromialBreadthMm = m.biacromialBreadth;
  b.bideltoidBreadthMm = m.bideltoidBreadth;
  // GH lies 12 % of acromion–radiale below the acromion (≈ 40 mm: humeral-head radius,
  // subacromial space, acromion thickness) and the elbow axis 3.6 % above radiale (≈ 12 mm, the
  // capitulum radius): d3 = AR·(1 − 0.12 + 0.036). The wrist centre P8 is at stylion level.
  b.upperArmLengthMm = m.acromionRadialeLength * 0.916;
  b.forearmLengthMm = m.radialeStylionLength * 1.045;
  // d1 from the shoulder construction of docs/mannequin.md: SC joint 5.3 % of biacromial
  // breadth from the midline at notch height, GH 3 % of it medial of the acromion's lateral edge
  // and 0.131·d3 below the acromion top.
  const double dx = (0.5 - 0.03 - 0.053) * m.biacromialBreadth;
  const double dz = (m.acromialHeight - m.suprasternaleHeight) - 0.131 * b.upperArmLengthMm;
  b.clavicleLengthMm = std::hypot(dx, dz);
  b.handLengthMm = m.handLength;
  // ANSUR II measures the arm girths flexed; the scan posture holds the arm relaxed at 90°
  // elbow flexion. Assumed relaxed/flexed ratios: 0.95 upper arm, 0.97 forearm.
  b.upperArmCircumferenceMm = 0.95 * m.bicepsCircumferenceFlexed;
  b.forearmCircumferenceMm = 0.97 * m.forearmCircumferenceFlexed;
  b.wristCircumferenceMm = m.wristCircumference;
  b.chestBreadthMm = m.chestBreadth;
  // Not in the shared ANSUR subset: chest depth, waist breadth and bust, by assumed ratios.
  const bool female = sex == Sex::Female;
  b.chestDepthMm = (female ? 0.89 : 0.87) * m.chestBreadth;
  b.waistBreadthMm = (female ? 0.98 : 1.03) * m.chestBreadth;
  b.bustProminenceMm = female ? 0.14 * b.chestDepthMm : 0.0;
  return b;
}

Result<Anthropometry> presetAnthropometry(std::string_view name) {
  for (const Preset& p : kPresets)
    if (p.name == name) return anthropometryFromAnsur(ansurPercentile(p.sex, p.percentile), p.sex);
  return fail(ErrorCode::InvalidArgument,
              fmt::format("--preset {}: unknown preset; known presets: {}", name, knownPresets()));
}

Anthropometry varyAnthropometry(const Anthropometry& body, std::uint64_t seed,
                                std::span<const std::string> fixedKeys) {
  detail::SeededNormal random(seed, detail::kAnthropometryStream);
  Anthropometry out = body;
  double sizeZ = 0.0;  // stature's draw, shared by the other heights
  for (const ParameterKey& k : kKeys) {
    // Every key draws, fixed or not, so fixing one key leaves the others' variation unchanged.
    double z = random.truncatedNormal(2.5);
    if (k.member == &A::statureMm) sizeZ = z;
    // The notch and the acromion rise with the body. Drawn independently at 2 % of ~1.4 m, their
    // difference, which sets the clavicle's slope, would vary by ~40 mm (SD), giving clavicles
    // from -25 to +8 degrees on a few seeds. Mostly the stature's draw and a quarter their own,
    // it varies by ~10 mm.
    if (k.member == &A::suprasternaleHeightMm || k.member == &A::acromialHeightMm)
      z = std::clamp(0.97 * sizeZ + 0.24 * z, -2.5, 2.5);
    if (std::ranges::find(fixedKeys, std::string(k.key)) != fixedKeys.end()) continue;
    out.*k.member = std::clamp(body.*k.member * (1.0 + 0.02 * z), k.minMm, k.maxMm);
  }
  return out;
}

}  // namespace exofit::mannequin
