// SPDX-License-Identifier: GPL-3.0-or-later
// exofit design and exofit batch end to end on the committed samples (slow: every stage runs,
// the workspace sweeps and CGAL hulls included).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "exofit/io/landmarks_json.h"
#include "exofit/io/params_json.h"
#include "test_files.h"

namespace exofit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSamples = fs::path(EXOFIT_SOURCE_DIR) / "samples";

std::vector<fs::path> samples() {
  std::vector<fs::path> out;
  for (const char* name : {"subject_a.ply", "subject_b.ply", "subject_c.ply"})
    if (fs::exists(kSamples / name)) out.push_back(kSamples / name);
  return out;
}

json runDesign(const std::vector<std::string>& extra, test::CliResult* raw = nullptr) {
  std::vector<std::string> args{"design"};
  args.insert(args.end(), extra.begin(), extra.end());
  args.emplace_back("--json");
  const test::CliResult r = test::runCli(args);
  if (raw) *raw = r;
  EXPECT_NE(r.exitCode, -1) << "exofit design crashed: " << r.err;
  return json::parse(r.out, nullptr, false);
}

std::map<std::string, std::string> stageOutcomes(const json& doc) {
  std::map<std::string, std::string> out;
  for (const json& s : doc["stages"]) out[s["stage"]] = s["outcome"];
  return out;
}

TEST(DesignCli, EverySampleEndToEnd) {
  const auto scans = samples();
  ASSERT_EQ(scans.size(), 3u) << "samples/subject_{a,b,c}.ply are committed";
  for (const fs::path& scan : scans) {
    SCOPED_TRACE(scan.filename().string());
    test::TempDir dir("exofit_design_sample");
    test::CliResult r;
    const json doc = runDesign({scan.string(), "--out", (dir / "out").string()}, &r);
    ASSERT_EQ(r.exitCode, 0) << r.err << r.out;
    EXPECT_EQ(doc["status"], "ok");
    for (const char* file : {"landmarks.json", "params.json", "workspace/fit.json",
                             "workspace/fit.svg", "parts.json", "assembly.3mf", "report.html",
                             "log.txt"})
      EXPECT_TRUE(fs::is_regular_file(dir / "out" / file)) << file;
    EXPECT_GT(doc["figures"]["part_count"].get<int>(), 0);
    EXPECT_EQ(doc["figures"]["gate_failures"].get<int>(), 0);
    const double p0 = doc["figures"]["p0"], p1 = doc["figures"]["p1"];
    EXPECT_GT(p0, 0.0);
    EXPECT_LE(p0, 1.0 + 1e-9);
    EXPECT_GT(p1, 0.0);
    EXPECT_LE(p1, 1.0 + 1e-9);
    for (const auto& [stage, outcome] : stageOutcomes(doc)) EXPECT_EQ(outcome, "computed") << stage;
  }
}

TEST(DesignCli, SecondRunReusesEveryStageAndWritesTheSameBytes) {
  const auto scans = samples();
  ASSERT_FALSE(scans.empty());
  test::TempDir dir("exofit_design_cache");
  const std::string out = (dir / "out").string();
  test::CliResult first, second;
  const json a = runDesign({scans[0].string(), "--out", out}, &first);
  ASSERT_EQ(first.exitCode, 0) << first.err;
  std::map<std::string, std::string> bytes;
  for (const char* file : {"landmarks.json", "params.json", "workspace/fit.json", "parts.json",
                           "report.html"})
    bytes[file] = test::readBytes(dir / "out" / file);
  const json b = runDesign({scans[0].string(), "--out", out}, &second);
  ASSERT_EQ(second.exitCode, 0) << second.err;
  for (const auto& [stage, outcome] : stageOutcomes(b)) EXPECT_EQ(outcome, "reused") << stage;
  for (const auto& [file, content] : bytes)
    EXPECT_EQ(test::readBytes(dir / "out" / file), content) << file;
  EXPECT_LT(b["seconds"].get<double>(), a["seconds"].get<double>());
  // --no-cache recomputes and, the pipeline being deterministic, writes the same results.
  const json c = runDesign({scans[0].string(), "--out", out, "--no-cache"});
  for (const auto& [stage, outcome] : stageOutcomes(c)) EXPECT_EQ(outcome, "computed") << stage;
  for (const char* file : {"landmarks.json", "params.json", "workspace/fit.json"})
    EXPECT_EQ(test::readBytes(dir / "out" / file), bytes[file]) << file;
}

TEST(DesignCli, OverrideMovesOneLandmarkAndWhatDependsOnIt) {
  const auto scans = samples();
  ASSERT_FALSE(scans.empty());
  test::TempDir dir("exofit_design_override");
  const std::string out = (dir / "out").string();
  test::CliResult r;
  runDesign({scans[0].string(), "--out", out}, &r);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto before = io::readLandmarks(dir / "out" / "landmarks.json");
  const auto paramsBefore = io::readParams(dir / "out" / "params.json");
  ASSERT_TRUE(before && paramsBefore);
  // Move the wrist centre P8 15 mm further along the forearm, as a person would in the report.
  const Eigen::Vector3d p8 = before->result.landmarks.at(LandmarkId::P8).positionMm;
  const Eigen::Vector3d elbow = before->result.joints.elbowMm;
  const Eigen::Vector3d moved = p8 + 15.0 * (p8 - elbow).normalized();
  const json override = {{"schema", "exofit.landmark_overrides"},
                         {"schema_version", 1},
                         {"units", "mm"},
                         {"frame", "scan"},
                         {"scan_sha256", before->scanSha256},
                         {"landmarks_mm", {{"P8", {moved.x(), moved.y(), moved.z()}}}}};
  test::writeBytes(dir / "override.json", override.dump());
  const std::string landmarksBytes = test::readBytes(dir / "out" / "landmarks.json");
  const json doc = runDesign(
      {scans[0].string(), "--out", out, "--override", (dir / "override.json").string()}, &r);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto outcomes = stageOutcomes(doc);
  EXPECT_EQ(outcomes.at("landmarks"), "computed");
  EXPECT_EQ(outcomes.at("params"), "computed");
  const auto after = io::readLandmarks(dir / "out" / "landmarks.json");
  const auto paramsAfter = io::readParams(dir / "out" / "params.json");
  ASSERT_TRUE(after && paramsAfter);
  const Landmark& p8After = after->result.landmarks.at(LandmarkId::P8);
  EXPECT_LT((p8After.positionMm - moved).norm(), 1e-6);
  EXPECT_EQ(p8After.source, LandmarkSource::Override);
  // The landmarks the wrist does not feed are where they were.
  for (const LandmarkId id : {LandmarkId::P1, LandmarkId::P2, LandmarkId::P3, LandmarkId::P4,
                              LandmarkId::P4Prime, LandmarkId::P5, LandmarkId::P6})
    EXPECT_LT((after->result.landmarks.at(id).positionMm -
               before->result.landmarks.at(id).positionMm)
                  .norm(),
              1e-9)
        << landmarkName(id);
  // The forearm length follows the wrist; the shoulder and upper arm do not move.
  EXPECT_NEAR(paramsAfter->dimensions.d4Mm, paramsBefore->dimensions.d4Mm + 15.0, 1.0);
  EXPECT_NEAR(paramsAfter->dimensions.d1Mm, paramsBefore->dimensions.d1Mm, 1e-9);
  EXPECT_NEAR(paramsAfter->dimensions.d3Mm, paramsBefore->dimensions.d3Mm, 1e-9);
  EXPECT_NE(test::readBytes(dir / "out" / "landmarks.json"), landmarksBytes);
}

TEST(DesignCli, AFailingStageStopsWithItsCodeAndKeepsEarlierOutputs) {
  test::TempDir dir("exofit_design_failure");
  // A closed box is a valid mesh of body size, but not a body: the landmark stage refuses it.
  test::writeBytes(dir / "box.obj",
                   "v 0 0 0\nv 400 0 0\nv 400 300 0\nv 0 300 0\nv 0 0 1600\nv 400 0 1600\n"
                   "v 400 300 1600\nv 0 300 1600\nf 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\n"
                   "f 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  test::CliResult r;
  const json doc = runDesign({(dir / "box.obj").string(), "--out", (dir / "out").string()}, &r);
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_EQ(doc["status"], "error");
  const auto outcomes = stageOutcomes(doc);
  EXPECT_EQ(outcomes.at("landmarks"), "failed");
  EXPECT_EQ(outcomes.at("params"), "not_run");
  EXPECT_TRUE(fs::exists(dir / "out" / "log.txt"));
  EXPECT_TRUE(fs::exists(dir / "out" / "report.html")) << "the report explains the failure";
  EXPECT_FALSE(fs::exists(dir / "out" / "params.json"));
}

TEST(BatchCli, ContinuesPastABrokenScanAndResumes) {
  const auto scans = samples();
  ASSERT_GE(scans.size(), 2u);
  test::TempDir dir("exofit_batch");
  test::writeBytes(dir / "broken.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 10\n");
  test::writeBytes(dir / "cohort.csv",
                   "subject,scan,side\n"
                   "a," + scans[0].string() + ",auto\n"
                   "broken,broken.ply,auto\n"
                   "b," + scans[1].string() + ",auto\n");
  const std::string out = (dir / "out").string();
  test::CliResult r = test::runCli({"batch", (dir / "cohort.csv").string(), "--out", out,
                                    "--jobs", "2", "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["failed"], 1);
  std::map<std::string, std::string> status;
  for (const json& s : doc["subjects"]) status[s["subject"]] = s["status"];
  EXPECT_EQ(status["a"], "ok");
  EXPECT_EQ(status["b"], "ok");
  EXPECT_EQ(status["broken"], "failed");
  const auto csv = test::lines(test::readBytes(dir / "out" / "summary.csv"));
  ASSERT_EQ(csv.size(), 4u);
  EXPECT_EQ(csv[2].rfind("broken,failed,3,", 0), 0u) << csv[2];  // bad input: exit 3
  EXPECT_TRUE(fs::exists(dir / "out" / "index.html"));
  EXPECT_TRUE(fs::exists(dir / "out" / "a" / "report.html"));
  // Resuming skips the done subjects and tries the broken one again.
  r = test::runCli({"batch", (dir / "cohort.csv").string(), "--out", out, "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const json& s : json::parse(r.out)["subjects"])
    EXPECT_EQ(s["status"], s["subject"] == "broken" ? "failed" : "skipped") << s.dump();
}

}  // namespace
}  // namespace exofit
