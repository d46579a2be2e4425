// SPDX-License-Identifier: GPL-3.0-or-later
// The scan simulator's frame, unit, determinism and error contracts on small bodies, cheap enough
// for the sanitizer build; the geometry (noise, occlusion, spacing, crops) is tested in
// scan_simulator_test.cpp.
#include <gtest/gtest.h>

#include "exofit/core/mesh_validation.h"
#include "exofit/mannequin/scan_simulator.h"
#include "test_meshes.h"

namespace exofit::mannequin {
namespace {

SubjectTruth uprightTruth(const Eigen::Vector3d& scMm, const Eigen::Vector3d& ghMm) {
  SubjectTruth t;
  t.subjectId = "analytic";
  t.side = Side::Right;
  t.joints = {.scMm = scMm, .ghMm = ghMm, .elbowMm = ghMm, .wristMm = ghMm};
  return t;
}

ScanSimulatorOptions quickOptions() {
  ScanSimulatorOptions o;
  o.spacingMm = 4.0;
  o.azimuthStepDeg = 40.0;
  o.helixRiseMm = 200.0;
  o.frame = ScanFrame::Input;
  return o;
}

TEST(ScanSimulator, RandomFrameAndUnitsMoveMeshAndTruthTogether) {
  const double radius = 60.0;
  const Eigen::Vector3d centre(40, -20, 1100);
  Mesh sphere = test::uvSphere(radius, 80, 160);
  sphere.vertices.rowwise() += centre.transpose();
  SubjectTruth truth = uprightTruth(centre + Eigen::Vector3d(0, 0, 50), centre);
  truth.pointsMm["centre"] = centre;
  ScanSimulatorOptions o = quickOptions();
  o.noiseMm = 0.0;
  const auto still = simulateScan(sphere, truth, o);
  o.frame = ScanFrame::RandomRigid;
  o.outputUnit = LengthUnit::Metre;
  const auto moved = simulateScan(sphere, truth, o);
  ASSERT_TRUE(still && moved);
  EXPECT_FALSE(moved->scanFromInput.isApprox(Rigid3::Identity(), 1e-3));
  EXPECT_TRUE(isProperRotation(moved->scanFromInput.linear()));
  ASSERT_EQ(moved->mesh.vertexCount(), still->mesh.vertexCount());
  // The same scan, moved rigidly.
  const Vertices expected = transformPoints(moved->scanFromInput, still->mesh.vertices);
  EXPECT_LT((moved->mesh.vertices - expected).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(moved->mesh.faces, still->mesh.faces);
  // The truth follows: its centre is the centre of the moved scan, its body frame undoes the move.
  const Eigen::Vector3d movedCentre = moved->truth.pointsMm.at("centre");
  for (Eigen::Index i = 0; i < moved->mesh.vertexCount(); i += 101)
    EXPECT_NEAR((moved->mesh.vertices.row(i).transpose() - movedCentre).norm(), radius, 0.6);
  EXPECT_LT((moved->truth.joints.ghMm - movedCentre).norm(), 1e-9);
  EXPECT_TRUE(
      (moved->truth.bodyFromMesh * moved->scanFromInput).isApprox(truth.bodyFromMesh, 1e-9));
  EXPECT_EQ(moved->truth.meshUnit, LengthUnit::Metre);
  EXPECT_EQ(still->truth.meshUnit, LengthUnit::Millimetre);
  // The file numbers in metres; the truth stays in mm.
  const Mesh inMetres = meshInUnit(moved->mesh, LengthUnit::Metre);
  EXPECT_LT((inMetres.vertices * 1000.0 - moved->mesh.vertices).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(moved->truth.provenance.at("scan_frame"), "random_rigid");
}

TEST(ScanSimulator, SameSeedSameScanOtherSeedOtherScan) {
  const Mesh body = test::uvSphere(50.0, 50, 100);
  ScanSimulatorOptions o = quickOptions();
  o.frame = ScanFrame::RandomRigid;
  const SubjectTruth truth = uprightTruth({0, 0, 0}, {0, 0, 0});
  const auto first = simulateScan(body, truth, o);
  const auto again = simulateScan(body, truth, o);
  o.seed = 2;
  const auto other = simulateScan(body, truth, o);
  ASSERT_TRUE(first && again && other);
  EXPECT_EQ(first->mesh.vertices, again->mesh.vertices);
  EXPECT_EQ(first->mesh.faces, again->mesh.faces);
  EXPECT_TRUE(first->scanFromInput.isApprox(again->scanFromInput, 0.0));
  EXPECT_FALSE(first->scanFromInput.isApprox(other->scanFromInput, 1e-3));
  // Other noise too, not only another frame.
  const Vertices back = transformPoints(other->scanFromInput.inverse(), other->mesh.vertices);
  const Vertices firstBack = transformPoints(first->scanFromInput.inverse(), first->mesh.vertices);
  EXPECT_TRUE(back.rows() != firstBack.rows() || (back - firstBack).cwiseAbs().maxCoeff() > 0.1);
}

TEST(ScanSimulator, BadOptionsAndBodiesGetNamedErrors) {
  const Mesh sphere = test::uvSphere(100.0, 40, 80);
  const SubjectTruth truth = uprightTruth({0, 0, 0}, {0, 0, 0});
  ScanSimulatorOptions o;
  o.spacingMm = 0.1;
  auto r = simulateScan(sphere, truth, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(r.error().message.find("spacing"), std::string::npos);
  o = {};
  o.noiseMm = -1;
  EXPECT_EQ(simulateScan(sphere, truth, o).error().code, ErrorCode::InvalidArgument);
  o = {};
  o.standoffMm = 2000;
  EXPECT_EQ(simulateScan(sphere, truth, o).error().code, ErrorCode::InvalidArgument);
  o = {};
  o.sweepPitchesDeg.clear();
  EXPECT_EQ(simulateScan(sphere, truth, o).error().code, ErrorCode::InvalidArgument);
  o = {};
  o.armRingStepMm = 2.0;  // 0 (no rings) or 10–1000 mm
  r = simulateScan(sphere, truth, o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("arm ring step"), std::string::npos) << r.error().message;
  EXPECT_EQ(simulateScan(Mesh{}, truth, {}).error().code, ErrorCode::TooFewElements);
  // A body given in metres is 0.2 mm wide: the scanner sees nothing and says why.
  Mesh tiny = sphere;
  tiny.vertices /= 1000.0;
  r = simulateScan(tiny, truth, quickOptions());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::ProcessingFailed);
  EXPECT_NE(r.error().message.find("units"), std::string::npos);
  // A body in mm read as metres is a kilometre wide: refused before any view is planned.
  Mesh huge = sphere;
  huge.vertices *= 1000.0;
  EXPECT_EQ(simulateScan(huge, truth, quickOptions()).error().code, ErrorCode::UnitsUndetermined);
  SubjectTruth skewed = truth;
  skewed.bodyFromMesh.linear() *= 2.0;
  EXPECT_EQ(simulateScan(sphere, skewed, quickOptions()).error().code,
            ErrorCode::InvalidParameters);
}
}  // namespace
}  // namespace exofit::mannequin
