// SPDX-License-Identifier: GPL-3.0-or-later
// The limb-axis fit from cross-sections (landmarks/src/arm_geometry.h), on point sets whose truth
// is known by construction.
#include "arm_geometry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

namespace exofit {
namespace {

using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

// Surface points of a tube of radius r around the segment a→b, every `step` mm, with noise σ.
void addTube(std::vector<Vector3d>& out, const Vector3d& a, const Vector3d& b, double r,
             double step, double sigma, std::mt19937& g) {
  std::normal_distribution<double> n(0.0, sigma);
  const Vector3d d = (b - a).normalized(), e1 = d.unitOrthogonal(), e2 = d.cross(e1);
  const double len = (b - a).norm();
  for (double t = 0.0; t <= len; t += step)
    for (double phi = 0.0; phi < 2.0 * kPi; phi += step / r) {
      const double rr = r + n(g);
      out.push_back(a + t * d + rr * (std::cos(phi) * e1 + std::sin(phi) * e2));
    }
}

struct Arm {
  Vertices points;
  std::vector<int> members;
};

Arm toArm(const std::vector<Vector3d>& pts) {
  Arm a;
  a.points.resize(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    a.points.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
    a.members.push_back(static_cast<int>(i));
  }
  return a;
}

double degreesBetween(const Vector3d& a, const Vector3d& b) {
  return std::acos(std::clamp(std::abs(a.normalized().dot(b.normalized())), 0.0, 1.0)) * 180.0 /
         kPi;
}

// An upper arm (radius 45 mm, 300 mm long) bent 90° at the elbow into a forearm (radius 38 mm)
// that fills the crook: sections near the elbow cut both tubes. The fitted humeral axis must
// stay on the upper arm's own line, as the least-squares line through every section centre
// does not (it tilts by several degrees toward the forearm).
TEST(LimbAxis, ForearmInTheCrookOfTheElbowDoesNotTiltTheHumerus) {
  std::mt19937 g(7);
  const Vector3d shoulder(0, 0, 0), elbow(0, 0, -300), hand(0, 250, -300);
  std::vector<Vector3d> pts;
  addTube(pts, shoulder, elbow, 45.0, 3.0, 1.0, g);
  addTube(pts, elbow, hand, 38.0, 3.0, 1.0, g);
  const Arm arm = toArm(pts);
  // A coarse elbow 30 mm down the forearm, as the centre-line skeleton gives it.
  const Vector3d coarseElbow = elbow + Vector3d(0, 30, 0);
  const auto axis = landmarks::detail::fitLimbAxis(
      arm.points, arm.members, shoulder + Vector3d(0, 0, -60), coarseElbow, 0.1, 0.95);
  EXPECT_LT(degreesBetween(axis.direction, elbow - shoulder), 0.7);
  const Vector3d off =
      (elbow - axis.point) - (elbow - axis.point).dot(axis.direction) * axis.direction;
  EXPECT_LT(off.norm(), 2.5) << "the axis misses the elbow centre by " << off.norm() << " mm";
  EXPECT_NEAR(axis.radiusMm, 45.0, 1.5);
}

// With nothing beside the limb every section is kept and the axis is the tube's.
TEST(LimbAxis, AStraightTubeKeepsEverySection) {
  std::mt19937 g(3);
  const Vector3d a(10, -20, 5), b(10 + 60, -20 + 40, 5 - 280);
  std::vector<Vector3d> pts;
  addTube(pts, a, b, 40.0, 3.0, 0.5, g);
  const Arm arm = toArm(pts);
  const auto axis = landmarks::detail::fitLimbAxis(arm.points, arm.members, a, b, 0.1, 0.9);
  EXPECT_LT(degreesBetween(axis.direction, b - a), 0.3);
  EXPECT_LT(axis.rmsMm, 1.0);
  EXPECT_GE(axis.sections, 25);
}

}  // namespace
}  // namespace exofit
