// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/offset_shell.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <random>

#include "exofit/cadgen/fit_check.h"
#include "exofit/cadgen/mesh_queries.h"
#include "exofit/cadgen/part_gate.h"
#include "exofit/core/mesh_validation.h"
#include "test_meshes.h"

namespace exofit::cadgen {
namespace {

using std::numbers::pi;

// Closed cylinder of `radius` and `height` along z from 0, `segments` around.
Mesh cylinder(double radius, double height, int segments) {
  Mesh m;
  m.vertices.resize(2 * segments + 2, 3);
  for (int j = 0; j < segments; ++j) {
    const double a = 2 * pi * j / segments;
    m.vertices.row(j) << radius * std::cos(a), radius * std::sin(a), 0.0;
    m.vertices.row(segments + j) << radius * std::cos(a), radius * std::sin(a), height;
  }
  m.vertices.row(2 * segments) << 0, 0, 0;
  m.vertices.row(2 * segments + 1) << 0, 0, height;
  m.faces.resize(4 * segments, 3);
  for (int j = 0; j < segments; ++j) {
    const int k = (j + 1) % segments;
    m.faces.row(4 * j) << j, k, segments + k;
    m.faces.row(4 * j + 1) << j, segments + k, segments + j;
    m.faces.row(4 * j + 2) << 2 * segments, k, j;
    m.faces.row(4 * j + 3) << 2 * segments + 1, segments + j, segments + k;
  }
  return m;
}

// Steiner's formula for a convex polyhedron K: V(K ⊕ rB) = V + A·r + ½Σₑ ℓₑ θₑ·r² + 4π/3·r³,
// θₑ the angle between the normals of the two faces at edge e.
double parallelVolume(const Mesh& m, double r) {
  const Vertices n = faceNormals(m);
  std::map<std::pair<int, int>, std::vector<int>> edgeFaces;
  for (Eigen::Index f = 0; f < m.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = m.faces(f, k), b = m.faces(f, (k + 1) % 3);
      edgeFaces[{std::min(a, b), std::max(a, b)}].push_back(int(f));
    }
  double mean = 0.0;
  for (const auto& [e, fs] : edgeFaces) {
    const double len = (m.vertices.row(e.first) - m.vertices.row(e.second)).norm();
    const double theta = std::acos(std::clamp(n.row(fs[0]).dot(n.row(fs[1])), -1.0, 1.0));
    mean += 0.5 * len * theta;
  }
  return signedVolume(m) + surfaceArea(m) * r + mean * r * r + 4.0 / 3.0 * pi * r * r * r;
}

struct Case {
  const char* name;
  Mesh skin;
};

class OffsetShellOfConvexSolid : public ::testing::TestWithParam<int> {};

Case caseFor(int i) {
  switch (i) {
    case 0:
      return {"box", test::box(40, 30, 20)};
    case 1:
      return {"sphere", test::uvSphere(20, 90, 180)};
    default:
      return {"cylinder", cylinder(15, 40, 180)};
  }
}

TEST_P(OffsetShellOfConvexSolid, MatchesSteinerVolumeAndClosedFormDistances) {
  const Case c = caseFor(GetParam());
  const Result<SkinSurface> skin = buildSkinSurface(c.skin);
  ASSERT_TRUE(skin) << skin.error().message;
  EXPECT_EQ(skin->report().method, "closed scan");
  const OffsetShellOptions o{.clearanceMm = 2.0, .thicknessMm = 3.0, .meshingAllowanceMm = 0.0};
  MeshingReport rep;
  const Result<Mesh> shell = offsetShell(*skin, {}, {}, o, &rep);
  ASSERT_TRUE(shell) << shell.error().message;
  SCOPED_TRACE(::testing::Message()
               << "repair: found " << rep.repair.selfIntersectionsFound << " smoothing "
               << rep.repair.smoothingRoundsUsed << " refill " << rep.repair.removedAndRefilled
               << " small " << rep.repair.smallComponentsRemoved << " nm "
               << rep.repair.nonManifoldVerticesSplit << " evals " << rep.functionEvaluations
               << " faces " << shell->faceCount());
  const ValidationReport v = validateMesh(*shell);
  EXPECT_TRUE(v.closed) << c.name;
  EXPECT_EQ(v.components, 2) << c.name;  // the outer surface and the inner cavity
  const double expected = parallelVolume(c.skin, 5.0) - parallelVolume(c.skin, 2.0);
  EXPECT_NEAR(signedVolume(*shell), expected, 0.005 * expected) << c.name;
  // Every vertex lies on the inner (d = g) or outer (d = g + w) offset surface. The largest
  // deviations sit where the offset surfaces curve most (2 mm round the box's edges), where the
  // 1 mm distance lattice interpolates chords: ≈ 1²/(8·2) = 0.06 mm.
  double worst = 0.0, sum2 = 0.0;
  for (Eigen::Index i = 0; i < shell->vertexCount(); ++i) {
    const double d = skin->signedDistanceMm(shell->vertices.row(i).transpose());
    const double e = std::min(std::abs(d - 2.0), std::abs(d - 5.0));
    worst = std::max(worst, e);
    sum2 += e * e;
  }
  EXPECT_LT(worst, 0.15) << c.name;
  EXPECT_LT(std::sqrt(sum2 / double(shell->vertexCount())), 0.03) << c.name;
}

INSTANTIATE_TEST_SUITE_P(BoxSphereCylinder, OffsetShellOfConvexSolid, ::testing::Values(0, 1, 2));

TEST(OffsetShell, RegionShellIsAGatedFittedPart) {
  const Result<SkinSurface> skin = buildSkinSurface(test::uvSphere(40, 90, 180));
  ASSERT_TRUE(skin);
  const OffsetShellOptions o{.clearanceMm = 2.0, .thicknessMm = 3.0};
  // The cap above z = 10: a bowl with a rounded rim.
  const DistanceFunction cap = [](const Eigen::Vector3d& p) { return 10.0 - p.z(); };
  const Eigen::AlignedBox3d bounds(Eigen::Vector3d(-50, -50, 5), Eigen::Vector3d(50, 50, 50));
  const Result<Mesh> shell = offsetShell(*skin, cap, bounds, o);
  ASSERT_TRUE(shell) << shell.error().message;
  const GateReport gate = gatePart(*shell, {.minWallMm = 3.0});
  EXPECT_TRUE(gate.passed()) << gateText(gate);
  const FitStatistics fit = measureFit(
      *shell, *skin, [](const Eigen::Vector3d&) { return 2.0; }, 3.0);
  EXPECT_TRUE(fit.passed);
  EXPECT_NEAR(fit.meanMm, 2.0, 0.05);
  EXPECT_GT(fit.p5Mm, 1.7);
  EXPECT_LT(fit.p95Mm, 2.3);
  EXPECT_GE(fit.fractionWithinTolerance, 0.95);
  // The inner surface is the cap of the r = 42 sphere above z ≈ 10: 2π·42·(42 − 10·42/40).
  EXPECT_NEAR(fit.innerAreaMm2, 2 * pi * 42 * (42 - 10.5), 0.1 * 2 * pi * 42 * 31.5);

  // With a field whose nodes round the shell are known (the part's own, in cadgen), faces
  // certainly not inner skip the exact query: the statistics are the same to the bit.
  const SkinDistanceField field(*skin, bounds);
  long long bounded = 0, outer = 0;
  for (Eigen::Index i = 0; i < shell->vertexCount(); ++i) {
    const Eigen::Vector3d v = shell->vertices.row(i).transpose();
    const double exact = skin->signedDistanceMm(v);
    (void)field.signedDistanceMm(v);
    const std::optional<double> below = field.knownLowerBoundMm(v);
    ASSERT_TRUE(below);
    EXPECT_LE(*below, exact) << "a lower bound";
    EXPECT_GE(*below, exact - 1.74) << "within a cell's diagonal (the node is within half of it)";
    outer += exact > 4.0;
    bounded += *below >= 2.0 + 1.5;
  }
  EXPECT_GT(bounded, outer / 2) << "most of the outer surface is bounded past target + w/2";
  const Result<SkinSurface> fresh = buildSkinSurface(test::uvSphere(40, 90, 180));
  ASSERT_TRUE(fresh);
  EXPECT_FALSE(SkinDistanceField(*fresh, bounds).knownLowerBoundMm({0.0, 0.0, 45.0}))
      << "no node known, no bound";
  const FitStatistics known = measureFit(
      *shell, *skin, [](const Eigen::Vector3d&) { return 2.0; }, 3.0, {}, &field);
  EXPECT_EQ(known.meanMm, fit.meanMm);
  EXPECT_EQ(known.p5Mm, fit.p5Mm);
  EXPECT_EQ(known.p95Mm, fit.p95Mm);
  EXPECT_EQ(known.minMm, fit.minMm);
  EXPECT_EQ(known.maxMm, fit.maxMm);
  EXPECT_EQ(known.innerAreaMm2, fit.innerAreaMm2);
  EXPECT_EQ(known.fractionWithinTolerance, fit.fractionWithinTolerance);
  // A NaN target leaves a face out with or without the field.
  const auto lowerHalfOnly = [](const Eigen::Vector3d& p) {
    return p.x() < 0.0 ? 2.0 : std::numeric_limits<double>::quiet_NaN();
  };
  const FitStatistics half = measureFit(*shell, *skin, lowerHalfOnly, 3.0);
  const FitStatistics halfKnown = measureFit(*shell, *skin, lowerHalfOnly, 3.0, {}, &field);
  EXPECT_NEAR(half.innerAreaMm2, 0.5 * fit.innerAreaMm2, 0.1 * fit.innerAreaMm2);
  EXPECT_EQ(halfKnown.innerAreaMm2, half.innerAreaMm2);
  EXPECT_EQ(halfKnown.meanMm, half.meanMm);
}

// A scan is rough: the samples carry ~1 mm of noise at 3–4 mm spacing (exofit simulate-scan's
// samples/). The skin normal then turns by tens of degrees between neighbouring lattice cells,
// and an outline carried out along it gave jagged rims with slivers far thinner than w
// (docs/cadgen.md, stage 2). The same bowl on a rough sphere keeps most of its wall at the rim and
// its fit.
TEST(OffsetShell, RegionShellOnARoughScanKeepsItsWall) {
  Mesh rough = test::uvSphere(40, 36, 72);  // 3.5 mm spacing
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (Eigen::Index i = 0; i < rough.vertexCount(); ++i) {
    const double r = 40.0 + std::clamp(noise(rng), -2.5, 2.5);
    rough.vertices.row(i) *= r / rough.vertices.row(i).norm();
  }
  const Result<SkinSurface> skin = buildSkinSurface(rough);
  ASSERT_TRUE(skin) << skin.error().message;
  const DistanceFunction cap = [](const Eigen::Vector3d& p) { return 10.0 - p.z(); };
  const Eigen::AlignedBox3d bounds(Eigen::Vector3d(-50, -50, 5), Eigen::Vector3d(50, 50, 50));
  const Result<Mesh> shell =
      offsetShell(*skin, cap, bounds, {.clearanceMm = 2.0, .thicknessMm = 3.0});
  ASSERT_TRUE(shell) << shell.error().message;
  const GateReport gate = gatePart(*shell, {.minWallMm = 3.0});
  ASSERT_TRUE(gate.minWallMm) << gateText(gate);
  // The rim (footprints at z = 10, the shell's faces below z = 15): 0.05 mm thinnest with the
  // footprint along the exact normal, 1.98 mm with it averaged over ±2 mm, 2.42 mm over ±4 mm.
  // KNOWN GAP: not yet the 3 mm asked (the rim's faces still meet the rough layer obliquely),
  // and a pit narrower than 2g leaves a cusp on the inner surface (0.62 mm on two faces here).
  const ThicknessSamples t = measureThickness(*shell);
  double rimWall = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < shell->faceCount(); ++f) {
    double z = 0.0;
    for (int k = 0; k < 3; ++k) z += shell->vertices(shell->faces(f, k), 2) / 3.0;
    if (z < 15.0) rimWall = std::min(rimWall, t.wallMm[std::size_t(f)]);
  }
  EXPECT_GT(rimWall, 2.2);
  const FitStatistics fit = measureFit(
      *shell, *skin, [](const Eigen::Vector3d&) { return 2.0; }, 3.0);
  EXPECT_TRUE(fit.passed) << 100 * fit.fractionWithinTolerance << " % within";
}

TEST(OffsetShell, GapMapColoursTheInnerSurface) {
  const Result<SkinSurface> skin = buildSkinSurface(test::box(30, 30, 30));
  ASSERT_TRUE(skin);
  const DistanceFunction top = [](const Eigen::Vector3d& p) { return 25.0 - p.z(); };
  const Result<Mesh> shell = offsetShell(
      *skin, top, Eigen::AlignedBox3d(Eigen::Vector3d(-10, -10, 20), Eigen::Vector3d(40, 40, 40)));
  ASSERT_TRUE(shell);
  const Mesh map = gapMap(
      *shell, *skin, [](const Eigen::Vector3d&) { return 2.0; }, 3.0);
  ASSERT_EQ(map.colors.rows(), map.vertexCount());
  long long green = 0;
  for (Eigen::Index i = 0; i < map.colors.rows(); ++i) green += map.colors(i, 1) > 200;
  EXPECT_GT(green, map.vertexCount() / 10);
}

}  // namespace
}  // namespace exofit::cadgen
