// SPDX-License-Identifier: GPL-3.0-or-later
#include "mannequin_anatomy.h"

#include <cmath>
#include <numbers>

#include "mannequin_measure.h"
#include "mannequin_random.h"

namespace exofit::mannequin::detail {

namespace {

using std::numbers::pi;
using M3 = Eigen::Matrix3d;

M3 rotation(const Vec3& axis, double angleRad) {
  return Eigen::AngleAxisd(angleRad, axis.normalized()).toRotationMatrix();
}

Profile profile(std::vector<double> s, std::vector<double> v) {
  return Profile(std::move(s), std::move(v));
}

// Columns (x, y, z) from two directions: z exactly, y made orthogonal to it.
M3 axesFromZY(const Vec3& z, const Vec3& yHint) {
  const Vec3 zn = z.normalized();
  const Vec3 y = (yHint - yHint.dot(zn) * zn).normalized();
  M3 a;
  a << y.cross(zn), y, zn;
  return a;
}

void add(ImplicitBody& b, Primitive p, double k, std::string name, Blend op = Blend::Union) {
  b.add(Node{std::move(p), op, k, std::move(name)});
}

// A smooth prominence of `heightMm` on what `b` holds so far, over the ellipsoid support.
void bump(ImplicitBody& b, const Vec3& centre, const M3& axes, const Vec3& radii, double heightMm,
          std::string name) {
  b.add(Node{ellipsoid(centre, axes, radii), Blend::Bump, heightMm, std::move(name)});
}

// Where the ray from `from` (inside) along `dir` leaves what `b` holds so far; `from` itself
// when it is not inside (checked inputs never get there; a safe fallback).
Vec3 skinPoint(const ImplicitBody& b, const Vec3& from, const Vec3& dir) {
  const Field f = [&b](const Vec3& p) { return b.evaluate(p); };
  const auto t = exitDistance(f, from, dir.normalized(), 800.0);
  return t ? Vec3(from + *t * dir.normalized()) : from;
}

// The trunk: a lofted superellipse from below the cut to the shoulders, with abdomen,
// pectorals, breasts and the spinal furrow. Returns the trunk loft (its frame is the model
// frame shifted by (0, yAxis, 0)) so other parts can sit on its surface.
Loft addTrunk(ImplicitBody& out, const Anthropometry& m, const ShapeFactors& f,
              const Calibration& c, const Levels& lv, double yAxis) {
  const double H = m.suprasternaleHeightMm;
  const double sD = m.chestDepthMm / 251.4 * c.chestDepth;
  const double hw = 0.5 * m.waistBreadthMm, hc = 0.5 * m.chestBreadthMm * c.chestWidth;
  const std::vector<double> zeta{-0.36,  -0.315, -0.27, -0.20, -0.128,
                                 -0.075, -0.035, 0.0,   0.015, 0.03};
  std::vector<double> z;
  for (double v : zeta) z.push_back(v * H);
  z[4] = lv.zChest;
  const double k = f.backCurve;
  // Front and back of the trunk on the midline (y of the skin, mm), male median shape; the depth
  // scale applies from the chest down, the notch region keeps its absolute shape.
  const std::vector<double> front{40, 40, 42, 46, 50, 44, 32, 9, -4, -14};
  const std::vector<double> back{-178,     -172,     -158, -172, -194,
                                 -198 * k, -186 * k, -150, -132, -114};
  std::vector<double> yPos, yNeg;
  for (size_t i = 0; i < z.size(); ++i) {
    const double s = i <= 5 ? sD : i == 6 ? 0.5 * (1.0 + sD) : 1.0;
    yPos.push_back(front[i] * s - yAxis);
    yNeg.push_back(yAxis - back[i] * s);
  }
  const std::vector<double> width{1.07 * hw, 1.06 * hw, hw,        0.45 * hw + 0.55 * hc,
                                  hc,        1.10 * hc, 1.06 * hc, 0.90 * hc,
                                  0.76 * hc, 0.56 * hc};
  Loft trunk;
  trunk.s0 = z.front();
  trunk.s1 = 0.03 * H;
  trunk.xPos = trunk.xNeg = profile(z, width);
  trunk.yPos = profile(z, yPos);
  trunk.yNeg = profile(z, yNeg);
  trunk.exponent = profile(z, {2.3, 2.3, 2.3, 2.3, 2.3, 2.4, 2.5, 2.6, 2.6, 2.6});
  const double b = 0.3 * (f.backFlatness - 1.0);
  trunk.exponentNeg =
      profile(z, {2.8 + b, 2.8 + b, 2.8 + b, 3.0 + b, 3.1 + b, 3.1 + b, 3.0 + b, 2.8, 2.6, 2.6});
  trunk.endRounding = 45.0;
  add(out, loft(Vec3(0, yAxis, 0), M3::Identity(), trunk), 0.0, "trunk");

  const auto frontAt = [&](double x, double zz) { return yAxis + trunk.surfaceY(x, zz, true); };
  const double C = m.chestBreadthMm;
  const Vec3 belly = skinPoint(out, Vec3(0, yAxis, -0.26 * H), Vec3::UnitY());
  bump(out, belly, M3::Identity(), Vec3(0.36 * C, 50, 0.09 * H), 6.0 * f.abdomen, "abdomen");
  for (double side : {1.0, -1.0}) {
    const double zp = -0.095 * H, xp = 0.24 * C;
    const Vec3 chest = skinPoint(out, Vec3(side * xp, yAxis, zp), Vec3::UnitY());
    bump(out, chest, rotation(Vec3::UnitY(), -side * 0.30), Vec3(0.28 * C, 45, 0.055 * H),
         9.0 * f.pectoral, "pectoral");
    if (m.bustProminenceMm > 0.5) {
      const double xb = 0.31 * C;
      const double wall = frontAt(xb, lv.zChest);
      add(out,
          ellipsoid(Vec3(side * xb, wall - 28, lv.zChest + 10), M3::Identity(),
                    Vec3(0.21 * C, m.bustProminenceMm + 28, 0.19 * C)),
          28.0, "breast");
    }
  }
  // Spinal furrow between the erector muscles: a shallow groove along the back's midline.
  std::vector<Vec3> spine;
  for (double zz = -0.36; zz <= 0.0; zz += 0.03)
    spine.push_back(skinPoint(out, Vec3(0, yAxis, zz * H), -Vec3::UnitY()));
  out.add(Node{tube(std::move(spine), 28.0), Blend::Bump, -3.0, "spinal furrow"});
  return trunk;
}

// Neck, sternocleidomastoids, trapezius, clavicles, acromions and the SC bulges, both sides.
void addShoulderGirdle(ImplicitBody& out, const Anthropometry& m, const ShapeFactors& f,
                       const Levels& lv, const ArmSkeleton& arm) {
  const double H = m.suprasternaleHeightMm, B = m.biacromialBreadthMm, D = m.chestDepthMm;
  const double sC = m.chestBreadthMm / 289.0;
  const double tilt = 12.0 * pi / 180.0;
  const Vec3 neckAxis(0, std::sin(tilt), std::cos(tilt));
  Loft neck;
  neck.s0 = 0.0;
  neck.s1 = 0.16 * H;
  const std::vector<double> s{0.0, 0.05 * H, 0.16 * H};
  const double g = f.neck * std::sqrt(sC);
  neck.xPos = neck.xNeg = profile(s, {56 * g, 52 * g, 50 * g});
  neck.yPos = profile(s, {56 * g, 54 * g, 52 * g});
  neck.yNeg = profile(s, {60 * g, 57 * g, 55 * g});
  neck.exponent = profile(s, {2.0, 2.0, 2.0});
  neck.endRounding = 10.0;
  add(out, loft(Vec3(0, -0.27 * D, -0.02 * H), axesFromZY(neckAxis, Vec3::UnitY()), neck), 40.0,
      "neck");
  const Vec3 sc = arm.sc, gh = arm.gh;
  const double zA = lv.acromionZ;
  for (double side : {1.0, -1.0}) {
    const auto X = [side](Vec3 v) {
      v.x() *= side;
      return v;
    };
    add(out,
        roundCone(X(Vec3(sc.x() - 7, sc.y() + 3, 6)), 10.0, X(Vec3(0.13 * B, -0.24 * D, 0.10 * H)),
                  13.0),
        14.0, "sternocleidomastoid");
    add(out,
        roundCone(X(Vec3(0.11 * B, -0.32 * D, 0.012 * H)), 42.0 * f.trapezius,
                  X(Vec3(0.43 * B, gh.y() - 6, zA - 16)), 24.0),
        40.0, "trapezius");
    add(out, ellipsoid(X(Vec3(0.5 * B - 11, gh.y() + 2, zA - 9)), M3::Identity(), Vec3(13, 20, 9)),
        10.0, "acromion");
  }
  for (double side : {1.0, -1.0}) {
    // Clavicle: a bony ridge 3 mm proud of the soft tissue, placed on the skin found by rays
    // antero-superiorly from inside the shoulder girdle.
    const Vec3 up = Vec3(0, 1, 1).normalized();
    const double xs[] = {sc.x() + 6, 0.23 * B, 0.43 * B};
    const double radii[] = {10.0, 9.0, 8.0};
    Vec3 centres[3];
    for (int i = 0; i < 3; ++i) {
      const double w = i / 2.0;
      const Vec3 inside(side * xs[i], (1 - w) * sc.y() + w * gh.y() - 25, zA - 30);
      centres[i] = skinPoint(out, inside, up) - up * (radii[i] - 3.0);
    }
    add(out, roundCone(centres[0], radii[0], centres[1], radii[1]), 14.0, "clavicle medial");
    add(out, roundCone(centres[1], radii[1], centres[2], radii[2]), 14.0, "clavicle lateral");
  }
  // The SC-joint bulges either side of the notch, centred on the antero-posterior line through
  // each joint (so P1, the bulge's apex, lies on A1).
  for (double side : {1.0, -1.0}) {
    const Vec3 joint(side * sc.x(), sc.y(), sc.z());
    const Vec3 apex = skinPoint(out, joint, Vec3::UnitY());
    bump(out, apex, M3::Identity(), Vec3(32, 24, 26) * (B / 415.0), 4.0 * f.scBulge, "SC bulge");
  }
  // The jugular notch: a pit between the two bulges at the top of the manubrium.
  const Vec3 notch = skinPoint(out, Vec3(0, sc.y(), sc.z()), Vec3::UnitY());
  bump(out, notch + Vec3(0, 0, 6), M3::Identity(), Vec3(18, 26, 20) * (B / 415.0), -6.0,
       "jugular notch");
}

// One right arm on `arm`'s skeleton: deltoid, axillary folds, upper arm, elbow bones, forearm
// and hand.
void addArm(ImplicitBody& out, const Anthropometry& m, const ShapeFactors& f, const Calibration& c,
            const ArmSkeleton& arm, const Loft& trunk, double yAxis) {
  const double d3 = m.upperArmLengthMm, d4 = m.forearmLengthMm, C = m.chestBreadthMm;
  const double H = m.suprasternaleHeightMm;
  const double R = m.upperArmCircumferenceMm / (2 * pi) * c.upperArm;
  const Vec3 lat = arm.upperArm.col(0), ant = arm.upperArm.col(1), dist = arm.distal();
  const Vec3& gh = arm.gh;
  const double trunkFront = yAxis + trunk.surfaceY(0.36 * C, -0.10 * H, true);
  const double trunkBack = yAxis + trunk.surfaceY(0.36 * C, -0.11 * H, false);
  // Upper arm: local x medial, y anterior, z distal.
  M3 ua;
  ua << -lat, ant, dist;
  const double dR = (m.bideltoidBreadthMm / 2 - gh.x()) * c.deltoid;
  add(out,
      ellipsoid(gh + lat * (0.20 * dR) + dist * (0.14 * d3 * f.deltoid), ua,
                Vec3(0.85 * dR, 0.95 * dR, 0.26 * d3 * f.deltoid)),
      25.0, "deltoid");
  // The roof of the armpit: soft tissue between the chest wall and the humeral head that closes
  // the axilla above the folds.
  add(out,
      ellipsoid(gh - lat * (0.45 * R) + dist * (0.10 * d3) - Vec3(0, 0, 10), ua,
                Vec3(0.75 * R, 0.80 * R, 0.30 * d3)),
      35.0, "axilla roof");
  const double foldShift = f.foldHeight;
  add(out,
      roundCone(Vec3(0.36 * C, trunkFront - 22, -0.10 * H), 22.0 * f.folds,
                gh + dist * (0.26 * d3 + foldShift) + ant * (0.35 * R) - lat * (0.35 * R),
                18.0 * f.folds),
      35.0, "anterior axillary fold");
  add(out,
      roundCone(Vec3(0.36 * C, trunkBack + 26, -0.11 * H), 26.0 * f.folds,
                gh + dist * (0.28 * d3 + foldShift) - ant * (0.45 * R) - lat * (0.30 * R),
                20.0 * f.folds),
      35.0, "posterior axillary fold");
  const std::vector<double> s{-0.15 * d3, 0.0,       0.15 * d3, 0.30 * d3, 0.50 * d3,
                              0.65 * d3,  0.80 * d3, 0.92 * d3, 1.0 * d3,  1.07 * d3};
  const double t = f.armTaper;
  const auto taper = [t](std::vector<double> v) {
    for (size_t i = 6; i < v.size(); ++i) v[i] *= t;
    return v;
  };
  Loft upper;
  upper.s0 = s.front();
  upper.s1 = s.back();
  upper.xPos =
      profile(s, taper({0.60, 0.74, 0.80, 0.84, 0.88, 0.86, 0.80, 0.74, 0.72, 0.60})).scaled(R);
  upper.xNeg =
      profile(s, taper({0.60, 0.76, 0.80, 0.82, 0.86, 0.82, 0.76, 0.72, 0.70, 0.55})).scaled(R);
  upper.yPos =
      profile(s, taper({0.60, 0.78, 0.84, 0.92, 1.02, 1.05, 0.98, 0.80, 0.60, 0.48})).scaled(R);
  upper.yNeg =
      profile(s, taper({0.60, 0.82, 0.90, 1.02, 1.08, 1.02, 0.88, 0.70, 0.58, 0.50})).scaled(R);
  upper.exponent = profile({s.front(), s.back()}, {2.0, 2.0});
  upper.endRounding = 15.0;
  add(out, loft(gh, ua, upper), 25.0, "upper arm");

  // Forearm: local x toward the palm (medial at mid-pronation), y thumb side, z distal.
  const Vec3& e = arm.elbow;
  const Vec3 fd = arm.forearmDistal(), thumb = arm.forearm.col(1);
  M3 fa;
  fa << thumb.cross(fd), thumb, fd;
  const double Rf = m.forearmCircumferenceMm / (2 * pi) * c.forearm;
  const double Rw = m.wristCircumferenceMm / (2 * pi) * c.wrist;
  const std::vector<double> fs{-0.10 * d4, 0.0,       0.15 * d4, 0.28 * d4, 0.45 * d4,
                               0.65 * d4,  0.85 * d4, 1.0 * d4,  1.03 * d4};
  const auto mix = [&](double a, double b) { return 0.5 * (a * Rf + b * Rw); };
  Loft fore;
  fore.s0 = fs.front();
  fore.s1 = fs.back();
  fore.yPos = profile(fs, {0.55 * Rf, 0.85 * Rf, 1.05 * Rf, 1.06 * Rf, 0.98 * Rf, mix(0.85, 1.12),
                           1.14 * Rw, 1.12 * Rw, 1.07 * Rw});
  fore.yNeg = profile(fs, {0.55 * Rf, 0.85 * Rf, 1.05 * Rf, 1.06 * Rf, 0.98 * Rf, mix(0.85, 1.10),
                           1.10 * Rw, 1.08 * Rw, 1.03 * Rw});
  fore.xPos = profile(fs, {0.55 * Rf, 0.85 * Rf, 0.96 * Rf, 0.93 * Rf, 0.84 * Rf, mix(0.80, 0.84),
                           0.82 * Rw, 0.78 * Rw, 0.76 * Rw});
  fore.xNeg = fore.xPos;
  fore.exponent = profile({fs.front(), fs.back()}, {2.0, 2.0});
  fore.endRounding = 8.0;
  add(out, loft(e, fa, fore), 16.0, "forearm");

  // Bony landmarks of the elbow as prominences on the skin: the epicondyles at the ends of the
  // flexion axis, the olecranon on the humeral axis A3 beyond the elbow centre.
  const double bony = f.olecranon;
  bump(out, skinPoint(out, e, -lat), ua, Vec3(20, 24, 24), 4.0 * bony, "medial epicondyle");
  bump(out, skinPoint(out, e, lat), ua, Vec3(20, 24, 24), 2.0 * bony, "lateral epicondyle");
  bump(out, skinPoint(out, e, dist), ua, Vec3(24, 24, 24), 5.0 * bony, "olecranon");

  // Hand in line with the forearm, palm toward local +x, thumb toward +y: a flattened loft from
  // the wrist to the finger tips (fingers together) and a thumb.
  const double L = m.handLengthMm;
  const Vec3& w = arm.wrist;
  const Vec3 palmSide = fa.col(0);
  const std::vector<double> hs{0.0, 0.08 * L, 0.20 * L, 0.45 * L, 0.60 * L, 0.85 * L, 1.0 * L};
  Loft hand;
  hand.s0 = 0.02 * L;
  hand.s1 = 0.97 * L;
  hand.yPos = profile(hs, {1.05 * Rw, 0.5 * (1.05 * Rw + 0.21 * L), 0.22 * L, 0.24 * L, 0.22 * L,
                           0.19 * L, 0.14 * L});
  hand.yNeg = profile(hs, {1.00 * Rw, 0.5 * (1.00 * Rw + 0.20 * L), 0.21 * L, 0.22 * L, 0.20 * L,
                           0.16 * L, 0.11 * L});
  hand.xPos = profile(hs, {0.74 * Rw, 0.5 * (0.74 * Rw + 0.085 * L), 0.085 * L, 0.08 * L, 0.065 * L,
                           0.05 * L, 0.04 * L});
  hand.xNeg = profile(hs, {0.74 * Rw, 0.5 * (0.74 * Rw + 0.075 * L), 0.075 * L, 0.07 * L, 0.06 * L,
                           0.05 * L, 0.04 * L});
  hand.exponent = profile({0.0, L}, {2.0, 2.0});
  hand.endRounding = 0.035 * L;
  add(out, loft(w, fa, hand), 12.0, "hand");
  add(out,
      roundCone(w + fd * (0.12 * L) + thumb * (0.13 * L) + palmSide * (0.03 * L), 0.07 * L,
                w + fd * (0.42 * L) + thumb * (0.25 * L) + palmSide * (0.08 * L), 0.045 * L),
      10.0, "thumb");
}

}  // namespace

ShapeFactors shapeFactors(std::optional<std::uint64_t> seed) {
  ShapeFactors f;
  if (!seed) return f;
  SeededNormal r(*seed, kShapeStream);
  const auto draw = [&r](double sigma) { return 1.0 + sigma * r.truncatedNormal(2.5); };
  f.pectoral = draw(0.15);
  f.deltoid = draw(0.06);
  f.scBulge = draw(0.10);
  f.abdomen = draw(0.25);
  f.trapezius = draw(0.08);
  f.backFlatness = draw(0.30);
  f.folds = draw(0.08);
  f.neck = draw(0.04);
  f.olecranon = draw(0.10);
  f.backCurve = draw(0.02);
  f.foldHeight = 8.0 * r.truncatedNormal(2.5);
  f.armTaper = draw(0.04);
  return f;
}

double ghDropMm(const Anthropometry& m) {
  return (m.acromialHeightMm - m.suprasternaleHeightMm) - 0.131 * m.upperArmLengthMm;
}

ArmSkeleton armSkeleton(const Anthropometry& m, double abd, double flex, double introt) {
  const double B = m.biacromialBreadthMm;
  ArmSkeleton a;
  a.sc = Vec3(0.053 * B, -0.01 * B, 0.0);
  const double dz = ghDropMm(m);
  const double dx = std::sqrt(std::max(m.clavicleLengthMm * m.clavicleLengthMm - dz * dz, 1.0));
  a.gh = Vec3(a.sc.x() + dx, -0.18 * m.chestDepthMm, dz);
  // Abduction turns the hanging humerus (−z) toward +x about the antero-posterior axis; internal
  // rotation then turns it about its own axis so the flexed forearm swings toward the trunk.
  const M3 abduct = rotation(Vec3::UnitY(), -abd);
  const Vec3 distal = abduct * Vec3(0, 0, -1);
  const M3 upper = rotation(distal, -introt) * abduct;
  a.upperArm = upper;  // home columns: lateral +x, anterior +y, proximal +z
  a.elbow = a.gh + m.upperArmLengthMm * a.distal();
  a.forearm = upper * rotation(Vec3::UnitX(), flex);
  a.wrist = a.elbow + m.forearmLengthMm * a.forearmDistal();
  return a;
}

Anatomy buildAnatomy(const Anthropometry& m, const MannequinPose& pose, const ShapeFactors& f,
                     const Calibration& c, Parts parts) {
  Anatomy a;
  const double H = m.suprasternaleHeightMm;
  a.levels.zChest = -0.128 * H - 0.4 * m.bustProminenceMm;
  a.levels.zCut = -0.315 * H;
  a.levels.zNeckTop = 0.075 * H;
  a.levels.acromionZ = m.acromialHeightMm - m.suprasternaleHeightMm;
  a.levels.upperArmMeanRadius = m.upperArmCircumferenceMm / (2 * pi);
  a.scanned = armSkeleton(m, pose.abductionRad, pose.elbowFlexionRad, pose.internalRotationRad);
  const ArmSkeleton hangingRight = armSkeleton(m, 15.0 * pi / 180, 5.0 * pi / 180, 0.0);
  const double yAxis = -0.30 * m.chestDepthMm;
  const Loft trunk = addTrunk(a.body, m, f, c, a.levels, yAxis);
  addShoulderGirdle(a.body, m, f, a.levels, a.scanned);
  if (parts == Parts::All) {
    addArm(a.body, m, f, c, a.scanned, trunk, yAxis);
    ImplicitBody other;
    addArm(other, m, f, c, hangingRight, trunk, yAxis);
    a.body.append(other.mirroredX());
  }
  const Eigen::Matrix3d mirror = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  a.hanging = hangingRight;
  for (Vec3* p : {&a.hanging.sc, &a.hanging.gh, &a.hanging.elbow, &a.hanging.wrist})
    *p = mirror * *p;
  a.hanging.upperArm = mirror * hangingRight.upperArm;  // mirrored columns (det −1)
  a.hanging.forearm = mirror * hangingRight.forearm;
  add(a.body, halfSpace(Vec3(0, 0, a.levels.zCut), -Vec3::UnitZ()), 6.0, "cut below the waist",
      Blend::Intersect);
  add(a.body, halfSpace(Vec3(0, 0, a.levels.zNeckTop), Vec3::UnitZ()), 8.0, "neck stump",
      Blend::Intersect);
  return a;
}

}  // namespace exofit::mannequin::detail
