// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/scissors_mechanism.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>
#include <string>

namespace exofit::cadgen {
namespace {

using std::numbers::pi;
constexpr double kDeg = pi / 180.0;

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

ScissorsDesign design(double alphaDeg, double betaDeg, int n, double radius = 120.0) {
  ScissorsDesign d;
  d.alphaRad = alphaDeg * kDeg;
  d.betaRad = betaDeg * kDeg;
  d.rhombi = n;
  d.innerRadiusMm = radius;
  return d;
}

TEST(ScissorsMechanism, PrototypeLimitsFromTheFormulas) {
  // [C19] Table 2: α 35°, β 8°, two rhombi → θ2 ∈ [32°, 136.75°].
  const ScissorsDesign d = design(35, 8, 2);
  EXPECT_NEAR(theta2MinFormulaRad(d) / kDeg, 32.0, 1e-12);
  EXPECT_NEAR(theta2MaxFormulaRad(d) / kDeg, 136.75, 0.01);
}

TEST(ScissorsMechanism, JointsKeepTheLinkArcsInEveryPose) {
  const Result<ScissorsLayout> l = layoutScissors(design(28, 6, 3));
  ASSERT_TRUE(l) << l.error().message;
  std::mt19937 rng(7);
  // Any pitch the ideal mechanism reaches: below full stretch 2αn = 168°.
  std::uniform_real_distribution<double> any(-pi, pi), pitch(5 * kDeg, 167 * kDeg);
  for (int trial = 0; trial < 50; ++trial) {
    const ScissorsPose pose{any(rng), pitch(rng), any(rng)};
    const std::vector<Eigen::Vector3d> dirs = jointDirections(*l, pose);
    for (const ScissorsLink& link : l->links) {
      if (link.mount) continue;
      const double span = 0.5 * l->design.alphaRad * double(link.joints.size() == 3 ? 4 : 2);
      const Eigen::Vector3d& a = dirs[std::size_t(link.joints.front())];
      const Eigen::Vector3d& b = dirs[std::size_t(link.joints.back())];
      EXPECT_NEAR(angle(a, b), span, 1e-9) << link.name;
      if (link.joints.size() == 3) {  // a long link crosses its middle joint on one great circle
        const Eigen::Vector3d& m = dirs[std::size_t(link.joints[1])];
        EXPECT_NEAR(angle(a, m) + angle(m, b), angle(a, b), 1e-9) << link.name;
      }
    }
    // The end joint is the ZXZ end axis ([C19] eq. 6, third column).
    const Eigen::Vector3d end = dirs[std::size_t(l->design.rhombi)];
    EXPECT_NEAR(end.z(), std::cos(pose.theta2Rad), 1e-12);
    EXPECT_NEAR(end.x(), std::sin(pose.theta1Rad) * std::sin(pose.theta2Rad), 1e-12);
  }
}

TEST(ScissorsMechanism, LinkMotionIsRigid) {
  const Result<ScissorsLayout> l = layoutScissors(design(35, 8, 2));
  ASSERT_TRUE(l);
  const ScissorsPose from{0.0, 90 * kDeg, 0.0}, to{0.3, 50 * kDeg, -0.2};
  const std::vector<Eigen::Vector3d> a = jointDirections(*l, from), b = jointDirections(*l, to);
  for (std::size_t i = 0; i < l->links.size(); ++i) {
    if (l->links[i].mount) continue;
    const Eigen::Matrix3d m = linkMotion(*l, int(i), from, to);
    for (int j : l->links[i].joints)
      EXPECT_LT((m * a[std::size_t(j)] - b[std::size_t(j)]).norm(), 1e-12) << l->links[i].name;
  }
}

TEST(ScissorsMechanism, RefusesDesignsTheFormulasForbid) {
  EXPECT_EQ(layoutScissors(design(50, 8, 2)).error().code,
            ErrorCode::InvalidParameters);  // 2αn ≥ 180°
  EXPECT_EQ(layoutScissors(design(35, 18, 2)).error().code,
            ErrorCode::InvalidParameters);  // β ≥ α/2
  EXPECT_EQ(layoutScissors(design(35, 8, 0)).error().code, ErrorCode::InvalidParameters);
  EXPECT_EQ(layoutScissors(design(35, 8, 2, 10.0)).error().code, ErrorCode::InvalidParameters);
  EXPECT_TRUE(layoutScissors(design(35, 8, 2, 60.0)));  // the prototype's sphere holds a bearing
}

struct Params {
  double alpha, beta;
  int n;
};

class ScissorsFirstContact : public ::testing::TestWithParam<Params> {};

TEST_P(ScissorsFirstContact, FallsAtTheFormulaLimits) {
  const Params p = GetParam();
  const Result<ScissorsLayout> l = layoutScissors(design(p.alpha, p.beta, p.n));
  ASSERT_TRUE(l) << l.error().message;
  const double mid = 0.5 * (theta2MinFormulaRad(l->design) + theta2MaxFormulaRad(l->design));
  const ScissorsReport r = analyticContacts(*l, {0.0, mid, 0.0});
  ASSERT_TRUE(r.theta2MinContactDeg && r.theta2MaxContactDeg);
  EXPECT_NEAR(*r.theta2MinContactDeg, r.theta2MinFormulaDeg, 1.0) << r.minContactPair;
  EXPECT_NEAR(*r.theta2MaxContactDeg, r.theta2MaxFormulaDeg, 1.0) << r.maxContactPair;
  // The contacts are the ones the formulas model: spine housings folding, side housings
  // stretching.
  EXPECT_NE(r.minContactPair.find("housing P"), std::string::npos) << r.minContactPair;
  EXPECT_NE(r.maxContactPair.find("housing B"), std::string::npos) << r.maxContactPair;
  EXPECT_NE(r.maxContactPair.find("housing D"), std::string::npos) << r.maxContactPair;
}

INSTANTIATE_TEST_SUITE_P(SeveralDesigns, ScissorsFirstContact,
                         ::testing::Values(Params{35, 8, 2}, Params{30, 6, 2}, Params{40, 10, 1},
                                           Params{25, 6, 3}, Params{20, 5, 4}, Params{35, 12, 2}),
                         [](const ::testing::TestParamInfo<Params>& i) {
                           return "alpha" + std::to_string(int(i.param.alpha)) + "_beta" +
                                  std::to_string(int(i.param.beta)) + "_n" +
                                  std::to_string(i.param.n);
                         });

}  // namespace
}  // namespace exofit::cadgen
