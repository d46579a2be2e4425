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

// Coarser than the defaults so that the suite runs in minutes: the stages, files and cache are
// the same at any resolution. The parts stage (minutes per run) runs in EverySampleEndToEnd
// on one sample; the other tests stop before it (--skip-parts).
const std::vector<std::string> kFast{"--poses", "20000", "--voxel", "2"};
const std::string kSkipParts = "--skip-parts";

json runDesign(const std::vector<std::string>& extra, test::CliResult* raw = nullptr) {
  std::vector<std::string> args{"design"};
  args.insert(args.end(), extra.begin(), extra.end());
  args.insert(args.end(), kFast.begin(), kFast.end());
  args.emplace_back("--json");
  const test::CliResult r = test::runCli(args);
  if (raw) *raw = r;
  EXPECT_NE(r.exitCode, -1) << "exofit design crashed: " << r.err;
  return json::parse(r.out, nullptr, false);
}

// A design that ran every stage: exit 0, or exit 4 because parts failed the print gate (the
// parts are then not written as printable files, and parts.json and the report say why; these
// runs use a 2 mm voxel, too coarse for 3 mm walls, so parts may fail).
bool designedThrough(const json& doc, int exitCode) {
  if (exitCode == 0) return doc.value("status", "") == "ok";
  return exitCode == 4 && doc.contains("error") && doc["error"]["code"] == "part_failed_gate";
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
    const bool parts = scan == scans.front();
    test::TempDir dir("exofit_design_sample");
    test::CliResult r;
    std::vector<std::string> args{scan.string(), "--out", (dir / "out").string()};
    if (!parts) args.push_back(kSkipParts);
    const json doc = runDesign(args, &r);
    ASSERT_TRUE(designedThrough(doc, r.exitCode)) << r.err << r.out;
    for (const char* file : {"landmarks.json", "params.json", "workspace/fit.json",
                             "workspace/fit.svg", "report.html", "log.txt"})
      EXPECT_TRUE(fs::is_regular_file(dir / "out" / file)) << file;
    const double p0 = doc["figures"]["p0"], p1 = doc["figures"]["p1"];
    EXPECT_GT(p0, 0.0);
    EXPECT_LE(p0, 1.0 + 1e-9);
    EXPECT_GT(p1, 0.0);
    EXPECT_LE(p1, 1.0 + 1e-9);
    if (!parts) {
      EXPECT_EQ(r.exitCode, 0);
      EXPECT_EQ(stageOutcomes(doc).at("parts"), "not_run");
      continue;
    }
    EXPECT_TRUE(fs::is_regular_file(dir / "out" / "parts.json"));
    EXPECT_GT(doc["figures"]["part_count"].get<int>(), 0);
    // Exit 0 exactly when every part passed the gate and the skin fit (and then the assembly
    // is written).
    EXPECT_EQ(r.exitCode == 0, doc["figures"]["gate_failures"].get<int>() == 0 &&
                                   doc["figures"]["fit_failures"].get<int>() == 0);
    if (r.exitCode == 0) {
      EXPECT_TRUE(fs::is_regular_file(dir / "out" / "assembly.3mf"));
    }
    for (const auto& [stage, outcome] : stageOutcomes(doc))
      EXPECT_EQ(outcome, stage == "parts" && r.exitCode == 4 ? "failed" : "computed") << stage;
  }
}

// The acceptance of issue 7 (and 8): every part of every committed sample through the print
// gate and the fit check, at the default 1 mm voxel (the other tests' 2 mm is too coarse for
// 3 mm walls), all nine written, and `exofit design` ends with exit 0 (docs/cadgen.md).
TEST(DesignCli, EverySamplesWholePartSetPassesThePrintGate) {
  const auto scans = samples();
  ASSERT_EQ(scans.size(), 3u) << "samples/subject_{a,b,c}.ply are committed";
  for (const fs::path& scan : scans) {
    SCOPED_TRACE(scan.filename().string());
    test::TempDir dir("exofit_design_gate");
    const test::CliResult r = test::runCli(
        {"design", scan.string(), "--out", (dir / "out").string(), "--poses", "20000", "--json"});
    ASSERT_NE(r.exitCode, -1) << "exofit design crashed: " << r.err;
    const json doc = json::parse(r.out, nullptr, false);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(doc["figures"]["gate_failures"].get<int>(), 0);
    EXPECT_EQ(doc["figures"]["fit_failures"].get<int>(), 0);
    const json parts = json::parse(test::readBytes(dir / "out" / "parts.json"));
    int written = 0;
    for (const json& p : parts["parts"]) {
      EXPECT_TRUE(p["gate"]["passed"].get<bool>()) << p["name"];
      if (p["fit"].is_object()) {
        EXPECT_TRUE(p["fit"]["passed"].get<bool>()) << p["name"];
      }
      for (const json& note : p["notes"])
        EXPECT_FALSE(note.get<std::string>().starts_with("FIT:")) << p["name"] << ": " << note;
      if (p["file"].is_string()) written += fs::exists(dir / "out" / p["file"].get<std::string>());
    }
    EXPECT_EQ(written, 9);
    EXPECT_TRUE(fs::is_regular_file(dir / "out" / "assembly.3mf"));
  }
}

TEST(DesignCli, SecondRunReusesEveryStageAndWritesTheSameBytes) {
  const auto scans = samples();
  ASSERT_FALSE(scans.empty());
  test::TempDir dir("exofit_design_cache");
  const std::string out = (dir / "out").string();
  test::CliResult first, second;
  const json a = runDesign({scans[0].string(), "--out", out, kSkipParts}, &first);
  ASSERT_TRUE(designedThrough(a, first.exitCode)) << first.err;
  ASSERT_EQ(first.exitCode, 0);
  std::map<std::string, std::string> bytes;
  for (const char* file :
       {"landmarks.json", "params.json", "workspace/fit.json", "parts.json", "report.html"})
    bytes[file] = test::readBytes(dir / "out" / file);
  const json b = runDesign({scans[0].string(), "--out", out, kSkipParts}, &second);
  ASSERT_EQ(second.exitCode, 0) << second.err;
  for (const auto& [stage, outcome] : stageOutcomes(b))
    EXPECT_EQ(outcome, stage == "parts" ? "not_run" : "reused") << stage;
  for (const auto& [file, content] : bytes)
    EXPECT_EQ(test::readBytes(dir / "out" / file), content) << file;
  EXPECT_LT(b["seconds"].get<double>(), a["seconds"].get<double>());
  // --no-cache recomputes, byte for byte: landmarks and parameters, and the workspaces too (each
  // triangulated by sequential insertion, every sum added in a fixed order).
  const json c = runDesign({scans[0].string(), "--out", out, "--no-cache", kSkipParts});
  for (const auto& [stage, outcome] : stageOutcomes(c))
    EXPECT_EQ(outcome, stage == "parts" ? "not_run" : "computed") << stage;
  for (const char* file : {"landmarks.json", "params.json", "workspace/fit.json"})
    EXPECT_EQ(test::readBytes(dir / "out" / file), bytes[file]) << file;
  EXPECT_NEAR(c["figures"]["p0"].get<double>(), a["figures"]["p0"].get<double>(), 1e-9);
  EXPECT_NEAR(c["figures"]["p1"].get<double>(), a["figures"]["p1"].get<double>(), 1e-9);
  EXPECT_NEAR(c["figures"]["device_volume_m3"].get<double>(),
              a["figures"]["device_volume_m3"].get<double>(), 1e-9);
}

TEST(DesignCli, OverrideMovesOneLandmarkAndWhatDependsOnIt) {
  const auto scans = samples();
  ASSERT_FALSE(scans.empty());
  test::TempDir dir("exofit_design_override");
  const std::string out = (dir / "out").string();
  test::CliResult r;
  const json first = runDesign({scans[0].string(), "--out", out, kSkipParts}, &r);
  ASSERT_TRUE(designedThrough(first, r.exitCode)) << r.err;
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
      {scans[0].string(), "--out", out, "--override", (dir / "override.json").string(), kSkipParts},
      &r);
  ASSERT_TRUE(designedThrough(doc, r.exitCode)) << r.err;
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
    EXPECT_LT(
        (after->result.landmarks.at(id).positionMm - before->result.landmarks.at(id).positionMm)
            .norm(),
        1e-9)
        << landmarkName(id);
  // The forearm length follows the wrist; the shoulder and upper arm do not move.
  EXPECT_NEAR(paramsAfter->dimensions.d4Mm, paramsBefore->dimensions.d4Mm + 15.0, 1.0);
  EXPECT_NEAR(paramsAfter->dimensions.d1Mm, paramsBefore->dimensions.d1Mm, 1e-9);
  EXPECT_NEAR(paramsAfter->dimensions.d3Mm, paramsBefore->dimensions.d3Mm, 1e-9);
  EXPECT_NE(test::readBytes(dir / "out" / "landmarks.json"), landmarksBytes);
}

// The closed skin depends on the scan only: a re-run after an override reads it back from
// .cache/skin-auto.bin (and the skin distances at lattice nodes from skin-auto.nodes.bin), takes
// the parts the override does not reach from .cache/parts-auto/, and the parts are the bytes a
// run that closes the scan afresh and builds every part (--no-cache, another folder) writes.
TEST(DesignCli, AnOverrideRerunReadsTheClosedSkinBackAndBuildsTheSameParts) {
  const auto scans = samples();
  ASSERT_FALSE(scans.empty());
  test::TempDir dir("exofit_design_skin_cache");
  const std::string out = (dir / "out").string(), fresh = (dir / "fresh").string();
  test::CliResult r;
  const json first = runDesign({scans[0].string(), "--out", out}, &r);
  ASSERT_TRUE(designedThrough(first, r.exitCode)) << r.err;
  ASSERT_TRUE(fs::is_regular_file(dir / "out" / ".cache" / "skin-auto.bin"));
  const auto skinWritten = fs::last_write_time(dir / "out" / ".cache" / "skin-auto.bin");
  const auto before = io::readLandmarks(dir / "out" / "landmarks.json");
  ASSERT_TRUE(before);
  const Eigen::Vector3d p8 = before->result.landmarks.at(LandmarkId::P8).positionMm;
  const Eigen::Vector3d moved = p8 + 10.0 * (p8 - before->result.joints.elbowMm).normalized();
  const json override = {{"schema", "exofit.landmark_overrides"},
                         {"schema_version", 1},
                         {"units", "mm"},
                         {"frame", "scan"},
                         {"landmarks_mm", {{"P8", {moved.x(), moved.y(), moved.z()}}}}};
  test::writeBytes(dir / "override.json", override.dump());
  const std::vector<std::string> withOverride{"--override", (dir / "override.json").string()};

  std::vector<std::string> args{scans[0].string(), "--out", out};
  args.insert(args.end(), withOverride.begin(), withOverride.end());
  const json rerun = runDesign(args, &r);
  ASSERT_TRUE(designedThrough(rerun, r.exitCode)) << r.err;
  std::string partsNote, landmarksNote;
  for (const json& stage : rerun["stages"]) {
    if (stage["stage"] == "parts") partsNote = stage.value("note", "");
    if (stage["stage"] == "landmarks") landmarksNote = stage.value("note", "");
  }
  // The body frame does not depend on the overrides: read back, not searched again.
  EXPECT_NE(landmarksNote.find("body frame read from .cache"), std::string::npos) << landmarksNote;
  if (r.exitCode == 0) {
    EXPECT_NE(partsNote.find("read from .cache"), std::string::npos) << partsNote;
    // The skin distances the first run's parts needed were read back, not asked again.
    EXPECT_EQ(partsNote.find("at 0 lattice nodes read"), std::string::npos) << partsNote;
    // The parts P8 does not reach were taken whole from the cache; those it reaches were built
    // (and below, every part is the part a run without the cache builds).
    const std::size_t built = partsNote.find(" built (");
    ASSERT_NE(partsNote.find("taken from .cache"), std::string::npos) << partsNote;
    ASSERT_NE(built, std::string::npos) << partsNote;
    const std::string builtNames = partsNote.substr(built, partsNote.find(')', built) - built);
    EXPECT_NE(builtNames.find("wrist_bracelet"), std::string::npos) << partsNote;
    EXPECT_NE(builtNames.find("forearm_link"), std::string::npos) << partsNote;
    EXPECT_EQ(builtNames.find("back_plate"), std::string::npos) << partsNote;
  }
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / ".cache" / "skin-auto.nodes.bin"));
  // Read, not rewritten (a write replaces the file).
  EXPECT_EQ(fs::last_write_time(dir / "out" / ".cache" / "skin-auto.bin"), skinWritten);

  args = {scans[0].string(), "--out", fresh, "--no-cache"};
  args.insert(args.end(), withOverride.begin(), withOverride.end());
  const json reference = runDesign(args, &r);
  ASSERT_TRUE(designedThrough(reference, r.exitCode)) << r.err;
  EXPECT_EQ(test::readBytes(dir / "out" / "params.json"),
            test::readBytes(dir / "fresh" / "params.json"));
  EXPECT_EQ(test::readBytes(dir / "out" / "parts.json"),
            test::readBytes(dir / "fresh" / "parts.json"));
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(dir / "fresh" / "parts")) {
    const fs::path mine = dir / "out" / "parts" / entry.path().filename();
    ASSERT_TRUE(fs::is_regular_file(mine)) << mine;
    EXPECT_EQ(test::readBytes(mine), test::readBytes(entry.path())) << mine.filename();
    ++compared;
  }
  EXPECT_GT(compared, 0);
}

// --skin fill-first: the filled scan with its crossing faces repaired is tried first (the
// samples' filled scans all cross themselves, so Auto wraps them), and parts.json says so
// whichever set was kept.
TEST(DesignCli, FillFirstTriesTheRepairedScanBeforeTheWrap) {
  const auto scans = samples();
  ASSERT_FALSE(scans.empty());
  test::TempDir dir("exofit_design_fill_first");
  test::CliResult r;
  const json doc =
      runDesign({scans[0].string(), "--out", (dir / "out").string(), "--skin", "fill-first"}, &r);
  ASSERT_TRUE(designedThrough(doc, r.exitCode)) << r.err;
  const json parts = json::parse(test::readBytes(dir / "out" / "parts.json"));
  const std::string method = parts["skin"]["method"];
  EXPECT_NE(method.find("holes filled, "), std::string::npos) << method;
  EXPECT_NE(method.find("crossing face pairs repaired"), std::string::npos) << method;
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / ".cache" / "skin-fill-first.bin"));
  // The wrap is made only when a part failed on the filled scan.
  EXPECT_EQ(fs::exists(dir / "out" / ".cache" / "skin-wrap.bin"),
            method.find("on the filled scan") != std::string::npos)
      << method;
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
                   "a," +
                       scans[0].string() +
                       ",auto\n"
                       "broken,broken.ply,auto\n"
                       "b," +
                       scans[1].string() + ",auto\n");
  const std::string out = (dir / "out").string();
  const std::vector<std::string> fast{"--poses", "20000", "--skip-parts", "--json"};
  std::vector<std::string> args{"batch", (dir / "cohort.csv").string(), "--out", out, "--jobs",
                                "2"};
  args.insert(args.end(), fast.begin(), fast.end());
  test::CliResult r = test::runCli(args);
  ASSERT_NE(r.exitCode, -1) << r.err;
  const json doc = json::parse(r.out);
  std::map<std::string, json> subject;
  for (const json& s : doc["subjects"]) subject[s["subject"]] = s;
  ASSERT_EQ(subject.size(), 3u);
  // The broken scan is refused as bad input; the others are designed.
  EXPECT_EQ(subject["broken"]["status"], "failed");
  EXPECT_EQ(subject["broken"]["exit_code"], 3);
  for (const char* id : {"a", "b"}) {
    const json& s = subject[id];
    EXPECT_EQ(s["status"], "ok") << s.dump();
    EXPECT_TRUE(fs::exists(dir / "out" / id / "report.html")) << id;
  }
  const auto csv = test::lines(test::readBytes(dir / "out" / "summary.csv"));
  ASSERT_EQ(csv.size(), 4u);
  EXPECT_NE(csv[0].find(",part_count,gate_failures,fit_failures,"), std::string::npos) << csv[0];
  EXPECT_EQ(csv[2].rfind("broken,failed,3,", 0), 0u) << csv[2];
  EXPECT_TRUE(fs::exists(dir / "out" / "index.html"));
  // Resuming skips the subjects that are done and runs the others again.
  r = test::runCli(args);
  ASSERT_NE(r.exitCode, -1) << r.err;
  for (const json& s : json::parse(r.out)["subjects"]) {
    const bool wasOk = subject[s["subject"].get<std::string>()]["status"] == "ok";
    EXPECT_EQ(s["status"] == "skipped", wasOk) << s.dump();
  }
}

}  // namespace
}  // namespace exofit
