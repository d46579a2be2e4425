// SPDX-License-Identifier: GPL-3.0-or-later
// Ground truth of a mannequin: joint centres from the skeleton, landmarks where rays through
// them leave the skin or from the coronal silhouette, axes by the rules of spec §2 applied to
// the true anatomy, d1–d4 and t by spec §3.1. Definitions: docs/mannequin.md.
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "mannequin_measure.h"
#include "mannequin_model_impl.h"

namespace exofit::mannequin::detail {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// The armpit construction on the coronal silhouette, model frame (x lateral for the right arm).
struct CoronalConstruction {
  Vec3 p2, p3, p4a, p4b;
};

// P2: the apex of the gap between trunk and abducted arm in the coronal projection (the highest
// point of the outside region between them), on the skin where the antero-posterior line
// through it touches the body. P3: where L3 (the vertical through P2 turned 45° toward the
// shoulder) leaves the silhouette. P4 by the spec's readings (a) and (b).
std::optional<CoronalConstruction> coronalConstruction(const Field& f, const Anatomy& a,
                                                       const Anthropometry& m) {
  const ArmSkeleton& arm = a.scanned;
  const double yMin = -1.2 * m.chestDepthMm, yMax = 0.5 * m.chestDepthMm + 400.0;
  const auto covered = [&](double x, double z) { return silhouetteCovers(f, x, z, yMin, yMax); };
  const Vec3 u = arm.distal();
  // The axis point of the humerus at height z (arm lateral of the trunk below GH).
  const auto armX = [&](double z) { return arm.gh.x() + (z - arm.gh.z()) / u.z() * u.x(); };
  const double step = 0.25;
  // Free x samples between the trunk's middle and the arm's axis at height z, near `around`.
  const auto gap = [&](double z, double lo, double hi) -> std::optional<std::pair<double, double>> {
    double first = NAN, last = NAN;
    for (double x = lo; x <= hi; x += step)
      if (!covered(x, z)) {
        if (std::isnan(first)) first = x;
        last = x;
      } else if (!std::isnan(first)) {
        break;
      }
    if (std::isnan(first)) return std::nullopt;
    return std::make_pair(first, last);
  };
  if (u.z() > -0.2) return std::nullopt;  // arm near horizontal: no armpit corner below it
  double z = arm.gh.z() - 0.75 * m.upperArmLengthMm * -u.z();
  auto g = gap(z, 0.25 * m.chestBreadthMm, armX(z));
  if (!g) return std::nullopt;
  // Walk up while the gap stays open, then bisect its closing height.
  double zOpen = z;
  std::pair<double, double> open = *g;
  for (;;) {
    const double zNext = zOpen + 1.0;
    if (zNext > arm.gh.z()) return std::nullopt;
    const auto gn = gap(zNext, open.first - 6.0, open.second + 6.0);
    if (!gn) break;
    zOpen = zNext;
    open = *gn;
  }
  double zClosed = zOpen + 1.0;
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (zOpen + zClosed);
    const auto gm = gap(mid, open.first - 2.0, open.second + 2.0);
    if (gm) {
      zOpen = mid;
      open = *gm;
    } else {
      zClosed = mid;
    }
  }
  // Refine the apex x at the last open height with a finer scan.
  double lo = open.first - step, hi = open.second + step, sum = 0.0;
  int n = 0;
  for (double x = lo; x <= hi; x += 0.01)
    if (!covered(x, zOpen)) {
      sum += x;
      ++n;
    }
  const double x2 = n > 0 ? sum / n : 0.5 * (open.first + open.second);
  CoronalConstruction c;
  c.p2 = Vec3(x2, closestAlongY(f, x2, zOpen, yMin, yMax), zOpen);
  // L3: from P2 up and 45° toward the shoulder (+x for the right arm).
  const Eigen::Vector2d d(std::sqrt(0.5), std::sqrt(0.5));
  double t = 0.5;
  bool entered = false;
  double tOut = NAN;
  for (; t < 600.0; t += 0.5) {
    const bool in = covered(x2 + d.x() * t, zOpen + d.y() * t);
    if (in) entered = true;
    if (entered && !in) {
      double a0 = t - 0.5, a1 = t;
      for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (a0 + a1);
        (covered(x2 + d.x() * mid, zOpen + d.y() * mid) ? a0 : a1) = mid;
      }
      tOut = 0.5 * (a0 + a1);
      break;
    }
  }
  if (std::isnan(tOut)) return std::nullopt;
  c.p3 = Vec3(x2 + d.x() * tOut, c.p2.y(), zOpen + d.y() * tOut);
  c.p4a = 0.5 * (c.p2 + c.p3);
  c.p4b = Vec3(c.p2.x(), c.p2.y(), c.p3.z());
  return c;
}

}  // namespace

Status computeTruth(MannequinModel::Impl& impl) {
  const Anatomy& a = impl.anatomy;
  const Anthropometry& m = impl.options.body;
  const Field f = [&a](const Vec3& p) { return a.body.evaluate(p); };
  const ArmSkeleton& arm = a.scanned;
  const Vec3 Y = Vec3::UnitY();
  const auto skin = [&](const Vec3& from, const Vec3& dir, const char* what) -> Result<Vec3> {
    const auto t = exitDistance(f, from, dir.normalized(), 1500.0);
    if (!t)
      return fail(ErrorCode::ProcessingFailed,
                  fmt::format("mannequin truth: no skin found for {} (is the joint inside the "
                              "body? check the measurements)",
                              what));
    return Vec3(from + *t * dir.normalized());
  };
  // The notch: the midline skin point at the height of the SC joints (model z = 0).
  auto notch = skin(Vec3(0, -0.3 * m.chestDepthMm, 0), Y, "the jugular notch");
  if (!notch) return std::unexpected(notch.error());
  impl.meshOffset = Vec3(0, -notch->y(), m.suprasternaleHeightMm);

  const Vec3 u = arm.distal(), fd = arm.forearmDistal();
  auto p1 = skin(arm.sc, Y, "P1 (SC bulge)");
  auto plate = skin(arm.sc, -Y, "the back plate (A1 leaving the back)");
  auto p5 = skin(arm.gh, Y, "P5 (A2 in front of the deltoid)");
  auto p6 = skin(arm.gh, -Y, "P6 (A2 behind the deltoid)");
  auto p7 = skin(arm.elbow, u, "P7 (olecranon)");
  auto p9 = skin(arm.elbow, fd - u, "P9 (inner elbow fold)");
  auto p10 = skin(arm.elbow, u - fd, "P10 (outer elbow corner)");
  for (const auto* r : {&p1, &plate, &p5, &p6, &p7, &p9, &p10})
    if (!*r) return std::unexpected(r->error());

  const Section ring = traceSection(f, arm.gh + 0.5 * m.upperArmLengthMm * u, u, 720);
  const Section wrist = traceSection(f, arm.wrist, fd, 720);
  const Section fore = traceSection(f, arm.elbow + 0.28 * m.forearmLengthMm * fd, fd, 720);
  if (!ring.complete || !wrist.complete || !fore.complete)
    return fail(ErrorCode::ProcessingFailed, "mannequin truth: an arm cross-section is open");

  SubjectTruth& t = impl.truth;
  t = SubjectTruth{};
  const auto P = [&impl](const Vec3& model) { return impl.toMesh(model); };
  const auto D = [&impl](const Vec3& model) { return impl.directionToMesh(model).normalized(); };
  const MannequinOptions& o = impl.options;
  t.subjectId = o.subjectId;
  t.generator = o.provenance.contains("generator") ? o.provenance.at("generator")
                                                   : std::string("exofit mannequin");
  t.side = o.side;
  t.meshUnit = LengthUnit::Millimetre;
  t.bodyFromMesh = Rigid3::Identity();
  t.bodyFromMesh.translation() = -P(*notch);
  t.joints = JointCentres{
      .scMm = P(arm.sc), .ghMm = P(arm.gh), .elbowMm = P(arm.elbow), .wristMm = P(arm.wrist)};
  t.landmarksMm[LandmarkId::P1] = P(*p1);
  t.landmarksMm[LandmarkId::P4] = P(arm.gh);
  t.landmarksMm[LandmarkId::P4Prime] = P(arm.gh);
  t.landmarksMm[LandmarkId::P5] = P(*p5);
  t.landmarksMm[LandmarkId::P6] = P(*p6);
  t.landmarksMm[LandmarkId::P7] = P(*p7);
  t.landmarksMm[LandmarkId::P8] = P(arm.wrist);
  t.landmarksMm[LandmarkId::P9] = P(*p9);
  t.landmarksMm[LandmarkId::P10] = P(*p10);
  t.landmarksMm[LandmarkId::P11] = P(arm.elbow);
  if (const auto cc = coronalConstruction(f, a, m)) {
    t.landmarksMm[LandmarkId::P2] = P(cc->p2);
    t.landmarksMm[LandmarkId::P3] = P(cc->p3);
    t.pointsMm["P4a_coronal"] = P(cc->p4a);
    t.pointsMm["P4b_coronal"] = P(cc->p4b);
  } else {
    impl.warnings.push_back(
        "no armpit gap in the coronal silhouette: P2 and P3 are left out of the truth (is the "
        "abduction too small?)");
  }
  t.pointsMm["back_plate"] = P(*plate);
  t.pointsMm["jugular_notch"] = P(*notch);
  t.pointsMm["hanging_gh"] = P(a.hanging.gh);
  t.pointsMm["hanging_elbow"] = P(a.hanging.elbow);
  t.pointsMm["wrist_section_centroid"] = P(wrist.centroid);

  // Axes in the mesh frame (spec §2 applied to the true anatomy).
  const Vec3 sc = P(arm.sc), gh = P(arm.gh), el = P(arm.elbow), wr = P(arm.wrist);
  const Vec3 yMesh = D(Y);
  const Vec3 a3 = (el - gh).normalized();
  const Vec3 a4 = yMesh.cross(a3).normalized();
  const Vec3 a5 = (lateralSign(o.side) * a3.cross((wr - el).normalized())).normalized();
  t.axes = AxisSet{Axis{sc, yMesh}, Axis{gh, yMesh}, Axis{gh, a3}, Axis{gh, a4}, Axis{el, a5}};

  SubjectDimensions d;
  d.d1Mm = std::hypot(arm.gh.x() - arm.sc.x(), arm.gh.z() - arm.sc.z());
  d.d2Mm = arm.gh.y() - plate->y();
  d.d3Mm = (arm.elbow - arm.gh).norm();
  d.d4Mm = (arm.wrist - arm.elbow).norm();
  d.tMm = ring.maxRadiusMm;
  t.dimensions = d;

  const MannequinPose& pose = o.pose;
  t.pose["abduction_deg"] = pose.abductionRad * kDeg;
  t.pose["elbow_flexion_deg"] = pose.elbowFlexionRad * kDeg;
  t.pose["internal_rotation_deg"] = pose.internalRotationRad * kDeg;
  t.pose["shoulder_flexion_deg"] = 0.0;
  t.pose["clavicle_elevation_deg"] =
      std::atan2(arm.gh.z() - arm.sc.z(), arm.gh.x() - arm.sc.x()) * kDeg;

  for (const ParameterKey& k : parameterKeys())
    t.parameters[std::string(k.key) + "_mm"] = m.*k.member;
  t.parameters["measured_upper_arm_circumference_mm"] = ring.perimeterMm;
  t.parameters["measured_forearm_circumference_mm"] = fore.perimeterMm;
  t.parameters["measured_wrist_circumference_mm"] = wrist.perimeterMm;
  t.parameters["chest_level_z_mm"] = P(Vec3(0, 0, a.levels.zChest)).z();
  t.parameters["cut_z_mm"] = P(Vec3(0, 0, a.levels.zCut)).z();
  t.parameters["neck_top_z_mm"] = P(Vec3(0, 0, a.levels.zNeckTop)).z();
  const Calibration& cal = impl.calibration;
  const std::pair<const char*, double> calibration[] = {
      {"upper_arm", cal.upperArm},     {"forearm", cal.forearm},        {"wrist", cal.wrist},
      {"chest_width", cal.chestWidth}, {"chest_depth", cal.chestDepth}, {"deltoid", cal.deltoid}};
  for (const auto& [name, v] : calibration) t.parameters[std::string("calibration_") + name] = v;
  const ShapeFactors& s = impl.shape;
  const std::pair<const char*, double> shape[] = {{"pectoral", s.pectoral},
                                                  {"deltoid", s.deltoid},
                                                  {"sc_bulge", s.scBulge},
                                                  {"abdomen", s.abdomen},
                                                  {"trapezius", s.trapezius},
                                                  {"back_flatness", s.backFlatness},
                                                  {"folds", s.folds},
                                                  {"neck", s.neck},
                                                  {"olecranon", s.olecranon},
                                                  {"back_curve", s.backCurve},
                                                  {"fold_height_mm", s.foldHeight},
                                                  {"arm_taper", s.armTaper}};
  for (const auto& [name, v] : shape) t.parameters[std::string("shape_") + name] = v;

  t.provenance = o.provenance;
  t.provenance.erase("generator");
  t.provenance["seed"] = o.seed ? std::to_string(*o.seed) : std::string("none");
  t.provenance["side"] = std::string(sideName(o.side));
  t.provenance["frame"] =
      "mesh frame: standing subject, +x subject's right, +y anterior, +z up, origin on the floor "
      "below the jugular notch; bodyFromMesh puts the origin at the notch";
  return {};
}

}  // namespace exofit::mannequin::detail
