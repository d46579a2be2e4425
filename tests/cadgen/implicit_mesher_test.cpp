// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/implicit_mesher.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "exofit/cadgen/mesh_repair.h"
#include "exofit/cadgen/part_gate.h"
#include "exofit/core/mesh_validation.h"

namespace exofit::cadgen {
namespace {

using std::numbers::pi;

ImplicitSolid ball(double r) {
  return {
      .signedDistanceMm = [r](const Eigen::Vector3d& p) { return p.norm() - r; },
      .boundsMm = Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-r), Eigen::Vector3d::Constant(r))};
}

TEST(ImplicitMesher, BallIsClosedSphereWithTheRightVolume) {
  MeshingReport report;
  const Result<Mesh> mesh = meshImplicit(ball(10.0), {.voxelMm = 0.5}, &report);
  ASSERT_TRUE(mesh) << mesh.error().message;
  const ValidationReport v = validateMesh(*mesh);
  EXPECT_TRUE(v.closed);
  EXPECT_EQ(v.eulerCharacteristic, 2);
  EXPECT_NEAR(signedVolume(*mesh), 4.0 / 3.0 * pi * 1000.0, 0.005 * 4.0 / 3.0 * pi * 1000.0);
  for (Eigen::Index i = 0; i < mesh->vertexCount(); ++i)
    ASSERT_NEAR(mesh->vertices.row(i).norm(), 10.0, 0.05);
  EXPECT_TRUE(gatePart(*mesh, {.minWallMm = 19.0}).passed());
}

TEST(ImplicitMesher, SamplesOnlyNearTheSurface) {
  MeshingReport report;
  ASSERT_TRUE(meshImplicit(ball(40.0), {.voxelMm = 0.5}, &report));
  const double dense = std::pow(80.0 / 0.5 + 6.0, 3.0);
  EXPECT_LT(double(report.functionEvaluations), 0.5 * dense);
}

TEST(ImplicitMesher, TorusHasGenusOne) {
  const ImplicitSolid torus{
      .signedDistanceMm =
          [](const Eigen::Vector3d& p) {
            const double q = std::hypot(p.x(), p.y()) - 12.0;
            return std::hypot(q, p.z()) - 4.0;
          },
      .boundsMm = Eigen::AlignedBox3d(Eigen::Vector3d(-16, -16, -4), Eigen::Vector3d(16, 16, 4))};
  const Result<Mesh> mesh = meshImplicit(torus, {.voxelMm = 0.5});
  ASSERT_TRUE(mesh) << mesh.error().message;
  const ValidationReport v = validateMesh(*mesh);
  EXPECT_TRUE(v.closed);
  EXPECT_EQ(v.eulerCharacteristic, 0);
  EXPECT_NEAR(signedVolume(*mesh), 2 * pi * pi * 12.0 * 16.0, 0.01 * 2 * pi * pi * 12.0 * 16.0);
}

TEST(ImplicitMesher, IsDeterministic) {
  const Result<Mesh> a = meshImplicit(ball(7.0), {.voxelMm = 0.4});
  const Result<Mesh> b = meshImplicit(ball(7.0), {.voxelMm = 0.4});
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->vertices, b->vertices);
  EXPECT_EQ(a->faces, b->faces);
}

// A face turned more than 60° from its neighbourhood is a fold: the repair relaxes it back
// toward the surface, and finds none on a clean sphere.
TEST(RepairSolid, RelaxesAFoldedPatchAndLeavesACleanSurfaceAlone) {
  const Result<Mesh> clean = meshImplicit(ball(10.0), {.voxelMm = 1.0});
  ASSERT_TRUE(clean) << clean.error().message;
  RepairReport untouched;
  ASSERT_TRUE(repairSolid(*clean, {}, &untouched));
  EXPECT_EQ(untouched.foldedFacesFound, 0);

  Mesh pitted = *clean;  // one vertex pushed 4 mm in: its faces turn steeply, a narrow pit
  const Eigen::Vector3d p = pitted.vertices.row(0).transpose();
  pitted.vertices.row(0) = (p.normalized() * (p.norm() - 4.0)).transpose();
  RepairReport report;
  const Result<Mesh> repaired = repairSolid(pitted, {}, &report);
  ASSERT_TRUE(repaired) << repaired.error().message;
  EXPECT_GT(report.foldedFacesFound, 0);
  EXPECT_EQ(report.foldedFacesLeft, 0);
  double deepest = std::numeric_limits<double>::infinity();
  for (Eigen::Index v = 0; v < repaired->vertexCount(); ++v)
    deepest = std::min(deepest, repaired->vertices.row(v).norm());
  EXPECT_GT(deepest, p.norm() - 2.0) << "the pit was " << 4.0 << " mm deep";
}

TEST(ImplicitMesher, RefusesBadArguments) {
  EXPECT_EQ(meshImplicit(ball(5.0), {.voxelMm = 0.0}).error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(meshImplicit(ball(5.0), {.voxelMm = 0.001}).error().code, ErrorCode::InvalidArgument);
  ImplicitSolid empty = ball(5.0);
  empty.signedDistanceMm = [](const Eigen::Vector3d&) { return 1.0; };
  EXPECT_EQ(meshImplicit(empty).error().code, ErrorCode::ProcessingFailed);
}

}  // namespace
}  // namespace exofit::cadgen
