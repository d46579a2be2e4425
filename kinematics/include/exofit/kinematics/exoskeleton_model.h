// SPDX-License-Identifier: GPL-3.0-or-later
// The exoskeleton's kinematic model ([PM18] §3, Tables 1, 2, 5): an immutable description of
// one device (dimensions, joint ranges, variant) that every kinematics function reads, in the
// spirit of pinocchio's Model. Lengths mm, angles radians, points in the kinematic base frame
// (x lateral toward the scanned arm, y anterior, z superior; origin on the back plate).
#pragma once

#include <optional>
#include <string_view>

#include "exofit/core/device_config.h"
#include "exofit/core/error.h"
#include "exofit/core/subject_parameters.h"

namespace exofit::kinematics {

// The three shoulder designs [PM18] compares (spec §3).
enum class Variant {
  NoClavicle,          // γ1 fixed (eq. 9): the common 3-DoF shoulder
  CoronalClavicle,     // M_T = E1…E6 (eqs. 3–8): the proposed design
  TransverseClavicle,  // N_T = E7·E8·E3…E6 (eqs. 10–11, Table 5)
};

std::string_view variantName(Variant variant);  // "none" / "coronal" / "transverse"
std::optional<Variant> parseVariant(std::string_view text);

// What a model is built from.
struct ModelSpec {
  ChainDimensions dimensions;                     // [PM18] Table 1 lengths, mm
  JointRanges jointRanges = table4JointRanges();  // absolute chain angles
  Variant variant = Variant::CoronalClavicle;
  double fixedClavicleRad = 0.0;  // γ1 of the NoClavicle variant (ignored by the others)
};

class ExoskeletonModel {
 public:
  // Validates and builds a model. Errors: InvalidParameters when a length is not finite, c1,
  // b1 + b2 or m is not positive, t is negative, or a range has min > max.
  static Result<ExoskeletonModel> create(const ModelSpec& spec);

  const ChainDimensions& dimensions() const { return spec_.dimensions; }
  const JointRanges& jointRanges() const { return spec_.jointRanges; }
  Variant variant() const { return spec_.variant; }
  double fixedClavicleRad() const { return spec_.fixedClavicleRad; }
  const ModelSpec& spec() const { return spec_; }

  // The same device in another variant (dimensions and ranges unchanged).
  ExoskeletonModel withVariant(Variant variant) const;

 private:
  explicit ExoskeletonModel(const ModelSpec& spec) : spec_(spec) {}
  ModelSpec spec_;
};

// The paper's CAD prototype: Table 2 dimensions, Table 4 ranges, γ1 fixed at 0 for NoClavicle.
ExoskeletonModel table2Model(Variant variant);

// The angles the model actually uses: γ1 replaced by fixedClavicleRad for NoClavicle.
JointAngles effectiveAngles(const ExoskeletonModel& model, const JointAngles& anglesRad);

// True when every effective angle lies in the model's joint range.
bool withinRanges(const ExoskeletonModel& model, const JointAngles& anglesRad);

}  // namespace exofit::kinematics
