// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/part_gate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "exofit/cadgen/implicit_mesher.h"
#include "test_meshes.h"

namespace exofit::cadgen {
namespace {

CheckOutcome outcome(const GateReport& r, GateCriterion c) { return r.check(c)->outcome; }

TEST(PartGate, ClosedBoxPassesEveryCriterion) {
  const GateReport r = gatePart(test::box(10, 20, 30), {.minWallMm = 9.0});
  EXPECT_TRUE(r.passed()) << gateText(r);
  ASSERT_TRUE(r.minWallMm);
  EXPECT_NEAR(*r.minWallMm, 10.0, 1e-9);  // the box's thinnest direction
  ASSERT_TRUE(r.volumeMm3);
  EXPECT_NEAR(*r.volumeMm3, 6000.0, 1e-9);
}

TEST(PartGate, MissingFaceFailsClosed) {
  Mesh m = test::box(10, 10, 10);
  m.faces.conservativeResize(11, 3);
  const GateReport r = gatePart(m);
  EXPECT_EQ(outcome(r, GateCriterion::Closed), CheckOutcome::Failed);
  EXPECT_EQ(outcome(r, GateCriterion::EdgeManifold), CheckOutcome::Passed);
  EXPECT_EQ(outcome(r, GateCriterion::PositiveVolume), CheckOutcome::Skipped);
  EXPECT_EQ(r.firstFailure()->criterion, GateCriterion::Closed);
}

TEST(PartGate, FlippedFaceFailsOrientation) {
  Mesh m = test::box(10, 10, 10);
  std::swap(m.faces(3, 1), m.faces(3, 2));
  const GateReport r = gatePart(m);
  EXPECT_EQ(outcome(r, GateCriterion::Closed), CheckOutcome::Passed);
  EXPECT_EQ(outcome(r, GateCriterion::ConsistentOrientation), CheckOutcome::Failed);
  EXPECT_EQ(r.firstFailure()->criterion, GateCriterion::ConsistentOrientation);
}

TEST(PartGate, InwardFacesFailPositiveVolume) {
  Mesh m = test::box(10, 10, 10);
  m.faces.col(1).swap(m.faces.col(2));
  const GateReport r = gatePart(m);
  EXPECT_EQ(outcome(r, GateCriterion::ConsistentOrientation), CheckOutcome::Passed);
  EXPECT_EQ(outcome(r, GateCriterion::PositiveVolume), CheckOutcome::Failed);
}

TEST(PartGate, PushedThroughVertexFailsSelfIntersection) {
  Mesh m = test::box(10, 10, 10);
  m.vertices.row(6) << 3, 3, -4;  // top corner pushed through the bottom face
  const GateReport r = gatePart(m);
  EXPECT_EQ(outcome(r, GateCriterion::NoSelfIntersections), CheckOutcome::Failed);
  EXPECT_GT(r.selfIntersectingPairs, 0);
}

TEST(PartGate, TwoPiecesFailSingleComponent) {
  Mesh b = test::box(5, 5, 5);
  b.vertices.col(0).array() += 20.0;
  const GateReport r = gatePart(test::concatenate(test::box(5, 5, 5), b));
  EXPECT_EQ(outcome(r, GateCriterion::SingleComponent), CheckOutcome::Failed);
  EXPECT_EQ(r.components, 2);
}

TEST(PartGate, ThinPlateFailsWallAndResolution) {
  const GateReport r = gatePart(test::box(20, 20, 0.3), {.minWallMm = 2.0});
  EXPECT_EQ(outcome(r, GateCriterion::MinimumWall), CheckOutcome::Failed);
  EXPECT_EQ(outcome(r, GateCriterion::PrinterResolution), CheckOutcome::Failed);
  EXPECT_NEAR(*r.minWallMm, 0.3, 1e-9);
}

TEST(PartGate, NarrowSlitFailsResolutionAsAGap) {
  // A 3 mm block with a 0.2 mm slit cut into it: walls are thick, the slit would fuse shut.
  const ImplicitSolid solid{.signedDistanceMm =
                                [](const Eigen::Vector3d& p) {
                                  const double block = boxDistance(p, Eigen::Vector3d::Zero(),
                                                                   Eigen::Matrix3d::Identity(),
                                                                   Eigen::Vector3d(1.5, 1.5, 1.5));
                                  const double slit = boxDistance(p, Eigen::Vector3d(0, 0, 0.75),
                                                                  Eigen::Matrix3d::Identity(),
                                                                  Eigen::Vector3d(0.1, 2, 1));
                                  return subtract(block, slit);
                                },
                            .boundsMm = Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-1.5),
                                                            Eigen::Vector3d::Constant(1.5))};
  const Result<Mesh> mesh = meshImplicit(solid, {.voxelMm = 0.04});
  ASSERT_TRUE(mesh) << mesh.error().message;
  const GateReport r = gatePart(*mesh, {.minWallMm = 1.0, .printerResolutionMm = 0.4});
  EXPECT_EQ(outcome(r, GateCriterion::MinimumWall), CheckOutcome::Passed) << gateText(r);
  EXPECT_EQ(outcome(r, GateCriterion::PrinterResolution), CheckOutcome::Failed) << gateText(r);
  EXPECT_NE(r.check(GateCriterion::PrinterResolution)->detail.find("gap"), std::string::npos);
}

// A hole drilled obliquely (35°) through a plate leaves a knife edge where it breaks out on the
// acute side: the wall there tends to zero, and the gate says so. Rounding the cut's edges with
// half the plate's thickness (how cadgen subtracts bores and slots) keeps most of the wall; the
// blend of two non-orthogonal distances is not a true round, so not all of it (docs/cadgen.md).
TEST(PartGate, ObliqueHoleKnifeEdgeIsThickenedByRoundedEdges) {
  const double t = 3.3, tilt = 35.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d axis(std::sin(tilt), 0.0, std::cos(tilt));
  const auto plate = [t](const Eigen::Vector3d& p) {
    return cappedCylinderDistance(p, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 14.0,
                                  -0.5 * t, 0.5 * t);
  };
  const auto hole = [axis](const Eigen::Vector3d& p) {
    return cappedCylinderDistance(p, Eigen::Vector3d::Zero(), axis, 3.0, -20.0, 20.0);
  };
  const Eigen::AlignedBox3d bounds(Eigen::Vector3d(-15, -15, -3), Eigen::Vector3d(15, 15, 3));
  const auto gated = [&](const DistanceFunction& f) {
    const Result<Mesh> mesh =
        meshImplicit({.signedDistanceMm = f, .boundsMm = bounds}, {.voxelMm = 0.25});
    EXPECT_TRUE(mesh) << mesh.error().message;
    return mesh ? gatePart(*mesh, {.minWallMm = 3.0}) : GateReport{};
  };
  const GateReport sharp =
      gated([&](const Eigen::Vector3d& p) { return subtract(plate(p), hole(p)); });
  EXPECT_EQ(outcome(sharp, GateCriterion::MinimumWall), CheckOutcome::Failed) << gateText(sharp);
  ASSERT_TRUE(sharp.minWallMm);
  EXPECT_LT(*sharp.minWallMm, 1.0);
  const GateReport rounded =
      gated([&](const Eigen::Vector3d& p) { return subtractRound(plate(p), hole(p), 0.5 * t); });
  ASSERT_TRUE(rounded.minWallMm);
  EXPECT_GT(*rounded.minWallMm, 0.7 * t) << gateText(rounded);
}

// The gate's wall needs a thin reading confirmed by a neighbouring face: a lone face (a crease
// whose normal is ill-defined, 2.95 mm among ≥ 3.24 mm on subject_a's inner ring) takes its
// thinnest neighbour's wall; two neighbouring thin faces (a thin spot, a notch along a line)
// keep theirs.
TEST(PartGate, AThinWallMustBeThinAtANeighbouringFace) {
  const Result<Mesh> mesh =
      meshImplicit({.signedDistanceMm = [](const Eigen::Vector3d& p) { return p.norm() - 10.0; },
                    .boundsMm = Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-11),
                                                    Eigen::Vector3d::Constant(11))},
                   {.voxelMm = 1.0});
  ASSERT_TRUE(mesh) << mesh.error().message;
  const std::size_t n = static_cast<std::size_t>(mesh->faceCount());
  ASSERT_GT(n, 100u);
  std::vector<double> walls(n, 3.3);
  walls[7] = 2.9;
  std::vector<double> confirmed = wallsConfirmedByNeighbours(*mesh, walls);
  ASSERT_EQ(confirmed.size(), n);
  EXPECT_DOUBLE_EQ(confirmed[7], 3.3);  // lone: its thinnest neighbour's wall
  EXPECT_DOUBLE_EQ(*std::min_element(confirmed.begin(), confirmed.end()), 3.3);
  // A neighbour of face 7 (sharing a vertex) thin too: both keep their walls.
  std::size_t neighbour = n;
  for (std::size_t g = 0; g < n && neighbour == n; ++g)
    for (int a = 0; a < 3 && neighbour == n; ++a)
      for (int b = 0; b < 3; ++b)
        if (g != 7 && mesh->faces(Eigen::Index(g), a) == mesh->faces(7, b)) neighbour = g;
  ASSERT_LT(neighbour, n);
  walls[neighbour] = 2.8;
  confirmed = wallsConfirmedByNeighbours(*mesh, walls);
  EXPECT_DOUBLE_EQ(confirmed[7], 2.9);
  EXPECT_DOUBLE_EQ(confirmed[neighbour], 2.9);  // its thinnest neighbour, face 7, confirms it
  // Not one value per face: nothing is measured.
  EXPECT_TRUE(std::isinf(wallsConfirmedByNeighbours(*mesh, {3.0})[0]));
}

}  // namespace
}  // namespace exofit::cadgen
