// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/mannequin/ray_caster.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_meshes.h"

namespace exofit::mannequin {
namespace {

TEST(RayCaster, HitsABoxFaceAtTheClosedFormDistance) {
  const RayCaster caster(test::box(100, 200, 300));
  const auto hit = caster.firstHit({50, -400, 150}, {0, 1, 0});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distanceMm, 400.0, 1e-9);
  EXPECT_NEAR((hit->pointMm - Eigen::Vector3d(50, 0, 150)).norm(), 0.0, 1e-9);
  // The front face (−y) faces the ray: its outward normal is −y.
  EXPECT_NEAR(caster.faceNormal(hit->face).dot(Eigen::Vector3d(0, -1, 0)), 1.0, 1e-12);
  EXPECT_FALSE(caster.firstHit({50, -400, 150}, {0, -1, 0}));
  EXPECT_FALSE(caster.firstHit({500, -400, 150}, {0, 1, 0}));
}

TEST(RayCaster, SphereHitsMatchTheAnalyticIntersection) {
  const double radius = 100.0;
  const Mesh sphere = test::uvSphere(radius, 180, 360);
  const RayCaster caster(sphere);
  const Eigen::Vector3d origin(0, -500, 30);
  Vertices directions(200, 3);
  for (int k = 0; k < 200; ++k) {
    const double a = -0.15 + 0.3 * k / 199.0;
    directions.row(k) =
        Eigen::Vector3d(std::sin(a), std::cos(a), 0.05 * std::cos(7 * a)).normalized().transpose();
  }
  const auto hits = caster.firstHits(origin, directions);
  int hitCount = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d d = directions.row(k).transpose();
    // |o + t d|² = r²: the nearer root.
    const double b = origin.dot(d);
    const double disc = b * b - (origin.squaredNorm() - radius * radius);
    const auto single = caster.firstHit(origin, d);
    ASSERT_EQ(hits[k].has_value(), single.has_value());
    if (disc < 1.0) continue;  // near-tangent rays may hit the facets either way
    ASSERT_TRUE(hits[k]) << k;
    ++hitCount;
    // The facets lie inside the sphere by at most r(1 − cos(π/180)) ≈ 0.015 mm.
    EXPECT_NEAR(hits[k]->distanceMm, -b - std::sqrt(disc), 0.05) << k;
    EXPECT_EQ(hits[k]->face, single->face);
  }
  EXPECT_GT(hitCount, 100);
}

TEST(RayCaster, EmptyMeshNeverHits) {
  const RayCaster caster(Mesh{});
  EXPECT_FALSE(caster.firstHit({0, 0, 0}, {1, 0, 0}));
}

}  // namespace
}  // namespace exofit::mannequin
