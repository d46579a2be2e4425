// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/workspace/concave_hull.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "exofit/core/mesh_validation.h"
#include "test_clouds.h"
#include "test_meshes.h"

namespace exofit::workspace {
namespace {

using test::Boundary;

Hull hullOf(const Vertices& points, HullOptions options = {}) {
  Result<Hull> h = computeConcaveHull(points, options);
  EXPECT_TRUE(h) << h.error().message;
  return h ? *h : Hull{};
}

// The surface of the kept cells encloses exactly their volume, and is a closed 2-manifold.
void expectSurfaceEnclosesVolume(const Hull& h, int euler) {
  const ValidationReport r = validateMesh(h.surface);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.nonManifoldEdges, 0);
  EXPECT_EQ(r.nonManifoldVertices, 0);
  EXPECT_TRUE(r.orientationConsistent);
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.eulerCharacteristic, euler);
  ASSERT_TRUE(r.volumeMm3);
  EXPECT_NEAR(*r.volumeMm3, h.volumeMm3, 1e-9 * h.volumeMm3);
  EXPECT_EQ(h.topology.eulerCharacteristic, euler);
  EXPECT_TRUE(h.topology.acceptable());
}

TEST(ConcaveHull, BallWithinOnePercentAtSufficientDensity) {
  const double r = 100.0;
  const Vertices p = test::sampleBall(32000, r, Boundary::Sampled);
  for (HullMethod method : {HullMethod::Paper, HullMethod::AlphaShape}) {
    SCOPED_TRACE(hullMethodName(method));
    const Hull h = hullOf(p, {.method = method});
    EXPECT_TRUE(h.radiusAutomatic);
    EXPECT_NEAR(h.volumeMm3 / test::ballVolume(r), 1.0, 0.01);
    EXPECT_LE(h.volumeMm3, h.convexHullVolumeMm3);
    expectSurfaceEnclosesVolume(h, 2);
  }
}

TEST(ConcaveHull, BallVolumeConvergesAsPointsGrow) {
  const double r = 100.0, exact = test::ballVolume(r);
  for (Boundary boundary : {Boundary::Sampled, Boundary::NotSampled}) {
    double previous = 1.0;
    for (long n : {1000L, 4000L, 16000L}) {
      const Hull h = hullOf(test::sampleBall(n, r, boundary));
      const double error = std::abs(h.volumeMm3 / exact - 1.0);
      EXPECT_LT(error, previous) << n << " points";
      previous = error;
    }
  }
}

TEST(ConcaveHull, TorusWithinOnePercentKeepsItsHole) {
  const Vertices p = test::sampleTorus(64000, 100.0, 40.0, Boundary::Sampled);
  const Hull h = hullOf(p);
  EXPECT_NEAR(h.volumeMm3 / test::torusVolume(100.0, 40.0), 1.0, 0.01);
  expectSurfaceEnclosesVolume(h, 0);  // genus 1: the hole is not filled
  EXPECT_LT(h.alphaRadiusMm, 60.0);   // smaller than the hole (R − a)
}

TEST(ConcaveHull, VolumeIsMonotoneInRadius) {
  const Vertices p = test::sampleTorus(6000, 100.0, 40.0, Boundary::NotSampled);
  std::vector<double> radii;
  for (double r = 2.0; r < 400.0; r *= 1.25) radii.push_back(r);
  radii.push_back(1e7);
  Result<std::vector<RadiusSample>> s = sweepHullRadius(p, radii);
  ASSERT_TRUE(s) << s.error().message;
  for (size_t i = 1; i < s->size(); ++i) {
    EXPECT_GE((*s)[i].volumeMm3, (*s)[i - 1].volumeMm3);
    EXPECT_GE((*s)[i].keptCells, (*s)[i - 1].keptCells);
  }
  const Hull convex = hullOf(p, {.alphaRadiusMm = 1e7});
  EXPECT_NEAR(s->back().volumeMm3, convex.convexHullVolumeMm3, 1e-9 * convex.convexHullVolumeMm3);
  EXPECT_EQ(s->back().topology.eulerCharacteristic, 2);  // the convex hull fills the hole
}

TEST(ConcaveHull, PaperFilterAndAlphaShapeAgree) {
  const Vertices p = test::sampleTorus(8000, 100.0, 40.0, Boundary::Sampled);
  for (double r : {6.0, 9.0, 15.0}) {
    SCOPED_TRACE(r);
    const Hull a = hullOf(p, {.method = HullMethod::Paper, .alphaRadiusMm = r});
    const Hull b = hullOf(p, {.method = HullMethod::AlphaShape, .alphaRadiusMm = r});
    EXPECT_NEAR(a.volumeMm3, b.volumeMm3, 1e-9 * a.volumeMm3);
    EXPECT_EQ(a.keptCells, b.keptCells);
    EXPECT_EQ(a.topology.faces, b.topology.faces);
    EXPECT_EQ(a.surface.faces, b.surface.faces);
  }
}

TEST(ConcaveHull, AutomaticRadiusIsTheFirstThatPasses) {
  const Vertices p = test::sampleBall(4000, 100.0, Boundary::NotSampled);
  const Hull h = hullOf(p);
  ASSERT_TRUE(h.radiusAutomatic);
  EXPECT_TRUE(h.topology.acceptable());
  EXPECT_LE(h.alphaRadiusMm / h.radiusBracketLowMm - 1.0, AutoRadiusOptions{}.relativeTolerance);
  const Hull below = hullOf(p, {.alphaRadiusMm = h.radiusBracketLowMm});
  EXPECT_FALSE(below.topology.acceptable());
  EXPECT_FALSE(below.warnings.empty());
}

TEST(ConcaveHull, IsDeterministic) {
  const Vertices p = test::sampleBall(5000, 100.0, Boundary::Sampled);
  const Hull a = hullOf(p), b = hullOf(p);
  EXPECT_EQ(a.alphaRadiusMm, b.alphaRadiusMm);
  EXPECT_NEAR(a.volumeMm3, b.volumeMm3, 1e-12 * a.volumeMm3);
  EXPECT_EQ(a.surface.faces, b.surface.faces);
  EXPECT_EQ(a.surface.vertices, b.surface.vertices);
}

TEST(ConcaveHull, LatticeCloudGivesItsBox) {
  // Cospherical points everywhere: the triangulation's degenerate cases.
  Vertices p(6 * 6 * 6, 3);
  int i = 0;
  for (int x = 0; x < 6; ++x)
    for (int y = 0; y < 6; ++y)
      for (int z = 0; z < 6; ++z) p.row(i++) << x * 10.0, y * 10.0, z * 10.0;
  const Hull h = hullOf(p, {.alphaRadiusMm = 10.0});
  EXPECT_NEAR(h.volumeMm3, 50.0 * 50.0 * 50.0, 1e-6);
  expectSurfaceEnclosesVolume(h, 2);
}

TEST(ConcaveHull, BadInputGivesNamedErrors) {
  Vertices three(3, 3);
  three << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  EXPECT_EQ(computeConcaveHull(three).error().code, ErrorCode::TooFewElements);
  Vertices flat(50, 3);
  for (int i = 0; i < 50; ++i) flat.row(i) << i % 7, i / 7, 0.0;
  EXPECT_EQ(computeConcaveHull(flat).error().code, ErrorCode::TooFewElements);
  Vertices duplicates = Vertices::Zero(10, 3);
  EXPECT_EQ(computeConcaveHull(duplicates).error().code, ErrorCode::TooFewElements);
  Vertices nan = test::sampleBall(100, 10.0, Boundary::NotSampled);
  nan(5, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(computeConcaveHull(nan).error().code, ErrorCode::NonFiniteValue);
  const Vertices ok = test::sampleBall(100, 10.0, Boundary::NotSampled);
  EXPECT_EQ(computeConcaveHull(ok, {.alphaRadiusMm = -1.0}).error().code,
            ErrorCode::InvalidArgument);
  const Hull tiny = hullOf(ok, {.alphaRadiusMm = 1e-6});
  EXPECT_EQ(tiny.volumeMm3, 0.0);
  EXPECT_EQ(tiny.keptCells, 0);
  EXPECT_FALSE(tiny.warnings.empty());
}

TEST(AnalyzeSurface, CountsTopology) {
  const HullTopology box = analyzeSurface(test::box(1, 2, 3).faces);
  EXPECT_TRUE(box.acceptable());
  EXPECT_EQ(box.eulerCharacteristic, 2);
  EXPECT_EQ(box.edges, 18);
  // Two boxes sharing one corner: each edge manifold, the shared vertex not.
  Mesh second = test::box();
  second.vertices.rowwise() += Eigen::RowVector3d(1, 1, 1);
  const Mesh touching = test::concatenate(test::box(), second);
  Mesh welded = touching;
  for (Eigen::Index f = 0; f < welded.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (welded.faces(f, k) == 8) welded.faces(f, k) = 6;  // second's (1,1,1) = first's corner 6
  const HullTopology pinched = analyzeSurface(welded.faces);
  EXPECT_EQ(pinched.nonManifoldEdges, 0);
  EXPECT_EQ(pinched.nonManifoldVertices, 1);
  EXPECT_EQ(pinched.components, 2);
  EXPECT_FALSE(pinched.acceptable());
  Faces open = test::box().faces.topRows(11);
  EXPECT_FALSE(analyzeSurface(open).closed());
}

}  // namespace
}  // namespace exofit::workspace
