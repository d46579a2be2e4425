// SPDX-License-Identifier: GPL-3.0-or-later
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "exofit/mannequin/mannequin.h"
#include "mannequin_measure.h"
#include "mannequin_model_impl.h"

namespace exofit::mannequin {

namespace {

using detail::Vec3;
constexpr double kDeg = std::numbers::pi / 180.0;

struct AngleRange {
  const char* name;
  double MannequinPose::*member;
  double protocolMinDeg, protocolMaxDeg, minDeg, maxDeg;
};
constexpr AngleRange kAngles[] = {
    {"abduction", &MannequinPose::abductionRad, 30, 40, 0, kMaxAbductionDeg},
    {"elbow flexion", &MannequinPose::elbowFlexionRad, 80, 100, kMinElbowFlexionDeg,
     kMaxElbowFlexionDeg},
    {"internal rotation", &MannequinPose::internalRotationRad, 0, 20, kMinInternalRotationDeg,
     kMaxInternalRotationDeg},
};

// The quantities calibration matches, measured on the implicit surface.
struct Measured {
  double upperArmGirth, forearmGirth, wristGirth, chestBreadth, chestDepth, deltoidReach;
};

Result<Measured> measure(const detail::Anatomy& all, const detail::Anatomy& trunk,
                         const Anthropometry& m) {
  const detail::ArmSkeleton& a = all.scanned;
  const Vec3 u = a.distal(), fd = a.forearmDistal();
  Measured out{};
  // Each girth on the nodes near its section (exact within 150 mm of the skin).
  const auto girth = [&](const Vec3& c, const Vec3& n, const char* what) -> Result<double> {
    const detail::LocalField local(all.body, c, 250.0, 150.0);
    const detail::Section s = detail::traceSection(local.field(), c, n, 180);
    if (!s.complete)
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("the {} cross-section is not closed: the measurements do not make "
                              "a plausible arm (check the girths against the lengths)",
                              what));
    return s.perimeterMm;
  };
  auto ua = girth(a.gh + 0.5 * m.upperArmLengthMm * u, u, "upper-arm");
  auto fa = girth(a.elbow + 0.28 * m.forearmLengthMm * fd, fd, "forearm");
  auto wr = girth(a.wrist, fd, "wrist");
  for (const auto* r : {&ua, &fa, &wr})
    if (!*r) return std::unexpected(r->error());
  out.upperArmGirth = *ua;
  out.forearmGirth = *fa;
  out.wristGirth = *wr;
  // Chest calipers on the trunk alone (ANSUR measures it arms excluded).
  const double z = all.levels.zChest;
  const detail::LocalField chest(trunk.body, Vec3(0, -0.3 * m.chestDepthMm, z),
                                 m.chestBreadthMm + 100.0, 400.0);
  const detail::Field ft = chest.field();
  double breadth = 0.0, front = -1e9, back = 1e9;
  for (int i = 0; i <= 10; ++i) {
    const double y = -0.75 * m.chestDepthMm + 0.55 * m.chestDepthMm * i / 10.0;
    if (const auto r = detail::exitDistance(ft, Vec3(0, y, z), Vec3::UnitX(), 600.0))
      breadth = std::max(breadth, 2.0 * *r);
  }
  for (int i = -8; i <= 8; ++i) {
    const Vec3 c(0.5 * m.chestBreadthMm * i / 8.0 * 0.8, -0.3 * m.chestDepthMm, z);
    if (const auto r = detail::exitDistance(ft, c, Vec3::UnitY(), 600.0))
      front = std::max(front, c.y() + *r);
    if (const auto r = detail::exitDistance(ft, c, -Vec3::UnitY(), 600.0))
      back = std::min(back, c.y() - *r);
  }
  if (breadth <= 0.0 || front < back)
    return fail(ErrorCode::InvalidArgument,
                "the chest cross-section could not be measured: check chest_breadth and "
                "chest_depth against each other");
  out.chestBreadth = breadth;
  out.chestDepth = front - back;
  // Deltoid reach: the farthest lateral skin from the humeral axis over its upper third.
  const detail::LocalField shoulder(all.body, a.gh, 250.0, 150.0);
  double reach = 0.0;
  for (int i = 0; i <= 8; ++i) {
    const Vec3 c = a.gh + (0.35 * m.upperArmLengthMm * i / 8.0) * u;
    if (const auto r = detail::exitDistance(shoulder.field(), c, a.upperArm.col(0), 400.0))
      reach = std::max(reach, *r);
  }
  out.deltoidReach = reach;
  return out;
}

// Finds the girth, chest and deltoid scales on the body in the reference pose, so that every
// pose of one subject shares one shape (its segments turn rigidly about the joint centres).
Result<detail::Calibration> calibrate(const Anthropometry& m, const detail::ShapeFactors& shape) {
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  const MannequinPose reference{35.0 * kDegToRad, 90.0 * kDegToRad, 10.0 * kDegToRad};
  detail::Calibration c;
  const double targetReach = 0.5 * m.bideltoidBreadthMm - detail::armSkeleton(m, 0, 0, 0).gh.x();
  for (int iteration = 0; iteration < 10; ++iteration) {
    const detail::Anatomy all = detail::buildAnatomy(m, reference, shape, c);
    const detail::Anatomy trunk =
        detail::buildAnatomy(m, reference, shape, c, detail::Parts::TrunkOnly);
    const auto got = measure(all, trunk, m);
    if (!got) return std::unexpected(got.error());
    const double ratios[] = {m.upperArmCircumferenceMm / got->upperArmGirth,
                             m.forearmCircumferenceMm / got->forearmGirth,
                             m.wristCircumferenceMm / got->wristGirth,
                             m.chestBreadthMm / got->chestBreadth,
                             m.chestDepthMm / got->chestDepth,
                             targetReach / got->deltoidReach};
    double worst = 0.0;
    for (double r : ratios) worst = std::max(worst, std::abs(r - 1.0));
    if (worst < 3e-4) break;
    c.upperArm *= ratios[0];
    c.forearm *= ratios[1];
    c.wrist *= ratios[2];
    c.chestWidth *= ratios[3];
    c.chestDepth *= ratios[4];
    c.deltoid *= ratios[5];
  }
  return c;
}

}  // namespace

std::vector<std::string> poseWarnings(const MannequinPose& pose) {
  std::vector<std::string> w;
  for (const AngleRange& r : kAngles) {
    const double deg = pose.*r.member / kDeg;
    if (deg < r.protocolMinDeg - 1e-9 || deg > r.protocolMaxDeg + 1e-9)
      w.push_back(
          fmt::format("{} {:.1f}° is outside the scan protocol's {:.0f}–{:.0f}° (spec §1); "
                      "the landmark method may not apply",
                      r.name, deg, r.protocolMinDeg, r.protocolMaxDeg));
  }
  return w;
}

Status checkOptions(const MannequinOptions& o) {
  for (const AngleRange& r : kAngles) {
    const double deg = o.pose.*r.member / kDeg;
    if (!std::isfinite(deg) || deg < r.minDeg || deg > r.maxDeg)
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("--pose: {} {}° is outside the range this mannequin can be posed "
                              "in, {:.0f}–{:.0f}°",
                              r.name, deg, r.minDeg, r.maxDeg));
  }
  if (!std::isfinite(o.resolutionMm) || o.resolutionMm < kMinResolutionMm ||
      o.resolutionMm > kMaxResolutionMm)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("--resolution {} mm: choose a voxel size in {}–{} mm", o.resolutionMm,
                            kMinResolutionMm, kMaxResolutionMm));
  for (const ParameterKey& k : parameterKeys()) {
    const double v = o.body.*k.member;
    if (!std::isfinite(v) || v < k.minMm || v > k.maxMm)
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("{} = {} mm is outside {}–{} mm", k.key, v, k.minMm, k.maxMm));
  }
  const Anthropometry& m = o.body;
  const double drop = detail::ghDropMm(m);
  if (m.clavicleLengthMm < std::abs(drop) + 60.0)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("clavicle_length {:.1f} mm is too short: the GH centre lies {:.1f} mm "
                            "below the SC joint (from acromial_height, suprasternale_height and "
                            "upper_arm_length), which leaves less than 60 mm of clavicle",
                            m.clavicleLengthMm, -drop));
  if (m.acromialHeightMm > m.suprasternaleHeightMm + 120.0 ||
      m.acromialHeightMm < m.suprasternaleHeightMm - 120.0)
    return fail(ErrorCode::InvalidArgument,
                "acromial_height and suprasternale_height differ by more than 120 mm; in adults "
                "they are within a few centimetres of each other");
  if (m.suprasternaleHeightMm > 0.9 * m.statureMm || m.suprasternaleHeightMm < 0.7 * m.statureMm)
    return fail(ErrorCode::InvalidArgument,
                fmt::format("suprasternale_height {:.0f} mm is not 70–90 % of stature {:.0f} mm",
                            m.suprasternaleHeightMm, m.statureMm));
  if (m.wristCircumferenceMm > m.forearmCircumferenceMm ||
      m.forearmCircumferenceMm > 1.2 * m.upperArmCircumferenceMm)
    return fail(ErrorCode::InvalidArgument,
                "girths out of order: the wrist must be thinner than the forearm and the forearm "
                "not much thicker than the upper arm");
  return {};
}

MannequinModel::MannequinModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MannequinModel::~MannequinModel() = default;
MannequinModel::MannequinModel(MannequinModel&&) noexcept = default;
MannequinModel& MannequinModel::operator=(MannequinModel&&) noexcept = default;

Result<MannequinModel> MannequinModel::build(const MannequinOptions& options) {
  if (auto ok = checkOptions(options); !ok) return std::unexpected(ok.error());
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  if (options.seed)
    impl->options.body = varyAnthropometry(options.body, *options.seed, options.fixedKeys);
  const Anthropometry& m = impl->options.body;
  if (auto ok = checkOptions(impl->options); !ok) return std::unexpected(ok.error());
  impl->shape = detail::shapeFactors(options.seed);
  impl->warnings = poseWarnings(options.pose);
  const Vec3 gh = detail::armSkeleton(m, 0, 0, 0).gh;
  const double acromionOffset = 0.5 * m.biacromialBreadthMm - gh.x();
  if (acromionOffset < -10.0 || acromionOffset > 40.0)
    impl->warnings.push_back(
        fmt::format("the acromion's edge lies {:.0f} mm lateral of the GH centre (usual 5–25 mm): "
                    "clavicle_length {:.0f} mm and biacromial_breadth {:.0f} mm disagree",
                    acromionOffset, m.clavicleLengthMm, m.biacromialBreadthMm));

  auto calibration = calibrate(m, impl->shape);
  if (!calibration) return std::unexpected(calibration.error());
  impl->calibration = *calibration;
  const detail::Calibration& c = impl->calibration;
  impl->anatomy = detail::buildAnatomy(m, options.pose, impl->shape, c);
  impl->mirrored = options.side == Side::Left;
  if (auto ok = detail::computeTruth(*impl); !ok) return std::unexpected(ok.error());
  return MannequinModel(std::move(impl));
}

double MannequinModel::signedDistanceMm(const Eigen::Vector3d& p) const {
  return impl_->modelField(impl_->toModel(p));
}

Eigen::AlignedBox3d MannequinModel::boundsMm() const {
  const Eigen::AlignedBox3d b = impl_->anatomy.body.bounds();
  Eigen::AlignedBox3d out;
  for (int i = 0; i < 8; ++i)
    out.extend(impl_->toMesh(b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i))));
  return out;
}

const SubjectTruth& MannequinModel::truth() const { return impl_->truth; }
const MannequinOptions& MannequinModel::options() const { return impl_->options; }
const std::vector<std::string>& MannequinModel::warnings() const { return impl_->warnings; }

Result<Mannequin> makeMannequin(const MannequinOptions& options, const ProgressCallback& progress) {
  if (progress) progress("mannequin: model", 0.0);
  auto model = MannequinModel::build(options);
  if (!model) return std::unexpected(model.error());
  if (progress) progress("mannequin: model", 1.0);
  Mannequin out;
  auto mesh = meshMannequin(*model, options.resolutionMm, progress, &out.stats);
  if (!mesh) return std::unexpected(mesh.error());
  out.mesh = std::move(*mesh);
  out.truth = model->truth();
  out.truth.parameters["resolution_mm"] = options.resolutionMm;
  out.warnings = model->warnings();
  return out;
}

}  // namespace exofit::mannequin
