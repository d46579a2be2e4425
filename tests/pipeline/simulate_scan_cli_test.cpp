// SPDX-License-Identifier: GPL-3.0-or-later
// exofit simulate-scan end to end: files, bytes, units, exit codes.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "exofit/core/mesh_validation.h"
#include "exofit/io/mesh_io.h"
#include "exofit/io/truth_json.h"
#include "test_meshes.h"

namespace exofit {
namespace {

namespace fs = std::filesystem;

struct Run {
  int exitCode = -1;
  std::string out;
};

Run runCli(const std::string& args) {
  const std::string command = std::string(EXOFIT_CLI_PATH) + " " + args + " 2>/dev/null";
  Run run;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return run;
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) run.out.append(buffer, n);
  const int status = ::pclose(pipe);
  run.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

std::string bytesOf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class SimulateScanCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("exofit_simulate_scan_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    Mesh ball = test::uvSphere(120.0, 90, 180);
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
  void TearDown() override { fs::remove_all(dir_); }

  std::string scanArgs(const std::string& name, const std::string& extra) const {
    return "simulate-scan " + (dir_ / "body.ply").string() + " --truth " +
           (dir_ / "body.truth.json").string() + " --out " + (dir_ / (name + ".ply")).string() +
           " --truth-out " + (dir_ / (name + ".truth.json")).string() + " --spacing 3 " + extra;
  }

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
  const Run run = runCli(scanArgs("m", "--units m --json"));
  ASSERT_EQ(run.exitCode, 0) << run.out;
  const auto doc = nlohmann::json::parse(run.out);
  EXPECT_EQ(doc["status"], "ok");
  EXPECT_EQ(doc["units"], "m");
  const auto truth = io::readTruth(dir_ / "m.truth.json");
  ASSERT_TRUE(truth) << truth.error().message;
  EXPECT_EQ(truth->meshUnit, LengthUnit::Metre);
  // Read in metres the scan is a ball of radius 120 mm about the truth's GH, wherever it moved.
  io::MeshReadOptions read;
  read.units = LengthUnit::Metre;
  const auto scan = io::readMesh(dir_ / "m.ply", read);
  ASSERT_TRUE(scan) << scan.error().message;
  EXPECT_EQ(scan->report.nonManifoldEdges, 0);
  EXPECT_GT((truth->joints.ghMm - Eigen::Vector3d(0, 0, 1200)).norm(), 1.0) << "moved";
  for (Eigen::Index i = 0; i < scan->mesh.vertexCount(); i += 53)
    EXPECT_NEAR((scan->mesh.vertices.row(i).transpose() - truth->joints.ghMm).norm(), 120.0, 3.0);
  // The body frame undoes the move: the top of the ball is up.
  const Vertices body = transformPoints(truth->bodyFromMesh, scan->mesh.vertices);
  EXPECT_NEAR(body.col(2).maxCoeff(), 1320.0, 3.0);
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
  // Read as metres the ball is 120 m wide: refused at the door (no unit makes it body-sized).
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
