// SPDX-License-Identifier: GPL-3.0-or-later
// The exofit fk, ssm and params commands, run as a user runs them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_runner.h"
#include "exofit/io/landmarks_json.h"
#include "exofit/io/params_json.h"
#include "exofit/io/truth_json.h"
#include "synthetic_subject.h"
#include "test_files.h"

namespace exofit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::CliResult;

json doc(const CliResult& r) { return json::parse(r.out); }

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

class CliKinematics : public ::testing::Test {
 protected:
  // `exofit` with the words of `args` (split at spaces; paths here have none).
  CliResult run(const std::string& args) const {
    std::vector<std::string> words;
    std::istringstream in(args);
    for (std::string w; in >> w;) words.push_back(w);
    return test::runCli(words);
  }

  fs::path truthFile(Side side = Side::Right) const {
    test::SyntheticArm arm;
    arm.side = side;
    const fs::path p = dir_ / (std::string(sideName(side)) + ".truth.json");
    EXPECT_TRUE(io::writeTruth(p, test::syntheticTruth(arm)));
    return p;
  }

  test::TempDir dir_{"exofit_cli_kinematics"};
};

std::string q(const fs::path& p) { return p.string(); }

TEST_F(CliKinematics, FkReproducesTheSpecVectorsForBothVariants) {
  struct Case {
    const char* angles;
    const char* variant;
    double x, y, z;
  };
  const Case cases[] = {
      {"0,0,0,0,90", "coronal", 172.55, 265.34, -253.08},
      {"15,15,15,15,105", "coronal", 196.4493, 297.6887, -106.9192},
      {"10,-20,45,-30,60", "coronal", 230.2797, 421.0713, -126.4930},
      {"0,0,0,0,90", "transverse", 172.55, 265.34, -253.08},
      {"15,15,15,15,105", "transverse", 75.8890, 329.0182, -154.1209},
      {"10,-20,45,-30,60", "transverse", 126.1550, 450.0275, -164.5590},
  };
  for (const Case& c : cases) {
    const CliResult r = run(std::string("fk --table2 --variant ") + c.variant + " --angles " +
                            c.angles + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const json p = doc(r)["point_mm"];
    EXPECT_NEAR(p[0].get<double>(), c.x, 5e-5) << c.variant << " " << c.angles;
    EXPECT_NEAR(p[1].get<double>(), c.y, 5e-5);
    EXPECT_NEAR(p[2].get<double>(), c.z, 5e-5);
    EXPECT_LT(doc(r)["chain_check_mm"].get<double>(), 1e-9);
  }
  const CliResult text = run("fk --table2 --angles 15,15,15,15,105");
  EXPECT_NE(text.out.find("196.4493, 297.6887, -106.9192"), std::string::npos) << text.out;
}

TEST_F(CliKinematics, FkNoClavicleFixesTheClavicleAndSaysSo) {
  const CliResult none = run("fk --table2 --variant none --angles 10,-20,45,-30,60 --json");
  const CliResult coronal = run("fk --table2 --variant coronal --angles 0,-20,45,-30,60 --json");
  ASSERT_EQ(none.exitCode, 0);
  EXPECT_EQ(doc(none)["point_mm"], doc(coronal)["point_mm"]);
  EXPECT_EQ(doc(none)["angles_deg"]["sc"], 0.0);
  EXPECT_NE(none.err.find("not used"), std::string::npos);
}

TEST_F(CliKinematics, FkRefusesBadAnglesWithUsageErrors) {
  for (const char* angles : {"1,2,3", "1,2,3,4,5,6", "1,x,3,4,5", "1,,3,4,5", "1,2,3,4,nan"}) {
    const CliResult r = run(std::string("fk --table2 --angles ") + angles + " --json");
    EXPECT_EQ(r.exitCode, 2) << angles;
    EXPECT_EQ(doc(r)["error"]["code"], "invalid_argument") << angles;
    EXPECT_NE(r.err.find("--angles"), std::string::npos) << r.err;
  }
  EXPECT_EQ(run("fk --angles 0,0,0,0,90").exitCode, 2);  // neither --params nor --table2
  EXPECT_EQ(run("fk --table2 --variant sagittal --angles 0,0,0,0,90").exitCode, 2);
  const CliResult outside = run("fk --table2 --angles 0,0,0,60,90 --json");
  EXPECT_EQ(outside.exitCode, 0);
  EXPECT_FALSE(doc(outside)["within_ranges"].get<bool>());
  EXPECT_EQ(doc(outside)["outside_ranges"][0], "humeral_rotation");
}

TEST_F(CliKinematics, ParamsThenFkPutsTheWristWhereTheScanHasIt) {
  for (Side side : {Side::Right, Side::Left}) {
    const fs::path truth = truthFile(side);
    const fs::path params = dir_ / "params.json";
    const std::string before = test::readBytes(truth);
    const CliResult p = run("params " + q(truth) + " --out " + q(params) + " --json");
    ASSERT_EQ(p.exitCode, 0) << p.err << p.out;
    EXPECT_EQ(doc(p)["status"], "ok");
    EXPECT_NEAR(doc(p)["dimensions_mm"]["d3"].get<double>(), 290.0, 1e-9);
    EXPECT_EQ(test::readBytes(truth), before);  // inputs are never modified
    const auto read = io::readParams(params);
    ASSERT_TRUE(read) << read.error().message;
    EXPECT_EQ(read->inputFile, truth.string());
    EXPECT_FALSE(read->exofitVersion.empty());
    // At the rest angles the chain reaches the scan's wrist.
    const json rest = doc(p)["rest_angles_deg"];
    std::string angles;
    for (const char* j : {"sc", "abduction", "flexion", "humeral_rotation", "elbow"}) {
      if (!angles.empty()) angles.push_back(',');
      angles.append(number(rest[j].get<double>()));
    }
    const CliResult fk = run("fk --params " + q(params) + " --angles=" + angles + " --json");
    ASSERT_EQ(fk.exitCode, 0) << fk.err;
    const SubjectTruth t = *io::readTruth(truth);
    const Eigen::Vector3d wrist = t.bodyFromMesh * t.joints.wristMm;
    const json body = doc(fk)["point_body_mm"];
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(body[i].get<double>(), wrist[i], 1e-6) << sideName(side);
  }
}

TEST_F(CliKinematics, ParamsReadsALandmarksFile) {
  test::SyntheticArm arm;
  arm.side = Side::Left;
  const SubjectTruth t = test::syntheticTruth(arm);
  io::LandmarksDocument lm;
  lm.result.frame = BodyFrame{t.bodyFromMesh, t.side, 0.9};
  lm.result.joints = t.joints;
  lm.result.axes = *t.axes;
  lm.result.parameterMeasures = ParameterMeasures{.backPlateMm = t.pointsMm.at("back_plate"),
                                                  .ringFraction = 0.5,
                                                  .upperArmHalfThicknessMm = arm.tMm,
                                                  .halfThicknessProfile = {}};
  lm.scanFile = "subject_scan.ply";
  lm.scanSha256 = std::string(64, 'a');
  const fs::path landmarks = dir_ / "subject.landmarks.json";
  ASSERT_TRUE(io::writeLandmarks(landmarks, lm));
  const fs::path params = dir_ / "from_landmarks.params.json";
  const CliResult p = run("params " + q(landmarks) + " --out " + q(params) + " --json");
  ASSERT_EQ(p.exitCode, 0) << p.err << p.out;
  EXPECT_NEAR(doc(p)["dimensions_mm"]["d2"].get<double>(), arm.d2Mm, 1e-6);
  EXPECT_NEAR(doc(p)["dimensions_mm"]["d3"].get<double>(), arm.d3Mm, 1e-6);
  EXPECT_NEAR(doc(p)["dimensions_mm"]["t"].get<double>(), arm.tMm, 1e-9);
  const auto read = io::readParams(params);
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(read->inputKind, "landmarks");
  EXPECT_EQ(read->sourceScanSha256, lm.scanSha256);
  EXPECT_EQ(read->side, Side::Left);
  // A landmarks file without the parameter measures is refused with the fix.
  lm.result.parameterMeasures.reset();
  ASSERT_TRUE(io::writeLandmarks(landmarks, lm));
  const CliResult old = run("params " + q(landmarks) + " --out " + q(params));
  EXPECT_EQ(old.exitCode, 3) << old.err;
  EXPECT_NE(old.err.find("re-run exofit landmarks"), std::string::npos) << old.err;
}

TEST_F(CliKinematics, ParamsIsDeterministicAndHonoursTheDeviceFile) {
  const fs::path truth = truthFile();
  ASSERT_EQ(run("params " + q(truth) + " --out " + q(dir_ / "a.json")).exitCode, 0);
  ASSERT_EQ(run("params " + q(truth) + " --out " + q(dir_ / "b.json")).exitCode, 0);
  json a = json::parse(test::readBytes(dir_ / "a.json")),
       b = json::parse(test::readBytes(dir_ / "b.json"));
  a["input"].erase("file");
  b["input"].erase("file");
  EXPECT_EQ(a, b);
  std::ofstream(dir_ / "DEVICE.json")
      << R"({"schema": "exofit.device", "schema_version": 1, "units": {"length": "mm", "angle": "deg"},
            "offsets_mm": {"h1": 60}, "ring": {"position_fraction": 0.6}})";
  const CliResult r = run("params " + q(truth) + " --device " + q(dir_ / "DEVICE.json") +
                          " --out " + q(dir_ / "c.json") + " --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(doc(r)["chain_mm"]["h1"], 60.0);
  EXPECT_NEAR(doc(r)["chain_mm"]["b1"].get<double>(), 0.6 * 290.0, 1e-9);
}

TEST_F(CliKinematics, ParamsErrorsNameTheCause) {
  const fs::path truth = truthFile();
  CliResult r = run("params " + q(truth) + " --out " + q(truth) + " --json");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("overwrite"), std::string::npos);
  r = run("params " + q(dir_ / "missing.json") + " --out " + q(dir_ / "p.json") + " --json");
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_EQ(doc(r)["error"]["code"], "file_not_found");
  std::ofstream(dir_ / "DEVICE.json") << R"({"schema": "exofit.device", "schema_version": 1,
      "units": {"length": "m", "angle": "deg"}})";
  r = run("params " + q(truth) + " --device " + q(dir_ / "DEVICE.json") + " --out " +
          q(dir_ / "p.json") + " --json");
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_EQ(doc(r)["error"]["code"], "invalid_parameters");
  EXPECT_NE(r.err.find("DEVICE.json"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "p.json"));  // nothing written on failure
  ASSERT_EQ(run("params " + q(truth) + " --out " + q(dir_ / "p.json")).exitCode, 0);
  r = run("params " + q(dir_ / "p.json") + " --out " + q(dir_ / "q.json") + " --json");
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_EQ(doc(r)["error"]["code"], "unsupported_format");
  r = run("params " + q(truth) + " --out " + q(dir_ / "no" / "such" / "dir" / "p.json") +
          " --json");
  EXPECT_EQ(r.exitCode, 4);
  EXPECT_EQ(doc(r)["error"]["code"], "output_write_failed");
  // A truth without the back plate point.
  json t = json::parse(test::readBytes(truth));
  t["points_mm"].erase("back_plate");
  std::ofstream(dir_ / "noplate.json") << t.dump();
  r = run("params " + q(dir_ / "noplate.json") + " --out " + q(dir_ / "p2.json") + " --json");
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_EQ(doc(r)["error"]["code"], "missing_data");
  EXPECT_NE(r.err.find("back_plate"), std::string::npos);
}

TEST_F(CliKinematics, FkRefusesACorruptParamsFile) {
  const fs::path truth = truthFile();
  ASSERT_EQ(run("params " + q(truth) + " --out " + q(dir_ / "p.json")).exitCode, 0);
  json p = json::parse(test::readBytes(dir_ / "p.json"));
  p["units"]["length"] = "m";
  std::ofstream(dir_ / "bad.json") << p.dump();
  const CliResult r = run("fk --params " + q(dir_ / "bad.json") + " --angles 0,0,0,0,90 --json");
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_EQ(doc(r)["error"]["code"], "invalid_parameters");
}

TEST_F(CliKinematics, SsmPrototype) {
  const CliResult r = run("ssm --alpha 35 --beta 8 --rhombi 2 --radius 60 --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json d = doc(r);
  EXPECT_NEAR(d["theta2_min_deg"].get<double>(), 32.0, 1e-9);
  EXPECT_NEAR(d["theta2_max_deg"].get<double>(), 136.75, 0.005);
  EXPECT_NEAR(d["external_rotation_deg"].get<double>(), 58.0, 1e-9);
  EXPECT_NEAR(d["internal_rotation_deg"].get<double>(), 46.75, 0.005);
  EXPECT_EQ(d["manipulability"]["samples"].size(), 11u);
  EXPECT_EQ(d["singularities"].size(), 3u);
  for (const auto& s : d["singularities"]) EXPECT_FALSE(s["within_limits"].get<bool>());
  EXPECT_EQ(d["links"].size(), 6u);
  const CliResult text = run("ssm --alpha 35 --beta 8 --rhombi 2");
  EXPECT_NE(text.out.find("136.750"), std::string::npos) << text.out;
}

TEST_F(CliKinematics, SsmRefusesImpossibleDesigns) {
  for (const char* args : {"--alpha 50 --beta 8 --rhombi 2", "--alpha 35 --beta 40 --rhombi 2",
                           "--alpha 0 --beta 0 --rhombi 1", "--alpha 35 --beta 8 --rhombi 0"}) {
    const CliResult r = run(std::string("ssm ") + args + " --json");
    EXPECT_EQ(r.exitCode, 3) << args;
    EXPECT_EQ(doc(r)["error"]["code"], "invalid_parameters") << args;
  }
  EXPECT_EQ(run("ssm --alpha 35 --beta 8").exitCode, 2);  // --rhombi missing
}

TEST_F(CliKinematics, HelpTeachesUnitsAndGivesAnExample) {
  for (const char* command : {"fk", "ssm", "params"}) {
    const CliResult r = run(std::string(command) + " --help");
    EXPECT_EQ(r.exitCode, 0) << command;
    EXPECT_NE(r.out.find("Example"), std::string::npos) << command;
    EXPECT_NE(r.out.find("degrees"), std::string::npos) << command;
  }
}

}  // namespace
}  // namespace exofit
