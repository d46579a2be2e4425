// SPDX-License-Identifier: GPL-3.0-or-later
// exofit workspace, mocap, volume and fit as a user meets them: outputs, --json keys, exit codes.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "c3d_writer.h"
#include "cli_runner.h"
#include "exofit/core/error.h"
#include "exofit/io/mesh_io.h"
#include "exofit/io/point_cloud_io.h"
#include "exofit/io/truth_json.h"
#include "exofit/kinematics/batch_fk.h"
#include "exofit/kinematics/forward_kinematics.h"
#include "synthetic_subject.h"
#include "test_clouds.h"
#include "test_files.h"

namespace exofit {
namespace {

namespace fs = std::filesystem;
using test::parseJson;
using test::runCli;

std::string writeCloud(const test::TempDir& dir, const std::string& name, const Vertices& p) {
  PointCloud c;
  c.points = p;
  const fs::path path = dir / name;
  EXPECT_TRUE(io::writePointCloud(path, c));
  return path.string();
}

// A C3D recording with an ISB thorax triangle and a square wrist bracelet moving in a circle.
std::string writeRecording(const test::TempDir& dir) {
  test::C3dSpec s;
  s.labels = {"Subj:IJ", "Subj:PXT8", "Subj:C7IJ", "W1", "W2", "W3", "W4"};
  for (int f = 0; f < 40; ++f) {
    const double a = f * 0.15;
    const Eigen::Vector3d wrist(300 * std::cos(a), 300 * std::sin(a), 100.0 + f);
    std::vector<std::array<double, 3>> frame{{0, 0, 1400}, {0, -60, 1200}, {0, -60, 1430}};
    for (const Eigen::Vector3d& o : {Eigen::Vector3d(15, 0, 0), Eigen::Vector3d(0, 15, 0),
                                     Eigen::Vector3d(-15, 0, 0), Eigen::Vector3d(0, -15, 0)})
      frame.push_back({wrist.x() + o.x(), wrist.y() + o.y(), 1400 + wrist.z() + o.z()});
    s.frames.push_back(frame);
  }
  const fs::path path = dir / "trial.c3d";
  test::writeBytes(path, test::writeC3d(s));
  return path.string();
}

TEST(CliWorkspace, HelpTeaches) {
  for (const char* command : {"workspace", "mocap", "volume", "fit"}) {
    const auto r = runCli({command, "--help"});
    EXPECT_EQ(r.exitCode, kExitOk) << command;
    EXPECT_NE(r.out.find("Example"), std::string::npos) << command;
    EXPECT_NE(r.out.find("--json"), std::string::npos) << command;
  }
  EXPECT_NE(runCli({"volume", "--help"}).out.find("smallest radius"), std::string::npos);
}

TEST(CliWorkspace, MocapWritesTheCloudInThePlateFrame) {
  test::TempDir dir("exofit_cli_mocap");
  const std::string trial = writeRecording(dir);
  const std::string out = (dir / "human.ply").string();
  const auto r = runCli({"mocap", trial, "--plate", "IJ,PXT8,C7IJ", "--bracelet", "W1,W2,W3,W4",
                         "--out", out, "--json"});
  ASSERT_EQ(r.exitCode, kExitOk) << r.err;
  const nlohmann::json doc = parseJson(r.out);
  EXPECT_EQ(doc["status"], "ok");
  EXPECT_EQ(doc["points"], 40);
  EXPECT_EQ(doc["files"][0]["skipped_missing_plate"], 0);
  Result<io::LoadedCloud> cloud = io::readPointCloud(out);
  ASSERT_TRUE(cloud) << cloud.error().message;
  // The lab's x (300 mm from IJ at a = 0) is the body's... lab axes equal body axes here.
  EXPECT_NEAR(cloud->cloud.points(0, 0), 300.0, 1e-3);
  EXPECT_NEAR(cloud->cloud.points(0, 2), 100.0, 1e-3);
  // A marker the file does not have: bad input, named in the JSON error.
  const auto missing = runCli({"mocap", trial, "--plate", "IJ,PXT8,NOPE", "--bracelet",
                               "W1,W2,W3,W4", "--out", out, "--json"});
  EXPECT_EQ(missing.exitCode, kExitBadInput);
  EXPECT_EQ(parseJson(missing.out)["error"]["code"], "missing_data");
  EXPECT_NE(missing.err.find("NOPE"), std::string::npos);
  // No preset fits these labels and no markers given.
  EXPECT_EQ(runCli({"mocap", trial, "--out", out}).exitCode, kExitBadInput);
  EXPECT_EQ(
      runCli({"mocap", trial, "--plate", "IJ,PXT8,C7IJ", "--bracelet", "W1,W2,W3,W4"}).exitCode,
      kExitUsage);  // --out is required
  EXPECT_EQ(runCli({"mocap", trial, "--plate", "IJ,PXT8,C7IJ", "--bracelet", "W1,W2,W3,W4", "--out",
                    trial})
                .exitCode,
            kExitUsage);  // would overwrite its input
}

TEST(CliWorkspace, MocapReadsRealDataWithItsPreset) {
  const fs::path c3d =
      fs::path(EXOFIT_SHARED_DATA_DIR) / "pyomeca-irsst-upperlimb" / "markers_analogs.c3d";
  if (!fs::exists(c3d)) GTEST_SKIP() << "shared data not found at " << c3d;
  test::TempDir dir("exofit_cli_mocap_real");
  const auto r = runCli({"mocap", c3d.string(), "--out", (dir / "w.xyz").string(), "--json"});
  ASSERT_EQ(r.exitCode, kExitOk) << r.err;
  const nlohmann::json doc = parseJson(r.out);
  EXPECT_EQ(doc["preset"], "pyomeca-irsst-right");
  EXPECT_EQ(doc["files"][0]["one_diagonal"], 29);
}

TEST(CliWorkspace, VolumeReportsTheHullAndWritesItsSurface) {
  test::TempDir dir("exofit_cli_volume");
  const std::string cloud =
      writeCloud(dir, "ball.xyz", test::sampleBall(8000, 100.0, test::Boundary::Sampled));
  const std::string surface = (dir / "hull.ply").string();
  const auto r = runCli({"volume", cloud, "--surface", surface, "--json"});
  ASSERT_EQ(r.exitCode, kExitOk) << r.err;
  const nlohmann::json doc = parseJson(r.out);
  for (const char* key : {"volume_m3", "alpha_radius_mm", "points"})
    EXPECT_TRUE(doc.contains(key)) << key;
  EXPECT_NEAR(doc["volume_m3"].get<double>() / (test::ballVolume(100.0) * 1e-9), 1.0, 0.03);
  EXPECT_TRUE(doc["radius_automatic"].get<bool>());
  Result<io::LoadedMesh> mesh = io::readMesh(surface, {.units = LengthUnit::Millimetre});
  ASSERT_TRUE(mesh) << mesh.error().message;
  EXPECT_TRUE(mesh->report.closed);
  const auto alpha = runCli({"volume", cloud, "--method", "alpha", "--alpha",
                             std::to_string(doc["alpha_radius_mm"].get<double>()), "--json"});
  ASSERT_EQ(alpha.exitCode, kExitOk) << alpha.err;
  EXPECT_NEAR(parseJson(alpha.out)["volume_m3"].get<double>(), doc["volume_m3"].get<double>(),
              1e-9);
  EXPECT_EQ(runCli({"volume", cloud, "--alpha", "-3"}).exitCode, kExitUsage);
  EXPECT_EQ(runCli({"volume", cloud, "--method", "convex"}).exitCode, kExitUsage);
  Vertices three(3, 3);
  three << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  const auto tooFew = runCli({"volume", writeCloud(dir, "three.xyz", three), "--json"});
  EXPECT_EQ(tooFew.exitCode, kExitBadInput);
  EXPECT_EQ(parseJson(tooFew.out)["error"]["code"], "too_few_elements");
}

TEST(CliWorkspace, FitGivesPAndPlots) {
  test::TempDir dir("exofit_cli_fit");
  const std::string human =
      writeCloud(dir, "human.xyz", test::sampleBall(6000, 80.0, test::Boundary::Sampled));
  const std::string device = writeCloud(
      dir, "device.xyz",
      test::sampleBall(6000, 100.0, test::Boundary::Sampled, Eigen::Vector3d::Zero(), 5));
  const std::string svg = (dir / "fit.svg").string(), png = (dir / "fit.png").string();
  const auto r = runCli({"fit", "--human", human, "--device", device, "--label", "big", "--plot",
                         svg, "--plot", png, "--json"});
  ASSERT_EQ(r.exitCode, kExitOk) << r.err;
  const nlohmann::json doc = parseJson(r.out);
  for (const char* key : {"human_m3", "device_m3", "intersection_m3", "P0", "P1"})
    ASSERT_TRUE(doc.contains(key)) << key;
  EXPECT_NEAR(doc["P0"].get<double>(), 1.0, 1e-6);  // the device engulfs the user
  EXPECT_NEAR(doc["P1"].get<double>(), 0.512, 0.03);
  EXPECT_EQ(doc["devices"][0]["label"], "big");
  EXPECT_TRUE(fs::exists(svg));
  EXPECT_TRUE(fs::exists(png));
  EXPECT_NE(test::readBytes(svg).find("big"), std::string::npos);
  EXPECT_EQ(runCli({"fit", "--human", human, "--device", device, "--label", "a", "--label", "b"})
                .exitCode,
            kExitUsage);
  EXPECT_EQ(
      runCli({"fit", "--human", human, "--device", device, "--plot", (dir / "f.gif").string()})
          .exitCode,
      kExitUsage);
}

TEST(CliWorkspace, WorkspaceSweepsTheTable2Model) {
  test::TempDir dir("exofit_cli_workspace");
  const std::string out = (dir / "coronal.ply").string();
  const auto r = runCli(
      {"workspace", "--table2", "--variant", "coronal", "--step", "30", "--out", out, "--json"});
  ASSERT_EQ(r.exitCode, kExitOk) << r.err;
  const nlohmann::json doc = parseJson(r.out);
  EXPECT_EQ(doc["status"], "ok");
  EXPECT_EQ(doc["points"], 4320);
  EXPECT_EQ(doc["sampling"], "grid 30° (2×8×9×5×6 = 4320 poses)");
  EXPECT_EQ(doc["grid_samples"], nlohmann::json({2, 8, 9, 5, 6}));
  EXPECT_NEAR(doc["ranges_deg"]["abduction"][1].get<double>(), 160.0, 1e-9);
  Result<io::LoadedCloud> cloud = io::readPointCloud(out);
  ASSERT_TRUE(cloud) << cloud.error().message;
  ASSERT_EQ(cloud->cloud.size(), 4320);
  // The last pose is every joint at its maximum.
  const kinematics::ExoskeletonModel model =
      kinematics::table2Model(kinematics::Variant::CoronalClavicle);
  JointAngles top;
  for (int j = 0; j < kJointCount; ++j) top[j] = model.jointRanges()[j].maxRad;
  EXPECT_LT(
      (cloud->cloud.points.row(4319).transpose() - kinematics::trackedPoint(model, top)).norm(),
      1e-3);  // PLY stores floats

  const auto q =
      runCli({"workspace", "--table2", "--variant", "none", "--samples", "500", "--sequence",
              "halton", "--elbow", "10,120", "--out", (dir / "none.xyz").string(), "--json"});
  ASSERT_EQ(q.exitCode, kExitOk) << q.err;
  EXPECT_EQ(parseJson(q.out)["sampling"], "halton 500 poses");
  EXPECT_NEAR(parseJson(q.out)["ranges_deg"]["elbow"][0].get<double>(), 10.0, 1e-9);

  // Without --step or --samples: 200000 Sobol poses (grid clouds defeat the automatic R).
  const auto d =
      runCli({"workspace", "--table2", "--out", (dir / "default.ply").string(), "--json"});
  ASSERT_EQ(d.exitCode, kExitOk) << d.err;
  EXPECT_EQ(parseJson(d.out)["sampling"], "sobol 200000 poses");
  EXPECT_TRUE(parseJson(d.out)["grid_samples"].is_null());

  // Usage errors: no model, two models, grid and samples together, a bad elbow range.
  EXPECT_EQ(runCli({"workspace", "--out", out}).exitCode, kExitUsage);
  EXPECT_EQ(
      runCli({"workspace", "--table2", "--step", "10", "--samples", "100", "--out", out}).exitCode,
      kExitUsage);
  EXPECT_EQ(runCli({"workspace", "--table2", "--variant", "sagittal", "--out", out}).exitCode,
            kExitUsage);
  EXPECT_EQ(runCli({"workspace", "--table2", "--elbow", "90", "--out", out}).exitCode, kExitUsage);
  const auto reversed =
      runCli({"workspace", "--table2", "--elbow", "120,10", "--out", out, "--json"});
  EXPECT_EQ(reversed.exitCode, kExitUsage);
  EXPECT_EQ(parseJson(reversed.out)["error"]["code"], "invalid_argument");
  EXPECT_EQ(runCli({"workspace", "--table2", "--step", "0.1", "--out", out}).exitCode, kExitUsage);
}

// The whole chain a user runs: params from a subject, the device's sweep, the human cloud
// from a real recording, P(k).
TEST(CliWorkspace, FitOfAParamsFileAgainstAMocapTrial) {
  const fs::path c3d =
      fs::path(EXOFIT_SHARED_DATA_DIR) / "pyomeca-irsst-upperlimb" / "markers_analogs.c3d";
  if (!fs::exists(c3d)) GTEST_SKIP() << "shared data not found at " << c3d;
  test::TempDir dir("exofit_cli_fit_params");
  const fs::path truth = dir / "subject.truth.json";
  ASSERT_TRUE(io::writeTruth(truth, test::syntheticTruth()));
  const std::string params = (dir / "params.json").string();
  ASSERT_EQ(runCli({"params", truth.string(), "--out", params}).exitCode, kExitOk);
  const std::string device = (dir / "device.ply").string();
  const auto w = runCli({"workspace", "--params", params, "--variant", "coronal", "--samples",
                         "20000", "--out", device, "--json"});
  ASSERT_EQ(w.exitCode, kExitOk) << w.err;
  EXPECT_EQ(parseJson(w.out)["model"], params);
  EXPECT_EQ(runCli({"workspace", "--params", params, "--out", params}).exitCode, kExitUsage);
  const std::string human = (dir / "human.ply").string();
  ASSERT_EQ(runCli({"mocap", c3d.string(), "--out", human}).exitCode, kExitOk);
  const auto f = runCli({"fit", "--human", human, "--device", device, "--json"});
  ASSERT_EQ(f.exitCode, kExitOk) << f.err;
  const nlohmann::json doc = parseJson(f.out);
  const double p0 = doc["P0"].get<double>(), p1 = doc["P1"].get<double>();
  EXPECT_GT(p0, 0.0);
  EXPECT_LE(p0, 1.0);
  EXPECT_GT(p1, 0.0);
  EXPECT_LE(p1, 1.0);
  EXPECT_NEAR(p0 * doc["human_m3"].get<double>(), p1 * doc["device_m3"].get<double>(), 1e-9);
  const nlohmann::json& d = doc["devices"][0];
  EXPECT_NEAR(d["intersection_columns_m3"].get<double>(), d["intersection_m3"].get<double>(),
              0.02 * d["intersection_m3"].get<double>());
}

}  // namespace
}  // namespace exofit
