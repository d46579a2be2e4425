// SPDX-License-Identifier: GPL-3.0-or-later
// exofit mannequin, run as a user runs it: the built binary, its exit codes, files and JSON.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "exofit/core/error.h"
#include "exofit/io/mesh_io.h"
#include "exofit/io/truth_json.h"
#include "test_files.h"

namespace exofit {
namespace {

using test::runCli;

std::vector<std::string> mannequinArgs(const test::TempDir& dir, std::vector<std::string> extra,
                                       const std::string& name = "m") {
  std::vector<std::string> args{"mannequin", "--out", (dir / (name + ".ply")).string(), "--truth",
                                (dir / (name + ".json")).string()};
  // A coarse mesh keeps the tests fast, unless the test gives its own (an option may appear once).
  if (std::ranges::find(extra, "--resolution") == extra.end())
    args.insert(args.end(), {"--resolution", "3"});
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(CmdMannequin, HelpTeachesPresetsKeysPoseAndAnExample) {
  const auto run = runCli({"mannequin", "--help"});
  EXPECT_EQ(run.exitCode, 0);
  for (const char* word : {"female_p5", "male_p95", "upper_arm_length", "wrist_circumference", "mm",
                           "--pose", "30-40", "--seed", "Example", "--side"})
    EXPECT_NE(run.out.find(word), std::string::npos) << word;
}

TEST(CmdMannequin, WritesAClosedMeshAndItsTruth) {
  const test::TempDir dir("exofit_cmd_mannequin");
  const auto run =
      runCli(mannequinArgs(dir, {"--preset", "female_p50", "--side", "left", "--pose", "32,95,15",
                                 "--set", "upper_arm_length=280", "--seed", "4", "--json"}));
  ASSERT_EQ(run.exitCode, 0) << run.err;
  const auto doc = nlohmann::json::parse(run.out);
  EXPECT_EQ(doc["status"], "ok");
  EXPECT_EQ(doc["side"], "left");
  EXPECT_NEAR(doc["dimensions_mm"]["d3"].get<double>(), 280.0, 1.0);
  const auto mesh = io::readMesh(dir / "m.ply");
  ASSERT_TRUE(mesh) << mesh.error().message;
  EXPECT_TRUE(mesh->report.closed);
  EXPECT_EQ(mesh->report.components, 1);
  EXPECT_EQ(mesh->units.unit, LengthUnit::Millimetre);
  const auto truth = io::readTruth(dir / "m.json");
  ASSERT_TRUE(truth) << truth.error().message;
  EXPECT_EQ(truth->side, Side::Left);
  EXPECT_NEAR(truth->pose.at("abduction_deg"), 32.0, 1e-9);
  EXPECT_EQ(truth->parameters.at("upper_arm_length_mm"), 280.0);
  EXPECT_EQ(truth->provenance.at("seed"), "4");
  EXPECT_NE(truth->provenance.at("command").find("--set upper_arm_length=280"), std::string::npos);
  EXPECT_NE(truth->generator.find("exofit mannequin"), std::string::npos);
  // No staging file is left beside the outputs.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 2);
}

TEST(CmdMannequin, SameSeedSameBytesDifferentSeedDifferentFile) {
  const test::TempDir dir("exofit_cmd_mannequin");
  ASSERT_EQ(runCli(mannequinArgs(dir, {"--seed", "9"}, "a")).exitCode, 0);
  ASSERT_EQ(runCli(mannequinArgs(dir, {"--seed", "9"}, "b")).exitCode, 0);
  ASSERT_EQ(runCli(mannequinArgs(dir, {"--seed", "10"}, "c")).exitCode, 0);
  EXPECT_EQ(test::readBytes(dir / "a.ply"), test::readBytes(dir / "b.ply"));
  EXPECT_NE(test::readBytes(dir / "a.ply"), test::readBytes(dir / "c.ply"));
}

TEST(CmdMannequin, BadUsageIsExitTwoAndWritesNothing) {
  const test::TempDir dir("exofit_cmd_mannequin");
  for (const std::vector<std::string>& bad :
       std::vector<std::vector<std::string>>{{"--preset", "male_p51"},
                                             {"--set", "upper_arm_lenght=300"},
                                             {"--set", "upper_arm_length"},
                                             {"--set", "upper_arm_length=3x"},
                                             {"--set", "stature=50"},
                                             {"--pose", "35,90"},
                                             {"--pose", "95,90,10"},
                                             {"--resolution", "0.1"},
                                             {"--side", "both"}}) {
    auto args = mannequinArgs(dir, bad);
    args.push_back("--json");
    const auto run = runCli(args);
    EXPECT_EQ(run.exitCode, kExitUsage) << bad[1] << "\n" << run.err;
    if (bad[0] != "--side") {  // CLI11 refuses that one before the command runs
      const auto doc = nlohmann::json::parse(run.out, nullptr, false);
      ASSERT_FALSE(doc.is_discarded()) << bad[1] << ": " << run.out;
      EXPECT_EQ(doc["error"]["code"], "invalid_argument") << bad[1];
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "m.ply")) << bad[1];
    EXPECT_FALSE(std::filesystem::exists(dir / "m.json")) << bad[1];
  }
  const std::vector<std::string> same{"mannequin", "--out", (dir / "x.ply").string(), "--truth",
                                      (dir / "x.ply").string()};
  EXPECT_EQ(runCli(same).exitCode, kExitUsage);
  const std::vector<std::string> format{"mannequin", "--out", (dir / "x.xyz").string(), "--truth",
                                        (dir / "x.json").string()};
  EXPECT_EQ(runCli(format).exitCode, kExitUsage);
}

TEST(CmdMannequin, PoseOutsideTheProtocolWarnsAndStillWrites) {
  const test::TempDir dir("exofit_cmd_mannequin");
  const auto run = runCli(mannequinArgs(dir, {"--pose", "45,90,10"}));
  EXPECT_EQ(run.exitCode, 0) << run.err;
  EXPECT_NE(run.err.find("warning"), std::string::npos);
  EXPECT_NE(run.err.find("abduction 45.0"), std::string::npos) << run.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "m.ply"));
}

TEST(CmdMannequin, UnwritableOutputFailsWithoutLeavingAMesh) {
  const test::TempDir dir("exofit_cmd_mannequin");
  const std::vector<std::string> args{"mannequin",
                                      "--resolution",
                                      "3",
                                      "--out",
                                      (dir / "m.ply").string(),
                                      "--truth",
                                      (dir / "missing" / "m.json").string()};
  const auto run = runCli(args);
  EXPECT_EQ(run.exitCode, kExitProcessing) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "m.ply"));
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 0);
}

}  // namespace
}  // namespace exofit
