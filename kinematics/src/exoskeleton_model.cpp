// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/kinematics/exoskeleton_model.h"

#include <cmath>
#include <string>

#include "message_text.h"

namespace exofit::kinematics {

using detail::num;

std::string_view variantName(Variant variant) {
  switch (variant) {
    case Variant::NoClavicle:
      return "none";
    case Variant::CoronalClavicle:
      return "coronal";
    case Variant::TransverseClavicle:
      return "transverse";
  }
  return "coronal";
}

std::optional<Variant> parseVariant(std::string_view text) {
  for (Variant v : {Variant::NoClavicle, Variant::CoronalClavicle, Variant::TransverseClavicle})
    if (variantName(v) == text) return v;
  return std::nullopt;
}

Result<ExoskeletonModel> ExoskeletonModel::create(const ModelSpec& spec) {
  const ChainDimensions& d = spec.dimensions;
  for (double v : {d.x1Mm, d.y1Mm, d.z1Mm, d.c1Mm, d.c2Mm, d.h1Mm, d.h2Mm, d.b1Mm, d.b2Mm, d.tMm,
                   d.e1Mm, d.a1Mm, d.a2Mm, d.mMm})
    if (!std::isfinite(v))
      return fail(ErrorCode::InvalidParameters, "model: a chain length is not finite");
  if (d.c1Mm <= 0.0)
    return fail(ErrorCode::InvalidParameters,
                "model: c1 = " + num(d.c1Mm) + " mm must be > 0 (SC → GH)");
  if (d.b1Mm + d.b2Mm <= 0.0)
    return fail(ErrorCode::InvalidParameters,
                "model: b1 + b2 = " + num(d.b1Mm + d.b2Mm) + " mm must be > 0 (GH → elbow)");
  if (d.mMm <= 0.0)
    return fail(ErrorCode::InvalidParameters,
                "model: m = " + num(d.mMm) + " mm must be > 0 (elbow → wrist)");
  if (d.tMm < 0.0)
    return fail(ErrorCode::InvalidParameters,
                "model: t = " + num(d.tMm) + " mm must be >= 0 (A3 ring radius)");
  for (int i = 0; i < kJointCount; ++i) {
    const JointRange& r = spec.jointRanges[static_cast<size_t>(i)];
    if (!std::isfinite(r.minRad) || !std::isfinite(r.maxRad) || r.minRad > r.maxRad)
      return fail(ErrorCode::InvalidParameters, "model: the range of joint " +
                                                    std::string(jointName(i)) +
                                                    " is not finite or has min > max");
  }
  if (!std::isfinite(spec.fixedClavicleRad))
    return fail(ErrorCode::InvalidParameters, "model: the fixed clavicle angle is not finite");
  return ExoskeletonModel(spec);
}

ExoskeletonModel ExoskeletonModel::withVariant(Variant variant) const {
  ModelSpec spec = spec_;
  spec.variant = variant;
  return ExoskeletonModel(spec);
}

ExoskeletonModel table2Model(Variant variant) {
  auto model = ExoskeletonModel::create(
      ModelSpec{.dimensions = table2Dimensions(), .variant = variant, .fixedClavicleRad = 0.0});
  return *model;  // Table 2 is valid by construction
}

JointAngles effectiveAngles(const ExoskeletonModel& model, const JointAngles& anglesRad) {
  JointAngles q = anglesRad;
  if (model.variant() == Variant::NoClavicle) q[0] = model.fixedClavicleRad();
  return q;
}

bool withinRanges(const ExoskeletonModel& model, const JointAngles& anglesRad) {
  const JointAngles q = effectiveAngles(model, anglesRad);
  for (int i = 0; i < kJointCount; ++i) {
    // The fixed clavicle is not a joint of the NoClavicle device.
    if (i == 0 && model.variant() == Variant::NoClavicle) continue;
    if (!model.jointRanges()[static_cast<size_t>(i)].contains(q[i])) return false;
  }
  return true;
}

}  // namespace exofit::kinematics
