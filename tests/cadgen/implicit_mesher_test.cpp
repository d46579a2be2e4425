// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/cadgen/implicit_mesher.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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

TEST(ImplicitMesher, RefusesBadArguments) {
  EXPECT_EQ(meshImplicit(ball(5.0), {.voxelMm = 0.0}).error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(meshImplicit(ball(5.0), {.voxelMm = 0.001}).error().code, ErrorCode::InvalidArgument);
  ImplicitSolid empty = ball(5.0);
  empty.signedDistanceMm = [](const Eigen::Vector3d&) { return 1.0; };
  EXPECT_EQ(meshImplicit(empty).error().code, ErrorCode::ProcessingFailed);
}

}  // namespace
}  // namespace exofit::cadgen
