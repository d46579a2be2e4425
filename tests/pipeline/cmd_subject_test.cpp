// SPDX-License-Identifier: GPL-3.0-or-later
// exofit subject, run as a user runs it: the built binary, its exit codes, files and JSON.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "exofit/io/truth_json.h"
#include "makehuman_test_data.h"

namespace exofit {
namespace {

struct CliRun {
  int exitCode = -1;
  std::string out;  // stdout
};

// Runs the exofit binary with `args` (shell-quoted by the caller), stderr discarded.
CliRun runExofit(const std::string& args) {
  const std::string command = std::string("'") + EXOFIT_CLI_PATH + "' " + args + " 2>/dev/null";
  CliRun run;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer{};
  std::size_t got = 0;
  while ((got = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.out.append(buffer.data(), got);
  const int status = ::pclose(pipe);
  run.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

std::string readBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path tempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("exofit_cmd_subject_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(CmdSubject, HelpTeachesTheParameters) {
  const CliRun run = runExofit("subject --help");
  EXPECT_EQ(run.exitCode, 0);
  for (const char* word : {"gender", "age-years", "height", "realistic", "--pose", "35,90,10",
                           "--random-seed", "Example"})
    EXPECT_NE(run.out.find(word), std::string::npos) << word;
}

TEST(CmdSubject, BadUsageIsExitTwoBeforeAnyFileIsRead) {
  const auto dir = tempDir("usage");
  const std::string outputs =
      " --out '" + (dir / "a.ply").string() + "' --truth '" + (dir / "a.json").string() + "'";
  // The folder does not exist, yet the parameter error comes first.
  for (const std::string& args :
       {std::string("--set age=0.3"), std::string("--set gender=2"), std::string("--set size=1"),
        std::string("--set gender"), std::string("--pose 35,90"), std::string("--pose 35,200,10"),
        std::string("--modifier measure-upperarm-length=1.5")}) {
    const CliRun run = runExofit("subject --makehuman /nonexistent " + args + outputs + " --json");
    EXPECT_EQ(run.exitCode, 2) << args;
    const auto doc = nlohmann::json::parse(run.out, nullptr, false);
    ASSERT_FALSE(doc.is_discarded()) << args << ": " << run.out;
    EXPECT_EQ(doc["error"]["code"], "invalid_argument") << args;
  }
  EXPECT_EQ(runExofit("subject --makehuman /nonexistent").exitCode, 2);  // no --out/--truth
  const CliRun missing = runExofit("subject --makehuman /nonexistent" + outputs + " --json");
  EXPECT_EQ(missing.exitCode, 3);
  EXPECT_EQ(nlohmann::json::parse(missing.out)["error"]["code"], "file_not_found");
  EXPECT_FALSE(std::filesystem::exists(dir / "a.ply"));
}

TEST(CmdSubject, WritesTheSampleBodyAndItsTruth) {
  const auto assets = test::makeHumanAssetDir();
  const auto sample = test::makeHumanSampleDir() / "m_avg.ply";
  if (!std::filesystem::exists(assets) || !std::filesystem::exists(sample))
    GTEST_SKIP() << "MakeHuman assets or samples not found under " << EXOFIT_SHARED_DATA_DIR;
  const auto dir = tempDir("sample");
  const std::string args = "subject --makehuman '" + assets.string() +
                           "' --set gender=1 --pose 35,90,10 --id m_avg --out '" +
                           (dir / "m.ply").string() + "' --truth '" + (dir / "m.json").string() +
                           "' --json";
  const CliRun run = runExofit(args);
  ASSERT_EQ(run.exitCode, 0) << run.out;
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
  auto metres = [](const nlohmann::json& a) {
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
  const std::string again = args;
  const std::string first = readBytes(dir / "m.ply") + readBytes(dir / "m.json");
  ASSERT_EQ(runExofit(again).exitCode, 0);
  EXPECT_EQ(readBytes(dir / "m.ply") + readBytes(dir / "m.json"), first);
}

TEST(CmdSubject, RandomSeedAndListTargets) {
  const auto assets = test::makeHumanAssetDir();
  if (!std::filesystem::exists(assets)) GTEST_SKIP() << "MakeHuman assets not found at " << assets;
  const auto dir = tempDir("random");
  const CliRun run = runExofit("subject --makehuman '" + assets.string() +
                            "' --random-seed 5 --side right --out '" + (dir / "r.stl").string() +
                            "' --truth '" + (dir / "r.json").string() + "' --json");
  ASSERT_EQ(run.exitCode, 0) << run.out;
  const auto summary = nlohmann::json::parse(run.out);
  EXPECT_EQ(summary["side"], "right");  // the explicit side overrides the draw
  EXPECT_EQ(summary["subject_id"], "makehuman_seed5");
  EXPECT_TRUE(std::filesystem::exists(dir / "r.stl"));
  const auto truth = io::readTruth(dir / "r.json");
  ASSERT_TRUE(truth);
  EXPECT_EQ(truth->provenance.at("random_seed"), "5");

  const CliRun list = runExofit("subject --makehuman '" + assets.string() + "' --list-targets --json");
  ASSERT_EQ(list.exitCode, 0);
  const auto listed = nlohmann::json::parse(list.out);
  EXPECT_NE(std::ranges::find(listed["modifiers"], "measure-upperarm-length"),
            listed["modifiers"].end());
}

}  // namespace
}  // namespace exofit
