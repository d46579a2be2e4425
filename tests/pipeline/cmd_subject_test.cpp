// SPDX-License-Identifier: GPL-3.0-or-later
// exofit subject, run as a user runs it: the built binary, its exit codes, files and JSON.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "exofit/core/error.h"
#include "exofit/io/truth_json.h"
#include "makehuman_test_data.h"
#include "test_files.h"

namespace exofit {
namespace {

using test::runCli;

// `exofit subject --makehuman DIR` followed by `args`.
std::vector<std::string> subjectArgs(const std::string& dir, std::vector<std::string> args) {
  args.insert(args.begin(), {"subject", "--makehuman", dir});
  return args;
}

TEST(CmdSubject, HelpTeachesTheParameters) {
  const auto run = runCli({"subject", "--help"});
  EXPECT_EQ(run.exitCode, 0);
  for (const char* word : {"gender", "age-years", "height", "realistic", "--pose", "35,90,10",
                           "--random-seed", "Example"})
    EXPECT_NE(run.out.find(word), std::string::npos) << word;
}

TEST(CmdSubject, BadUsageIsExitTwoBeforeAnyFileIsRead) {
  const test::TempDir dir("exofit_cmd_subject");
  const std::vector<std::string> outputs{"--out", (dir / "a.ply").string(), "--truth",
                                         (dir / "a.json").string(), "--json"};
  // The folder does not exist, yet the parameter error comes first.
  for (const std::vector<std::string>& bad :
       std::vector<std::vector<std::string>>{{"--set", "age=0.3"},
                                             {"--set", "gender=2"},
                                             {"--set", "size=1"},
                                             {"--set", "gender"},
                                             {"--pose", "35,90"},
                                             {"--pose", "35,200,10"},
                                             {"--modifier", "measure-upperarm-length=1.5"}}) {
    std::vector<std::string> args = subjectArgs("/nonexistent", bad);
    args.insert(args.end(), outputs.begin(), outputs.end());
    const auto run = runCli(args);
    EXPECT_EQ(run.exitCode, kExitUsage) << bad[1] << "\n" << run.err;
    const auto doc = nlohmann::json::parse(run.out, nullptr, false);
    ASSERT_FALSE(doc.is_discarded()) << bad[1] << ": " << run.out;
    EXPECT_EQ(doc["error"]["code"], "invalid_argument") << bad[1];
  }
  EXPECT_EQ(runCli(subjectArgs("/nonexistent", {})).exitCode, kExitUsage);  // no --out/--truth
  EXPECT_EQ(runCli(subjectArgs("/nonexistent", {"--out", (dir / "a.xyz").string(), "--truth",
                                                (dir / "a.json").string()}))
                .exitCode,
            kExitUsage);
  EXPECT_EQ(runCli(subjectArgs("/nonexistent", {"--out", (dir / "a.ply").string(), "--truth",
                                                (dir / "a.ply").string()}))
                .exitCode,
            kExitUsage);
  EXPECT_EQ(runCli(subjectArgs("/nonexistent", {"--out", (dir / "no/a.ply").string(), "--truth",
                                                (dir / "a.json").string()}))
                .exitCode,
            kExitProcessing);
  // Outputs never land inside the asset folder (an input).
  std::filesystem::create_directories(dir / "mh/3dobjs");
  const auto inside =
      runCli(subjectArgs((dir / "mh").string(), {"--out", (dir / "mh/3dobjs/base.obj").string(),
                                                 "--truth", (dir / "a.json").string(), "--json"}));
  EXPECT_EQ(inside.exitCode, kExitUsage) << inside.err;
  EXPECT_NE(inside.err.find("asset folder"), std::string::npos) << inside.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "mh/3dobjs/base.obj"));
  const auto missing = runCli(subjectArgs("/nonexistent", outputs));
  EXPECT_EQ(missing.exitCode, kExitBadInput);
  EXPECT_EQ(nlohmann::json::parse(missing.out)["error"]["code"], "file_not_found");
  EXPECT_NE(missing.err.find("/nonexistent"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "a.ply"));
}

TEST(CmdSubject, CorruptAssetFolderIsExitThreeNamingTheFile) {
  const test::TempDir dir("exofit_cmd_subject");
  std::filesystem::create_directories(dir / "mh/3dobjs");
  std::ofstream(dir / "mh/3dobjs/base.obj") << "v 1 2\n";  // a vertex with two numbers
  const auto run =
      runCli(subjectArgs((dir / "mh").string(), {"--out", (dir / "a.ply").string(), "--truth",
                                                 (dir / "a.json").string(), "--json"}));
  EXPECT_EQ(run.exitCode, kExitBadInput) << run.err;
  const auto doc = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(doc.is_discarded()) << run.out;
  EXPECT_EQ(doc["error"]["code"], "malformed_file");
  EXPECT_NE(run.err.find("base.obj:1"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "a.ply"));
  EXPECT_FALSE(std::filesystem::exists(dir / "a.json"));
}

TEST(CmdSubject, WritesTheSampleBodyAndItsTruth) {
  const auto assets = test::makeHumanAssetDir();
  const auto sample = test::makeHumanSampleDir() / "m_avg.ply";
  if (!std::filesystem::exists(assets) || !std::filesystem::exists(sample))
    GTEST_SKIP() << "MakeHuman assets or samples not found under " << EXOFIT_SHARED_DATA_DIR;
  const test::TempDir dir("exofit_cmd_subject");
  const auto args = subjectArgs(
      assets.string(), {"--set", "gender=1", "--pose", "35,90,10", "--id", "m_avg", "--out",
                        (dir / "m.ply").string(), "--truth", (dir / "m.json").string(), "--json"});
  const auto run = runCli(args);
  ASSERT_EQ(run.exitCode, kExitOk) << run.err;
  const auto summary = nlohmann::json::parse(run.out);
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_EQ(summary["mesh"]["vertices"], 13380);

  // The written mesh is the sample, in mm, vertex for vertex.
  const auto ours = test::readSamplePly(dir / "m.ply");
  const auto theirs = test::readSamplePly(sample);
  ASSERT_TRUE(ours && theirs);
  ASSERT_EQ(ours->verticesM.rows(), theirs->verticesM.rows());
  EXPECT_LT((ours->verticesM - 1000.0 * theirs->verticesM).rowwise().norm().maxCoeff(), 0.01);

  const auto truth = io::readTruth(dir / "m.json");
  ASSERT_TRUE(truth) << truth.error().message;
  const auto doc = test::readSampleJson(test::makeHumanSampleDir() / "m_avg.json");
  const auto& left = doc["ground_truth_posed"]["L"];
  auto metres = [](const nlohmann::json& a) -> Eigen::Vector3d {
    return Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>()) * 1000.0;
  };
  EXPECT_LT((truth->joints.ghMm - metres(left["GH"])).norm(), 0.01);
  EXPECT_LT((truth->joints.wristMm - metres(left["wrist"])).norm(), 0.01);
  EXPECT_LT(
      (truth->landmarksMm.at(LandmarkId::P1) - metres(left["SC_skin_anterior"]["xyz"])).norm(),
      0.01);
  EXPECT_EQ(truth->side, Side::Left);
  EXPECT_EQ(truth->subjectId, "m_avg");

  // Same command, same bytes.
  const std::string first = test::readBytes(dir / "m.ply") + test::readBytes(dir / "m.json");
  ASSERT_EQ(runCli(args).exitCode, kExitOk);
  EXPECT_EQ(test::readBytes(dir / "m.ply") + test::readBytes(dir / "m.json"), first);
}

TEST(CmdSubject, RandomSeedAndListTargets) {
  const auto assets = test::makeHumanAssetDir();
  if (!std::filesystem::exists(assets)) GTEST_SKIP() << "MakeHuman assets not found at " << assets;
  const test::TempDir dir("exofit_cmd_subject");
  const auto run = runCli(subjectArgs(
      assets.string(), {"--random-seed", "5", "--side", "right", "--out", (dir / "r.stl").string(),
                        "--truth", (dir / "r.json").string(), "--json"}));
  ASSERT_EQ(run.exitCode, kExitOk) << run.err;
  const auto summary = nlohmann::json::parse(run.out);
  EXPECT_EQ(summary["side"], "right");  // the explicit side overrides the draw
  EXPECT_EQ(summary["subject_id"], "makehuman_seed5");
  EXPECT_TRUE(std::filesystem::exists(dir / "r.stl"));
  const auto truth = io::readTruth(dir / "r.json");
  ASSERT_TRUE(truth) << truth.error().message;
  EXPECT_EQ(truth->provenance.at("random_seed"), "5");

  const auto list = runCli(subjectArgs(assets.string(), {"--list-targets", "--json"}));
  ASSERT_EQ(list.exitCode, kExitOk) << list.err;
  const auto listed = nlohmann::json::parse(list.out);
  EXPECT_NE(std::ranges::find(listed["modifiers"], "measure-upperarm-length"),
            listed["modifiers"].end());
}

}  // namespace
}  // namespace exofit
