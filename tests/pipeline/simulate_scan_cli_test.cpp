// SPDX-License-Identifier: GPL-3.0-or-later
// exofit simulate-scan end to end: files, bytes, units, exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "exofit/core/mesh_validation.h"
#include "exofit/io/mesh_io.h"
#include "exofit/io/truth_json.h"
#include "test_files.h"
#include "test_meshes.h"

namespace exofit {
namespace {

namespace fs = std::filesystem;

// Runs `exofit ARGS` (split at spaces; the test's paths have none).
test::CliResult runCli(const std::string& args) {
  std::vector<std::string> words;
  std::istringstream in(args);
  for (std::string w; in >> w;) words.push_back(w);
  return test::runCli(words);
}

std::string bytesOf(const fs::path& path) { return test::readBytes(path); }

class SimulateScanCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = temp_.path();
    // A ball 32 cm across, the smallest extent a body may have.
    Mesh ball = test::uvSphere(160.0, 90, 180);
    ball.vertices.col(2).array() += 1200.0;
    ASSERT_TRUE(io::writeMesh(dir_ / "body.ply", ball));
    SubjectTruth truth;
    truth.subjectId = "ball";
    truth.joints = {.scMm = {0, 0, 1250},
                    .ghMm = {0, 0, 1200},
                    .elbowMm = {0, 0, 1200},
                    .wristMm = {0, 0, 1200}};
    ASSERT_TRUE(io::writeTruth(dir_ / "body.truth.json", truth));
  }

  std::string scanArgs(const std::string& name, const std::string& extra) const {
    return "simulate-scan " + (dir_ / "body.ply").string() + " --truth " +
           (dir_ / "body.truth.json").string() + " --out " + (dir_ / (name + ".ply")).string() +
           " --truth-out " + (dir_ / (name + ".truth.json")).string() + " --spacing 5 " + extra;
  }

  test::TempDir temp_{"exofit_simulate_scan"};
  fs::path dir_;
};

TEST_F(SimulateScanCli, SameSeedSameBytesOtherSeedOtherBytes) {
  ASSERT_EQ(runCli(scanArgs("a", "--seed 5")).exitCode, 0);
  ASSERT_EQ(runCli(scanArgs("b", "--seed 5")).exitCode, 0);
  ASSERT_EQ(runCli(scanArgs("c", "--seed 6")).exitCode, 0);
  EXPECT_EQ(bytesOf(dir_ / "a.ply"), bytesOf(dir_ / "b.ply"));
  EXPECT_EQ(bytesOf(dir_ / "a.truth.json"), bytesOf(dir_ / "b.truth.json"));
  EXPECT_NE(bytesOf(dir_ / "a.ply"), bytesOf(dir_ / "c.ply"));
  EXPECT_NE(bytesOf(dir_ / "a.truth.json"), bytesOf(dir_ / "c.truth.json"));
}

TEST_F(SimulateScanCli, MetresAndTransformReachTheFilesConsistently) {
  const test::CliResult run = runCli(scanArgs("m", "--units m --json"));
  ASSERT_EQ(run.exitCode, 0) << run.out;
  const auto doc = nlohmann::json::parse(run.out);
  EXPECT_EQ(doc["status"], "ok");
  EXPECT_EQ(doc["units"], "m");
  const auto truth = io::readTruth(dir_ / "m.truth.json");
  ASSERT_TRUE(truth) << truth.error().message;
  EXPECT_EQ(truth->meshUnit, LengthUnit::Metre);
  // Read in metres the scan is a ball of radius 160 mm about the truth's GH, wherever it moved.
  io::MeshReadOptions read;
  read.units = LengthUnit::Metre;
  const auto scan = io::readMesh(dir_ / "m.ply", read);
  ASSERT_TRUE(scan) << scan.error().message;
  EXPECT_EQ(scan->report.nonManifoldEdges, 0);
  EXPECT_GT((truth->joints.ghMm - Eigen::Vector3d(0, 0, 1200)).norm(), 1.0) << "moved";
  for (Eigen::Index i = 0; i < scan->mesh.vertexCount(); i += 53)
    EXPECT_NEAR((scan->mesh.vertices.row(i).transpose() - truth->joints.ghMm).norm(), 160.0, 3.0);
  // The body frame undoes the move: the top of the ball is up.
  const Vertices body = transformPoints(truth->bodyFromMesh, scan->mesh.vertices);
  EXPECT_NEAR(body.col(2).maxCoeff(), 1360.0, 3.0);
  EXPECT_EQ(doc["vertices"], scan->mesh.vertexCount());
}

TEST_F(SimulateScanCli, BadInputsFailWithTheDocumentedCodesAndNoOutput) {
  EXPECT_EQ(runCli(scanArgs("x", "--spacing 0.1")).exitCode, 2);
  EXPECT_EQ(runCli(scanArgs("x", "--crop knees")).exitCode, 2);
  EXPECT_EQ(runCli(scanArgs("x", "--units furlong")).exitCode, 2);
  const std::string missing = "simulate-scan " + (dir_ / "none.ply").string() + " --truth " +
                              (dir_ / "body.truth.json").string() + " --out " +
                              (dir_ / "x.ply").string() + " --truth-out " +
                              (dir_ / "x.truth.json").string();
  EXPECT_EQ(runCli(missing).exitCode, 3);
  // Read as metres the ball is 320 m wide: refused (no person is that large).
  EXPECT_EQ(runCli(scanArgs("x", "--body-units m")).exitCode, 3);
  EXPECT_FALSE(fs::exists(dir_ / "x.ply"));
  EXPECT_FALSE(fs::exists(dir_ / "x.truth.json"));
  // The output may not overwrite the input.
  const std::string overwrite = "simulate-scan " + (dir_ / "body.ply").string() + " --truth " +
                                (dir_ / "body.truth.json").string() + " --out " +
                                (dir_ / "body.ply").string() + " --truth-out " +
                                (dir_ / "x.truth.json").string();
  EXPECT_EQ(runCli(overwrite).exitCode, 2);
}

}  // namespace
}  // namespace exofit
