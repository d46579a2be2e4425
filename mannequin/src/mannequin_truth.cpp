// SPDX-License-Identifier: GPL-3.0-or-later
// Ground truth of a mannequin: joint centres from the skeleton, landmarks where rays through
// them leave the skin or from the coronal silhouette, axes by the rules of spec §2 applied to
// the true anatomy, d1–d4 and t by spec §3.1. Definitions: docs/mannequin.md.
#include <fmt/format.h>

#include <cmath>

#include "exofit/core/angles.h"
#include "mannequin_measure.h"
#include "mannequin_model_impl.h"

namespace exofit::mannequin::detail {

namespace {

// The armpit construction on the coronal silhouette, model frame (x lateral for the right arm).
struct CoronalConstruction {
  Vec3 p2, p3, p4a, p4b;
};

// The apex of the gap between trunk and abducted arm in the projection along y of the body's
// part with y in [yMin, yMax] (the highest point of the outside region between them), on the
// skin where the antero-posterior line through it touches the body.
std::optional<Vec3> armpitApex(const Field& f, const Anatomy& a, const Anthropometry& m,
                               double yMin, double yMax) {
  const ArmSkeleton& arm = a.scanned;
  const auto covered = [&](double x, double z) { return silhouetteCovers(f, x, z, yMin, yMax); };
  const Vec3 u = arm.distal();
  if (u.z() > -0.2) return std::nullopt;  // arm near horizontal: no armpit corner below it
  // Bisection between a free and a covered x at height z: the silhouette's edge, to `tol` mm.
  const auto edge = [&](double freeX, double coveredX, double z, double tol) {
    while (std::abs(freeX - coveredX) > tol) {
      const double mid = 0.5 * (freeX + coveredX);
      (covered(mid, z) ? coveredX : freeX) = mid;
    }
    return 0.5 * (freeX + coveredX);
  };
  // The gap [left, right] at height z around the free x `inside`, its edges searched outward
  // from `inside` in steps doubling from `hint` (the edges' last distance from it).
  struct Gap {
    double left, right;
  };
  const auto gapAround = [&](double inside, double z, double reach, double tol, double hintLeft,
                             double hintRight) -> std::optional<Gap> {
    if (covered(inside, z)) return std::nullopt;
    const auto search = [&](double dir, double hint) -> std::optional<double> {
      double freeX = inside, d = std::max(hint, 0.25);
      for (;;) {
        const double x = inside + dir * d;
        if (covered(x, z)) return edge(freeX, x, z, tol);
        freeX = x;
        if ((d *= 2.0) > reach) return std::nullopt;
      }
    };
    const auto l = search(-1.0, hintLeft), r = search(1.0, hintRight);
    if (!l || !r) return std::nullopt;
    return Gap{*l, *r};
  };
  // A free x between the trunk and the arm at height z, scanning at `step` over [lo, hi].
  const auto findFree = [&](double lo, double hi, double z, double step) -> std::optional<double> {
    for (double x = lo; x <= hi; x += step)
      if (!covered(x, z)) return x;
    return std::nullopt;
  };
  // Start low on the arm, where trunk and arm are surely apart, and walk up the gap.
  double z = arm.gh.z() - 0.75 * m.upperArmLengthMm * -u.z();
  const double armX = arm.gh.x() + (z - arm.gh.z()) / u.z() * u.x();
  const auto start = findFree(0.25 * m.chestBreadthMm, armX, z, 1.0);
  if (!start) return std::nullopt;
  auto gap = gapAround(*start, z, 400.0, 0.05, 1.0, 1.0);
  if (!gap) return std::nullopt;
  double zOpen = z, zClosed = NAN;
  Gap open = *gap;
  const auto next = [&](double zz, double tol) -> std::optional<Gap> {
    const double w = open.right - open.left, mid = 0.5 * (open.left + open.right);
    const double margin = std::max(w, 0.05);
    const auto x = covered(mid, zz) ? findFree(open.left - margin, open.right + margin, zz,
                                               (w + 2 * margin) / 16.0)
                                    : std::optional<double>(mid);
    if (!x) return std::nullopt;
    return gapAround(*x, zz, w + 2 * margin + 20.0, tol, *x - open.left, open.right - *x);
  };
  // Walk up in 4 mm steps while the gap stays open, then bisect the height where it closes.
  while (std::isnan(zClosed)) {
    const double zNext = zOpen + 4.0;
    if (zNext > arm.gh.z()) return std::nullopt;
    if (const auto g = next(zNext, 0.05)) {
      zOpen = zNext;
      open = *g;
    } else {
      zClosed = zNext;
    }
  }
  while (zClosed - zOpen > 1e-5) {
    const double mid = 0.5 * (zOpen + zClosed);
    if (const auto g = next(mid, std::max(0.01 * (open.right - open.left), 1e-5))) {
      zOpen = mid;
      open = *g;
    } else {
      zClosed = mid;
    }
  }
  const double w0 = open.right - open.left;
  const auto fine = gapAround(0.5 * (open.left + open.right), zOpen, 4.0, 1e-6, 0.5 * w0, 0.5 * w0);
  if (fine) open = *fine;
  const double x2 = 0.5 * (open.left + open.right);
  return Vec3(x2, closestAlongY(f, x2, zOpen, yMin, yMax), zOpen);
}

// P2: the armpit apex of the whole coronal silhouette. P3: where L3 (the vertical through P2
// turned 45° toward the shoulder) leaves the silhouette. P4 by the spec's readings (a) and (b).
std::optional<CoronalConstruction> coronalConstruction(const Field& f, const Anatomy& a,
                                                       const Anthropometry& m) {
  const Eigen::AlignedBox3d box = a.body.bounds();
  const double yMin = box.min().y(), yMax = box.max().y();
  const auto apex = armpitApex(f, a, m, yMin, yMax);
  if (!apex) return std::nullopt;
  const auto covered = [&](double x, double z) { return silhouetteCovers(f, x, z, yMin, yMax); };
  const double x2 = apex->x(), zOpen = apex->z();
  CoronalConstruction c;
  c.p2 = *apex;
  // L3: from P2 up and 45° toward the shoulder (+x for the right arm); P3 where it leaves the
  // silhouette after entering it.
  const Eigen::Vector2d d(std::sqrt(0.5), std::sqrt(0.5));
  const auto in = [&](double t) { return covered(x2 + d.x() * t, zOpen + d.y() * t); };
  double t = 0.5;
  while (t < 600.0 && !in(t)) t += 0.5;
  while (t < 600.0 && in(t)) t += 2.0;
  if (t >= 600.0) return std::nullopt;
  double a0 = t - 2.0, a1 = t;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (a0 + a1);
    (in(mid) ? a0 : a1) = mid;
  }
  const double tOut = 0.5 * (a0 + a1);
  const double x3 = x2 + d.x() * tOut, z3 = zOpen + d.y() * tOut;
  c.p3 = Vec3(x3, closestAlongY(f, x3, z3, yMin, yMax), z3);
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

  const auto section = [&](const Vec3& c, const Vec3& n) {
    const LocalField local(a.body, c, 250.0, 150.0);
    return traceSection(local.field(), c, n, 720);
  };
  const Section ring = section(arm.gh + 0.5 * m.upperArmLengthMm * u, u);
  const Section wrist = section(arm.wrist, fd);
  const Section fore = section(arm.elbow + 0.28 * m.forearmLengthMm * fd, fd);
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
  const LocalField armpit(a.body, arm.gh, 600.0, 300.0);
  if (const auto cc = coronalConstruction(armpit.field(), a, m)) {
    t.landmarksMm[LandmarkId::P2] = P(cc->p2);
    t.landmarksMm[LandmarkId::P3] = P(cc->p3);
    t.pointsMm["P4a_coronal"] = P(cc->p4a);
    t.pointsMm["P4b_coronal"] = P(cc->p4b);
    // The same apex for the front and the back half of the body (split at GH's coronal plane):
    // the corners of the anterior and the posterior axillary folds.
    const Eigen::AlignedBox3d box = a.body.bounds();
    if (const auto front = armpitApex(armpit.field(), a, m, arm.gh.y(), box.max().y()))
      t.pointsMm["anterior_fold_apex"] = P(*front);
    if (const auto back = armpitApex(armpit.field(), a, m, box.min().y(), arm.gh.y()))
      t.pointsMm["posterior_fold_apex"] = P(*back);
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
  t.pose["abduction_deg"] = degrees(pose.abductionRad);
  t.pose["elbow_flexion_deg"] = degrees(pose.elbowFlexionRad);
  t.pose["internal_rotation_deg"] = degrees(pose.internalRotationRad);
  t.pose["shoulder_flexion_deg"] = 0.0;
  t.pose["clavicle_elevation_deg"] =
      degrees(std::atan2(arm.gh.z() - arm.sc.z(), arm.gh.x() - arm.sc.x()));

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
