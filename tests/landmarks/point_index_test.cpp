// SPDX-License-Identifier: GPL-3.0-or-later
// The nearest-point index of landmarks/src/surface_sample.h: its grid answers must be the exact
// nearest point (what the k-d tree gives), and a query it leaves to the tree must really be at
// least certainRadiusMm() from every point, because the mirror-plane search relies on both.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "surface_sample.h"

namespace exofit {
namespace {

using Eigen::Vector3d;

// Points 4 mm apart on an ellipsoidal shell (a trunk-like surface) with a little noise.
Vertices shellPoints(std::mt19937& g) {
  std::normal_distribution<double> noise(0.0, 0.5);
  std::vector<Vector3d> pts;
  const double a = 160.0, b = 110.0, c = 300.0;
  for (double z = -c; z <= c; z += 4.0) {
    const double s = std::sqrt(std::max(0.0, 1.0 - (z / c) * (z / c)));
    const double perimeter = 2.0 * std::numbers::pi * std::max(1.0, s * 0.5 * (a + b));
    const int n = std::max(1, static_cast<int>(perimeter / 4.0));
    for (int k = 0; k < n; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / n;
      pts.emplace_back(a * s * std::cos(phi) + noise(g), b * s * std::sin(phi) + noise(g),
                       z + noise(g));
    }
  }
  Vertices v(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) v.row(static_cast<Eigen::Index>(i)) = pts[i];
  return v;
}

std::pair<int, double> bruteNearest(const Vertices& v, const Vector3d& q) {
  int best = -1;
  double bestD2 = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    const double d2 = (Vector3d(v.row(i)) - q).squaredNorm();
    if (d2 < bestD2) {
      bestD2 = d2;
      best = static_cast<int>(i);
    }
  }
  return {best, bestD2};
}

TEST(PointIndex, GridAnswersAreTheExactNearestAndTheRestAreFar) {
  std::mt19937 g(7);
  const Vertices v = shellPoints(g);
  ASSERT_GT(v.rows(), 10000);
  const landmarks::detail::PointIndex index(v);
  const double radius = index.certainRadiusMm();
  ASSERT_GT(radius, 4.0);  // a few sample spacings
  ASSERT_LT(radius, 40.0);
  // Queries near the surface, far from it, inside and outside the grid's box.
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<Eigen::Index> pick(0, v.rows() - 1);
  int certain = 0, deferred = 0;
  for (int k = 0; k < 4000; ++k) {
    const double reach = k % 4 == 0 ? 300.0 : (k % 4 == 1 ? 40.0 : 6.0);
    const Vector3d q = Vector3d(v.row(pick(g))) + reach * Vector3d(u(g), u(g), u(g));
    const auto [bi, bd2] = bruteNearest(v, q);
    const auto [ti, td2] = index.nearest(q);
    EXPECT_NEAR(std::sqrt(td2), std::sqrt(bd2), 1e-3) << "query " << q.transpose();
    if (const auto hit = index.nearestIfNear(q)) {
      ++certain;
      EXPECT_NEAR(std::sqrt(hit->second), std::sqrt(bd2), 1e-3) << "query " << q.transpose();
      EXPECT_EQ(hit->first, ti);
    } else {
      ++deferred;
      EXPECT_GE(std::sqrt(bd2), radius - 1e-3) << "query " << q.transpose();
    }
  }
  // Both paths were exercised.
  EXPECT_GT(certain, 1500);
  EXPECT_GT(deferred, 300);
}

TEST(PointIndex, AnIndexOfOnePointDefersEveryQueryToTheTree) {
  Vertices one(1, 3);
  one << 1.0, 2.0, 3.0;
  const landmarks::detail::PointIndex index(one);
  EXPECT_FALSE(index.nearestIfNear(Vector3d(1.0, 2.0, 3.0)).has_value());
  EXPECT_EQ(index.nearest(Vector3d(5.0, 2.0, 3.0)).first, 0);
  EXPECT_NEAR(index.nearest(Vector3d(5.0, 2.0, 3.0)).second, 16.0, 1e-4);
  const landmarks::detail::PointIndex empty(Vertices(0, 3));
  EXPECT_EQ(empty.nearest(Vector3d::Zero()).first, -1);
  EXPECT_FALSE(empty.nearestIfNear(Vector3d::Zero()).has_value());
}

}  // namespace
}  // namespace exofit
