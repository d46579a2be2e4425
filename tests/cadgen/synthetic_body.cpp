// SPDX-License-Identifier: GPL-3.0-or-later
#include "synthetic_body.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "exofit/cadgen/implicit_mesher.h"

namespace exofit::test {

namespace {

using Vec = Eigen::Vector3d;

double capsule(const Vec& p, const Vec& a, const Vec& b, double ra, double rb) {
  const Vec e = b - a;
  const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (p - a - t * e).norm() - (ra + t * (rb - ra));
}

double smoothUnion(double a, double b, double k) {
  const double h = std::clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
  return b + (a - b) * h - k * h * (1.0 - h);
}

}  // namespace

SyntheticSubject syntheticSubject(double voxelMm, const std::vector<LooseBall>& balls) {
  const double s = std::sin(35.0 * std::numbers::pi / 180.0),
               c = std::cos(35.0 * std::numbers::pi / 180.0);
  const Vec gh(185, 0, 460);
  const Vec a3(s, 0, -c);
  const Vec elbow = gh + 290.0 * a3;
  const Vec wrist = elbow + Vec(0, 250, 0);
  const auto body = [=](const Vec& p) {
    double f =
        cadgen::boxDistance(p, Vec(0, 0, 375), Eigen::Matrix3d::Identity(), Vec(110, 45, 165)) -
        60.0;
    f = smoothUnion(f, capsule(p, Vec(0, 0, 520), Vec(0, 0, 620), 55, 52), 25.0);
    f = smoothUnion(f, (p - gh).norm() - 52.0, 25.0);
    f = smoothUnion(f, capsule(p, gh, elbow, 46, 40), 20.0);
    f = smoothUnion(f, capsule(p, elbow, wrist, 40, 28), 12.0);
    for (const LooseBall& b : balls) f = std::min(f, (p - b.centreMm).norm() - b.radiusMm);
    return f;
  };
  Eigen::AlignedBox3d bounds(Vec(-180, -120, 140), Vec(420, 300, 680));
  for (const LooseBall& b : balls) {
    bounds.extend(b.centreMm + Vec::Constant(b.radiusMm + 10.0));
    bounds.extend(b.centreMm - Vec::Constant(b.radiusMm + 10.0));
  }
  const Result<Mesh> mesh = cadgen::meshImplicit(
      {.signedDistanceMm = body, .boundsMm = bounds, .lipschitz = 1.2}, {.voxelMm = voxelMm});
  SyntheticSubject subject;
  subject.skin = *mesh;
  cadgen::PartLayout& l = subject.layout;
  l.subjectId = "synthetic_right";
  l.side = Side::Right;
  const Vec y = Vec::UnitY();
  l.axes.a1 = {Vec(25, 100, 455), y};             // through the SC bulge, ⟂ coronal plane
  l.axes.a2 = {Vec(165, 0, 440), y};              // through P4, ⟂ coronal plane
  l.axes.a3 = {gh, a3};                           // GH → elbow
  l.axes.a4 = {gh, y.cross(a3).normalized()};     // ⟂ A2 and A3 through GH
  l.axes.a5 = {elbow, a3.cross(y).normalized()};  // ⟂ the shoulder rotation plane
  l.joints.scMm = Vec(25, 85, 455);
  l.joints.ghMm = gh;
  l.joints.elbowMm = elbow;
  l.joints.wristMm = wrist;
  l.upperArmHalfThicknessMm = 44.0;  // the capsule's radius at mid-arm
  l.ringPositionMm = 145.0;
  l.ringClearanceMm = 3.0;
  return subject;
}

}  // namespace exofit::test
