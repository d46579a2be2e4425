// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/kinematics/scissors_mechanism.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace exofit::kinematics {
namespace {

constexpr SsmLinkModel kModels[] = {SsmLinkModel::SphericalLoop, SsmLinkModel::PaperEquations};

ScissorsDesign design(double alphaDeg, int rhombi, double betaDeg = 5.0) {
  return {.alphaRad = radians(alphaDeg), .betaRad = radians(betaDeg), .rhombi = rhombi};
}

Eigen::Vector3d unskew(const Eigen::Matrix3d& s) { return {s(2, 1), s(0, 2), s(1, 0)}; }

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

TEST(Ssm, PrototypeLimits) {
  // [C19] Table 2 with n = 2 (spec §5): θ2min = 32°, θ2max = 136.75°.
  const auto lim =
      computeSsmLimits({.alphaRad = radians(35.0), .betaRad = radians(8.0), .rhombi = 2});
  ASSERT_TRUE(lim) << lim.error().message;
  EXPECT_NEAR(degrees(lim->theta2MinRad), 32.0, 1e-9);
  EXPECT_NEAR(degrees(lim->theta2MaxRad), 136.75, 0.005);
  EXPECT_NEAR(degrees(lim->theta2StretchedRad), 140.0, 1e-9);
  EXPECT_LT(lim->theta2MaxRad, lim->theta2StretchedRad);
  // The rotations [C19] quotes about the neutral 90°: 58° external, ~46° internal.
  EXPECT_NEAR(90.0 - degrees(lim->theta2MinRad), 58.0, 1e-9);
  EXPECT_NEAR(degrees(lim->theta2MaxRad) - 90.0, 46.75, 0.005);
  // φ2 at the limits maps back onto them.
  const ScissorsDesign d{.alphaRad = radians(35.0), .betaRad = radians(8.0), .rhombi = 2};
  EXPECT_NEAR(2 * ssmRhombusPitch(lim->phi2AtMaxRad, d.alphaRad), lim->theta2MaxRad, 1e-12);
  EXPECT_NEAR(2 * ssmRhombusPitch(lim->phi2AtMinRad, d.alphaRad), lim->theta2MinRad, 1e-12);
}

TEST(Ssm, InvalidDesignsAreNamed) {
  const auto code = [](ScissorsDesign d) { return validateScissorsDesign(d).error().code; };
  const auto message = [](ScissorsDesign d) { return validateScissorsDesign(d).error().message; };
  EXPECT_TRUE(validateScissorsDesign(design(35, 2)));
  EXPECT_EQ(code(design(0, 2, 0)), ErrorCode::InvalidParameters);
  EXPECT_NE(message(design(-3, 2, 0)).find("alpha"), std::string::npos);
  EXPECT_EQ(code(design(45, 2)), ErrorCode::InvalidParameters);  // 2·45·2 = 180
  EXPECT_NE(message(design(50, 2)).find("eq. 23"), std::string::npos);
  EXPECT_NE(message(design(35, 2, 35)).find("beta"), std::string::npos);  // β < α
  EXPECT_NE(message(design(35, 2, -1)).find("negative"), std::string::npos);
  EXPECT_NE(message(design(35, 0)).find("rhombi"), std::string::npos);
  ScissorsDesign r = design(35, 2);
  r.sphereRadiusMm = 0.0;
  EXPECT_NE(message(r).find("radius"), std::string::npos);
  r.sphereRadiusMm = std::nan("");
  EXPECT_EQ(code(r), ErrorCode::InvalidParameters);
  EXPECT_FALSE(computeSsmLimits(design(50, 2)));
  EXPECT_FALSE(ssmLinkLayout(design(50, 2)));
}

TEST(Ssm, ZxzForwardThenInverseIsIdentity) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(-kPi, kPi), pitch(1e-3, kPi - 1e-3);
  for (int trial = 0; trial < 5000; ++trial) {
    const SsmZxzAngles zxz{angle(rng), pitch(rng), angle(rng)};
    const Eigen::Matrix3d r = ssmOrientationFromZxz(zxz);
    const SsmIkSolution ik = ssmInverseKinematics(r);
    ASSERT_FALSE(ik.singular);
    EXPECT_NEAR(ik.zxz.theta2Rad, zxz.theta2Rad, 1e-12);
    EXPECT_NEAR(wrapAngle(ik.zxz.theta1Rad - zxz.theta1Rad), 0.0, 1e-9);
    EXPECT_NEAR(wrapAngle(ik.zxz.theta3Rad - zxz.theta3Rad), 0.0, 1e-9);
    EXPECT_LT((ssmOrientationFromZxz(ik.zxz) - r).norm(), 1e-12);
  }
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Matrix3d r = randomRotation(rng);
    EXPECT_LT((ssmOrientationFromZxz(ssmInverseKinematics(r).zxz) - r).norm(), 1e-12);
  }
}

TEST(Ssm, InverseAtTheSingularitiesStillReproducesTheOrientation) {
  for (double theta2 : {0.0, kPi}) {
    const Eigen::Matrix3d r = ssmOrientationFromZxz({0.7, theta2, -0.2});
    const SsmIkSolution ik = ssmInverseKinematics(r);
    EXPECT_TRUE(ik.singular);
    EXPECT_EQ(ik.zxz.theta3Rad, 0.0);
    EXPECT_LT((ssmOrientationFromZxz(ik.zxz) - r).norm(), 1e-12);
  }
}

TEST(Ssm, ZxzJacobianMatchesFiniteDifferencesAndItsDeterminant) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  constexpr double h = 1e-6;
  for (int trial = 0; trial < 500; ++trial) {
    const SsmZxzAngles zxz{angle(rng), angle(rng), angle(rng)};
    const Eigen::Matrix3d j = ssmZxzJacobian(zxz);
    EXPECT_NEAR(std::abs(j.determinant()), std::abs(std::sin(zxz.theta2Rad)), 1e-12);
    EXPECT_NEAR(ssmManipulabilityZxz(zxz.theta2Rad), std::abs(j.determinant()), 1e-12);
    const Eigen::Matrix3d r = ssmOrientationFromZxz(zxz);
    for (int k = 0; k < 3; ++k) {
      SsmZxzAngles plus = zxz, minus = zxz;
      double* p[] = {&plus.theta1Rad, &plus.theta2Rad, &plus.theta3Rad};
      double* m[] = {&minus.theta1Rad, &minus.theta2Rad, &minus.theta3Rad};
      *p[k] += h;
      *m[k] -= h;
      const Eigen::Matrix3d rDot =
          (ssmOrientationFromZxz(plus) - ssmOrientationFromZxz(minus)) / (2 * h);
      EXPECT_LT((unskew(rDot * r.transpose()) - j.col(k)).norm(), 1e-8);  // [C19] eq. 12
    }
  }
}

TEST(Ssm, StretchedGivesTwoAlphaPerRhombusAndFoldedGivesZero) {
  for (int n = 1; n <= 3; ++n)
    for (double alphaDeg : {10.0, 25.0, 29.0}) {
      const ScissorsDesign d = design(alphaDeg, n, 1.0);
      for (SsmLinkModel model : kModels) {
        EXPECT_NEAR(ssmZxzFromLinks({0.3, 0.0, 0.1}, d, model).theta2Rad, 2 * d.alphaRad * n,
                    1e-12);
        EXPECT_NEAR(ssmZxzFromLinks({0.3, kPi, 0.1}, d, model).theta2Rad, 0.0, 1e-7);
        // Stretched, the rhombus is a line: the diagonal leaves along the first link.
        EXPECT_NEAR(ssmZxzFromLinks({0.3, 0.0, 0.1}, d, model).theta1Rad, 0.3, 1e-12);
      }
    }
}

TEST(Ssm, LinkAnglesRoundTripThroughZxz) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> angle(-kPi, kPi), phi2(1e-3, kPi - 1e-3);
  for (int n = 1; n <= 3; ++n) {
    const ScissorsDesign d = design(25.0, n);
    for (SsmLinkModel model : kModels)
      for (int trial = 0; trial < 300; ++trial) {
        const SsmLinkAngles l{angle(rng), phi2(rng), angle(rng)};
        const auto back = ssmLinksFromZxz(ssmZxzFromLinks(l, d, model), d, model);
        ASSERT_TRUE(back);
        EXPECT_NEAR(back->phi1Rad, l.phi1Rad, 1e-9);
        EXPECT_NEAR(back->phi2Rad, l.phi2Rad, 1e-7);
        EXPECT_NEAR(back->phi6Rad, l.phi6Rad, 1e-9);
      }
  }
  const auto beyond = ssmLinksFromZxz({0.0, radians(120.0), 0.0}, design(25.0, 2));
  ASSERT_FALSE(beyond);  // 2αn = 100°
  EXPECT_EQ(beyond.error().code, ErrorCode::InvalidArgument);
}

TEST(Ssm, SphericalLoopClosesAndAgreesWithItsZxzAngles) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> angle(-kPi, kPi), phi2(0.0, kPi);
  for (int n = 1; n <= 3; ++n) {
    const ScissorsDesign d = design(28.0, n);
    for (int trial = 0; trial < 500; ++trial) {
      const SsmLinkAngles l{angle(rng), phi2(rng), angle(rng)};
      EXPECT_LT(ssmLoopClosureError(l, d.alphaRad, SsmLinkModel::SphericalLoop), 1e-12);
      const Eigen::Matrix3d byLinks = ssmOrientationFromLinks(l, d);
      const Eigen::Matrix3d byZxz = ssmOrientationFromZxz(ssmZxzFromLinks(l, d));
      EXPECT_LT((byLinks - byZxz).norm(), 1e-12);
    }
  }
}

TEST(Ssm, PaperEquationsAreConsistentOnlyInThePlanarLimit) {
  // [C19] eq. 1 walks the upper chain with the joint angle φ2 at the base vertex and −φ2 at
  // the side vertex; on a sphere that loop does not close, and eq. 1 differs from eq. 6 with
  // eqs. 3–5, although both give the same pitch (eq. 4).
  const ScissorsDesign d = design(35.0, 1);
  const SsmLinkAngles l{0.2, radians(100.0), -0.4};
  EXPECT_GT(ssmLoopClosureError(l, d.alphaRad, SsmLinkModel::PaperEquations), radians(1.0));
  const Eigen::Matrix3d eq1 = ssmOrientationEq1(l, d.alphaRad);
  EXPECT_LT((eq1 - ssmOrientationFromLinks(l, d, SsmLinkModel::PaperEquations)).norm(), 1e-14);
  const Eigen::Matrix3d eq6 =
      ssmOrientationFromZxz(ssmZxzFromLinks(l, d, SsmLinkModel::PaperEquations));
  EXPECT_GT((eq1 - eq6).norm(), 1e-2);
  EXPECT_NEAR(eq1(2, 2), eq6(2, 2), 1e-12);
  // The largest gaps for the prototype's α = 35° (docs/kinematics.md quotes them).
  double worstLoop = 0.0, worstOffset = 0.0;
  for (double phi2Deg = 0.5; phi2Deg < 180.0; phi2Deg += 0.5) {
    const SsmLinkAngles g{0.0, radians(phi2Deg), 0.0};
    worstLoop =
        std::max(worstLoop, ssmLoopClosureError(g, d.alphaRad, SsmLinkModel::PaperEquations));
    worstOffset = std::max(worstOffset, ssmHalfBaseAngle(g.phi2Rad, d.alphaRad) - g.phi2Rad / 2.0);
  }
  EXPECT_NEAR(degrees(worstLoop), 9.16, 0.01);
  EXPECT_NEAR(degrees(worstOffset), 5.71, 0.01);
  // As α → 0 the sphere becomes a plane and ψ → φ2/2.
  for (double phi2 : {0.3, 1.5, 2.9}) {
    EXPECT_NEAR(ssmHalfBaseAngle(phi2, 1e-5), phi2 / 2.0, 1e-9);
    EXPECT_GT(std::abs(ssmHalfBaseAngle(phi2, radians(35.0)) - phi2 / 2.0), 1e-3);
  }
}

TEST(Ssm, HalfBaseAngleSatisfiesTheRightTriangle) {
  // cos ψ = tan(θr/2) / tan α in the right triangle (base vertex, side vertex, centre).
  for (double alphaDeg : {10.0, 35.0, 60.0})
    for (double phi2 = 0.05; phi2 < kPi; phi2 += 0.2) {
      const double a = radians(alphaDeg);
      EXPECT_NEAR(std::cos(ssmHalfBaseAngle(phi2, a)),
                  std::tan(ssmRhombusPitch(phi2, a) / 2.0) / std::tan(a), 1e-12);
    }
}

TEST(Ssm, LinkJacobianMatchesFiniteDifferencesAndEq22) {
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> angle(-kPi, kPi), phi2(0.05, kPi - 0.05);
  constexpr double h = 1e-6;
  for (int n = 1; n <= 3; ++n) {
    const ScissorsDesign d = design(26.0, n);
    for (SsmLinkModel model : kModels)
      for (int trial = 0; trial < 200; ++trial) {
        const SsmLinkAngles l{angle(rng), phi2(rng), angle(rng)};
        const Eigen::Matrix3d j = ssmLinkJacobian(l, d, model);
        const Eigen::Matrix3d r = ssmOrientationFromLinks(l, d, model);
        for (int k = 0; k < 3; ++k) {
          SsmLinkAngles plus = l, minus = l;
          double* p[] = {&plus.phi1Rad, &plus.phi2Rad, &plus.phi6Rad};
          double* m[] = {&minus.phi1Rad, &minus.phi2Rad, &minus.phi6Rad};
          *p[k] += h;
          *m[k] -= h;
          const Eigen::Matrix3d rDot =
              (ssmOrientationFromLinks(plus, d, model) - ssmOrientationFromLinks(minus, d, model)) /
              (2 * h);
          EXPECT_LT((unskew(r.transpose() * rDot) - j.col(k)).norm(), 1e-7);  // end-effector frame
        }
        if (model == SsmLinkModel::SphericalLoop || n == 1) {
          EXPECT_NEAR(std::abs(j.determinant()), ssmManipulabilityLinks(l.phi2Rad, d), 1e-9);
        }
        if (n == 1) {
          EXPECT_NEAR(std::abs(j.determinant()),
                      std::abs(std::sin(l.phi2Rad)) * std::pow(std::sin(d.alphaRad), 2), 1e-9);
        }
      }
  }
}

TEST(Ssm, LinkJacobianIsEqs19To21ForOneRhombus) {
  const double a = radians(35.0);
  const SsmLinkAngles l{0.4, 1.1, -0.7};
  const auto rz = [](double t) {
    return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  };
  const auto rx = [](double t) {
    return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()).toRotationMatrix();
  };
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d j1 =
      (rz(l.phi2Rad) * rx(a) * rz(-l.phi2Rad) * rx(a) * rz(l.phi6Rad)).transpose() * ez;
  const Eigen::Vector3d j2 = (rx(a) * rz(-l.phi2Rad) * rx(a) * rz(l.phi6Rad)).transpose() * ez -
                             (rx(a) * rz(l.phi6Rad)).transpose() * ez;
  const Eigen::Matrix3d j = ssmLinkJacobian(l, {.alphaRad = a, .betaRad = 0.0, .rhombi = 1},
                                            SsmLinkModel::PaperEquations);
  EXPECT_LT((j.col(0) - j1).norm(), 1e-14);
  EXPECT_LT((j.col(1) - j2).norm(), 1e-14);
  EXPECT_EQ(j.col(2), ez);
}

TEST(Ssm, LinkManipulabilityVanishesOnlyWhenFoldedOrStretched) {
  const ScissorsDesign d = design(35.0, 2, 8.0);
  EXPECT_NEAR(ssmManipulabilityLinks(0.0, d), 0.0, 1e-12);
  EXPECT_NEAR(ssmManipulabilityLinks(kPi, d), 0.0, 1e-12);
  for (double phi2 = 0.05; phi2 < kPi - 0.05; phi2 += 0.05) {
    EXPECT_GT(ssmManipulabilityLinks(phi2, d), 1e-3);
  }
}

TEST(Ssm, PrototypeSingularitiesLieOutsideItsTravel) {
  const ScissorsDesign d{.alphaRad = radians(35.0), .betaRad = radians(8.0), .rhombi = 2};
  const auto lim = computeSsmLimits(d);
  const auto s = ssmSingularities(*lim);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].name, "folded");
  EXPECT_NEAR(degrees(s[0].marginRad), 32.0, 1e-9);
  EXPECT_EQ(s[1].name, "stretched");
  EXPECT_NEAR(degrees(s[1].marginRad), 140.0 - 136.75, 0.005);
  EXPECT_EQ(s[2].name, "gimbal_lock");
  EXPECT_FALSE(s[2].phi2Rad.has_value());
  for (const SsmSingularity& x : s) {
    EXPECT_FALSE(x.withinLimits) << x.name;
  }
  // Without bearings (β = 0) the ideal mechanism reaches both ends of its travel.
  const auto ideal = ssmSingularities(*computeSsmLimits(design(35.0, 2, 0.0)));
  EXPECT_TRUE(ideal[0].withinLimits);
  EXPECT_TRUE(ideal[1].withinLimits);
}

TEST(Ssm, LinkLayoutOfNRhombi) {
  for (int n = 1; n <= 4; ++n) {
    const auto links = ssmLinkLayout(design(20.0, n));
    ASSERT_TRUE(links);
    int crossing = 0;
    for (const SsmLink& l : *links) {
      if (l.jointsAtRad.size() == 3) {
        ++crossing;
        EXPECT_NEAR(l.arcRad, radians(40.0), 1e-12);
      } else {
        EXPECT_NEAR(l.arcRad, radians(20.0), 1e-12);
      }
    }
    EXPECT_EQ(static_cast<int>(links->size()), 4 + 2 * (n - 1));
    EXPECT_EQ(crossing, 2 * (n - 1));
    // Consecutive links of one chain meet at a joint, so their layers alternate; the two
    // chains' k-th links cross or meet, so they differ too.
    const std::size_t perChain = links->size() / 2;
    for (std::size_t k = 0; k < perChain; ++k) {
      EXPECT_NE((*links)[k].layer, (*links)[perChain + k].layer);
      if (k > 0) {
        EXPECT_NE((*links)[k].layer, (*links)[k - 1].layer);
      }
    }
  }
}

}  // namespace
}  // namespace exofit::kinematics

namespace exofit::kinematics {
namespace {

TEST(Ssm, AnalysisSpansTheTravelAndFindsItsWeakestPoint) {
  const ScissorsDesign d{.alphaRad = radians(35.0), .betaRad = radians(8.0), .rhombi = 2};
  const auto a = computeSsmAnalysis(d, {.samples = 41});
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_EQ(a->samples.size(), 41u);
  EXPECT_NEAR(a->samples.front().theta2Rad, a->limits.theta2MinRad, 1e-12);
  EXPECT_NEAR(a->samples.back().theta2Rad, a->limits.theta2MaxRad, 1e-12);
  EXPECT_NEAR(degrees(a->externalRotationRad), 58.0, 1e-9);
  for (const SsmRangeSample& s : a->samples) {
    EXPECT_NEAR(s.manipulabilityZxz, std::abs(std::sin(s.theta2Rad)), 1e-12);
    EXPECT_GE(s.manipulabilityLinks, a->leastManipulable.manipulabilityLinks);
    EXPECT_NEAR(2 * ssmRhombusPitch(s.phi2Rad, d.alphaRad), s.theta2Rad, 1e-9);
  }
  // Near full stretch dθ2/dφ2 → 0: the weakest point is the θ2max end.
  EXPECT_NEAR(a->leastManipulable.theta2Rad, a->limits.theta2MaxRad, 1e-12);
  EXPECT_EQ(a->links.size(), 6u);
  EXPECT_FALSE(computeSsmAnalysis(design(35.0, 2, 35.0)));
}

}  // namespace
}  // namespace exofit::kinematics
