// SPDX-License-Identifier: GPL-3.0-or-later
// The scan simulator on a real third-party body: a MakeHuman hm08 posed sample (CC0, metres,
// +Y up, +Z anterior, +X = the subject's left; ../shared/data/makehuman-hm08-posed-samples).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "exofit/core/mesh_validation.h"
#include "exofit/io/mesh_io.h"
#include "exofit/mannequin/ray_caster.h"
#include "exofit/mannequin/scan_simulator.h"

namespace exofit::mannequin {
namespace {

namespace fs = std::filesystem;

const fs::path kSamples = fs::path(EXOFIT_SHARED_DATA_DIR) / "makehuman-hm08-posed-samples";

Eigen::Vector3d metresToMm(const nlohmann::json& p) {
  return 1000.0 * Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
}

// The sample's truth: body frame x = −X (subject's right), y = Z (anterior), z = Y (up); the
// posed arm is the left one.
SubjectTruth makeHumanTruth(const nlohmann::json& doc) {
  SubjectTruth t;
  t.subjectId = doc["subject"].get<std::string>();
  t.side = Side::Left;
  t.meshUnit = LengthUnit::Metre;
  Eigen::Matrix3d bodyFromMesh;
  bodyFromMesh << -1, 0, 0, 0, 0, 1, 0, 1, 0;
  t.bodyFromMesh = makeRigid(bodyFromMesh, Eigen::Vector3d::Zero());
  const nlohmann::json& left = doc["ground_truth_posed"]["L"];
  t.joints = {.scMm = metresToMm(left["SC"]),
              .ghMm = metresToMm(left["GH"]),
              .elbowMm = metresToMm(left["elbow"]),
              .wristMm = metresToMm(left["wrist"])};
  return t;
}

// Distance from `p` to the nearest vertex of `mesh`.
double nearestVertex(const Mesh& mesh, const Eigen::Vector3d& p) {
  return (mesh.vertices.rowwise() - p.transpose()).rowwise().norm().minCoeff();
}

TEST(ScanSimulatorMakeHuman, PosedSampleScansIntoAManifoldSurfaceWithTheTruthInPlace) {
  if (!fs::exists(kSamples / "m_avg.ply"))
    GTEST_SKIP() << "MakeHuman posed samples not found at " << kSamples
                 << " (../shared/data is not part of the repository)";
  io::MeshReadOptions read;
  read.units = LengthUnit::Metre;
  const auto body = io::readMesh(kSamples / "m_avg.ply", read);
  ASSERT_TRUE(body) << body.error().message;
  std::ifstream in(kSamples / "m_avg.json");
  const SubjectTruth truth = makeHumanTruth(nlohmann::json::parse(in));

  ScanSimulatorOptions o;
  o.spacingMm = 3.0;
  o.crop = {CropRegion::Head};
  const auto scan = simulateScan(body->mesh, truth, o);
  ASSERT_TRUE(scan) << scan.error().message;
  const ValidationReport v = validateMesh(scan->mesh);
  EXPECT_EQ(v.nonManifoldEdges, 0);
  EXPECT_LE(v.components, 4) << "one body, perhaps a separate hand or arm";
  EXPECT_GT(v.boundaryLoops.size(), 1u) << "holes where the scanner could not see";
  const double covered = scan->report.surfaceAreaMm2 / scan->report.inputAreaMm2;
  EXPECT_GT(covered, 0.5);
  EXPECT_LT(covered, 0.98);

  // The truth moved with the scan: each joint is as far from the scanned surface as it was from
  // the body's (within the noise, the fusion and the holes of the scan).
  const Mesh bodyMm = body->mesh;
  const std::pair<Eigen::Vector3d, Eigen::Vector3d> joints[] = {
      {truth.joints.elbowMm, scan->truth.joints.elbowMm},
      {truth.joints.wristMm, scan->truth.joints.wristMm}};
  for (const auto& [before, after] : joints)
    EXPECT_NEAR(nearestVertex(scan->mesh, after), nearestVertex(bodyMm, before), 6.0);
  // And the scan is in its own frame, not the body's.
  EXPECT_GT((scan->truth.joints.ghMm - truth.joints.ghMm).norm(), 10.0);
  // The head crop: nothing above SC + 60 mm in the body frame.
  const Vertices inBody = transformPoints(scan->truth.bodyFromMesh, scan->mesh.vertices);
  const double scZ = (truth.bodyFromMesh * truth.joints.scMm).z();
  EXPECT_LE(inBody.col(2).maxCoeff(), scZ + o.headCropAboveScMm + 1e-6);
}

}  // namespace
}  // namespace exofit::mannequin
