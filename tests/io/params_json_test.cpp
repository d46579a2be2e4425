// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/params_json.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "json_schema_check.h"

namespace exofit::io {
namespace {

using nlohmann::json;

// A consistent parameter set written by hand (Table 2 shaped, a left arm, every field set).
SubjectParameters sampleParams() {
  SubjectParameters p;
  p.subjectId = "unit_left";
  p.sourceScanSha256 = std::string(64, 'a');
  p.exofitVersion = "0.1.0";
  p.inputKind = "truth";
  p.inputFile = "samples/unit.truth.json";
  p.side = Side::Left;
  p.bodyFromSource = rotationAbout({1, 2, 3}, {0, 0, 1}, 0.3);
  p.baseFrame = {.originBodyMm = {-60, -110, 1350}, .side = Side::Left};
  p.jointsBody = {.scMm = {-60, 40, 1350},
                  .ghMm = {-230, -45, 1370},
                  .elbowMm = {-250, -30, 1080},
                  .wristMm = {-260, 170, 1070}};
  p.axesBody.a1 = {.pointMm = p.jointsBody.scMm, .direction = {0, 1, 0}};
  p.axesBody.a3 = {.pointMm = p.jointsBody.ghMm, .direction = {0, 0, -1}};
  p.backPlateBodyMm = p.baseFrame.originBodyMm;
  p.landmarks[LandmarkId::P1] = {.positionMm = p.jointsBody.scMm,
                                 .source = LandmarkSource::Detected,
                                 .confidence = 0.8,
                                 .measure = "bulge symmetry residual 1.4 mm"};
  p.chain = table2Dimensions();
  p.chain.tMm = 45.0;
  p.chain.h1Mm = 12.5;
  p.dimensions = dimensionsOfChain(p.chain);
  p.ringInnerRadiusMm = 50.0;
  p.jointRanges = table4JointRanges();
  p.restAnglesRad << radians(4), radians(30), radians(5), radians(-10), radians(88);
  p.noClavicleAngleRad = radians(4);
  p.device.ssm.rhombi = 3;
  p.device.ssm.alphaRad = radians(25);
  p.qualityFlags = {{"a1_not_coronal_normal", FlagSeverity::Warning, "A1 off by 4°"},
                    {"transverse_gh_offset", FlagSeverity::Info, "12 mm"}};
  return p;
}

json sampleDoc() { return json::parse(paramsToJson(sampleParams())); }

ErrorCode codeOf(const json& doc) {
  const auto r = paramsFromJson(doc.dump());
  EXPECT_FALSE(r) << "accepted: " << doc.dump().substr(0, 200);
  return r ? ErrorCode::ProcessingFailed : r.error().code;
}

std::string messageOf(const json& doc) {
  const auto r = paramsFromJson(doc.dump());
  return r ? std::string() : r.error().message;
}

json schema() {
  std::ifstream in(std::string(EXOFIT_SOURCE_DIR) + "/docs/params.schema.json");
  return json::parse(in);
}

TEST(ParamsJson, RoundTripKeepsEveryField) {
  const SubjectParameters p = sampleParams();
  const auto back = paramsFromJson(paramsToJson(p));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->subjectId, p.subjectId);
  EXPECT_EQ(back->sourceScanSha256, p.sourceScanSha256);
  EXPECT_EQ(back->inputFile, p.inputFile);
  EXPECT_EQ(back->side, Side::Left);
  EXPECT_TRUE(back->bodyFromSource.isApprox(p.bodyFromSource, 1e-15));
  EXPECT_EQ(back->baseFrame.originBodyMm, p.baseFrame.originBodyMm);
  EXPECT_EQ(back->jointsBody.wristMm, p.jointsBody.wristMm);
  EXPECT_EQ(back->axesBody.a3.direction, p.axesBody.a3.direction);
  EXPECT_EQ(back->landmarks.at(LandmarkId::P1).measure, "bulge symmetry residual 1.4 mm");
  EXPECT_EQ(back->landmarks.at(LandmarkId::P1).source, LandmarkSource::Detected);
  EXPECT_EQ(back->chain.h1Mm, 12.5);
  EXPECT_EQ(back->chain.b2Mm, p.chain.b2Mm);
  EXPECT_EQ(back->dimensions.d2Mm, p.dimensions.d2Mm);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(back->restAnglesRad[i], p.restAnglesRad[i], 1e-15);
    EXPECT_NEAR(back->jointRanges[static_cast<size_t>(i)].maxRad,
                p.jointRanges[static_cast<size_t>(i)].maxRad, 1e-15);
  }
  EXPECT_EQ(back->device.ssm.rhombi, 3);
  ASSERT_EQ(back->qualityFlags.size(), 2u);
  EXPECT_EQ(back->qualityFlags[1].severity, FlagSeverity::Info);
  // Writing what was read gives the same text: nothing is lost or reinterpreted.
  EXPECT_EQ(paramsToJson(*back), paramsToJson(p));
}

TEST(ParamsJson, WrittenFilesConformToThePublishedSchema) {
  const test::JsonSchemaCheck check(schema());
  const auto v = check.violations(sampleDoc());
  EXPECT_TRUE(v.empty()) << ::testing::PrintToString(v);
  // The schema itself refuses what the reader refuses.
  json doc = sampleDoc();
  doc["units"]["length"] = "m";
  EXPECT_FALSE(check.violations(doc).empty());
  doc = sampleDoc();
  doc.erase("chain_mm");
  EXPECT_FALSE(check.violations(doc).empty());
  doc = sampleDoc();
  doc["device"]["ssm"]["rhombi"] = 1.5;
  EXPECT_FALSE(check.violations(doc).empty());
}

TEST(ParamsJson, EachMissingTopLevelFieldIsNamed) {
  const json full = sampleDoc();
  for (const auto& [key, value] : full.items()) {
    json doc = sampleDoc();
    doc.erase(key);
    const auto r = paramsFromJson(doc.dump());
    ASSERT_FALSE(r) << key;
    const ErrorCode want = key == "schema" || key == "schema_version"
                               ? ErrorCode::SchemaMismatch
                               : ErrorCode::InvalidParameters;
    EXPECT_EQ(r.error().code, want) << key;
    EXPECT_NE(r.error().message.find(key), std::string::npos) << r.error().message;
  }
}

TEST(ParamsJson, NestedMissingFieldsAreNamedWithTheirPath) {
  const std::vector<std::vector<std::string>> paths = {{"chain_mm", "h2"},
                                                       {"dimensions_mm", "t"},
                                                       {"joint_ranges_deg", "elbow"},
                                                       {"rest_angles_deg", "sc"},
                                                       {"axes", "A4"},
                                                       {"joint_centres_mm", "GH"},
                                                       {"device", "ssm"},
                                                       {"frames", "body_from_source"},
                                                       {"units", "angle"},
                                                       {"input", "kind"}};
  for (const auto& path : paths) {
    json doc = sampleDoc();
    doc[path[0]].erase(path[1]);
    EXPECT_EQ(codeOf(doc), ErrorCode::InvalidParameters) << path[0] << "." << path[1];
    EXPECT_NE(messageOf(doc).find(path[0] + "." + path[1]), std::string::npos) << messageOf(doc);
  }
}

TEST(ParamsJson, WrongUnitsAreRefused) {
  json doc = sampleDoc();
  doc["units"]["length"] = "m";
  EXPECT_EQ(codeOf(doc), ErrorCode::InvalidParameters);
  EXPECT_NE(messageOf(doc).find("'mm'"), std::string::npos);
  doc = sampleDoc();
  doc["units"]["angle"] = "rad";
  EXPECT_EQ(codeOf(doc), ErrorCode::InvalidParameters);
  EXPECT_NE(messageOf(doc).find("'deg'"), std::string::npos);
}

TEST(ParamsJson, OutOfRangeAndInconsistentValuesAreRefused) {
  const auto expectRefused = [](const std::function<void(json&)>& corrupt,
                                const std::string& named) {
    json doc = sampleDoc();
    corrupt(doc);
    EXPECT_EQ(codeOf(doc), ErrorCode::InvalidParameters) << named;
    EXPECT_NE(messageOf(doc).find(named), std::string::npos) << messageOf(doc);
  };
  expectRefused([](json& d) { d["chain_mm"]["m"] = -200.0; }, "chain.m");
  expectRefused([](json& d) { d["chain_mm"]["c1"] = 1e6; }, "chain.c1");
  expectRefused([](json& d) { d["dimensions_mm"]["d3"] = 300.0; }, "d3 = b1 + b2");
  expectRefused([](json& d) { d["chain_mm"]["y1"] = 0.0; }, "d2 = h2 - c2 + y1");
  expectRefused([](json& d) { d["ring_inner_radius_mm"] = 10.0; }, "ring_inner_radius");
  expectRefused([](json& d) { d["joint_ranges_deg"]["flexion"]["min"] = 200.0; },
                "joint_ranges.flexion");
  expectRefused([](json& d) { d["rest_angles_deg"]["elbow"] = 270.0; }, "rest_angles.elbow");
  expectRefused([](json& d) { d["no_clavicle_angle_deg"] = 120.0; }, "no_clavicle_angle");
  expectRefused([](json& d) { d["source_scan_sha256"] = "xyz"; }, "source_scan_sha256");
  expectRefused([](json& d) { d["device"]["ssm"]["beta_deg"] = 40.0; }, "beta");
  expectRefused([](json& d) { d["device"]["ring"]["position_fraction"] = 1.5; },
                "position_fraction");
  expectRefused([](json& d) { d["landmarks_mm"]["P1"]["confidence"] = 2.0; }, "confidence");
  expectRefused([](json& d) { d["landmarks_mm"]["P99"] = d["landmarks_mm"]["P1"]; }, "P99");
  expectRefused([](json& d) { d["quality_flags"][0]["severity"] = "fatal"; }, "severity");
  expectRefused([](json& d) { d["frames"]["base_mirrors_x"] = false; }, "base_mirrors_x");
  expectRefused([](json& d) { d["side"] = "both"; }, "side");
  expectRefused([](json& d) { d["chain_mm"]["h3"] = 1.0; }, "chain_mm.h3");
  expectRefused([](json& d) { d["extra"] = 1.0; }, "params.extra");
  expectRefused([](json& d) { d["chain_mm"]["t"] = "45"; }, "chain_mm.t");
  expectRefused(
      [](json& d) {
        d["axes"]["A2"]["direction"] = json::array({0, 0, 0});
      },
      "A2.direction");
}

TEST(ParamsJson, SchemaHeaderMismatchAndBadJson) {
  json doc = sampleDoc();
  doc["schema"] = "exofit.truth";
  EXPECT_EQ(codeOf(doc), ErrorCode::SchemaMismatch);
  doc = sampleDoc();
  doc["schema_version"] = 2;
  EXPECT_EQ(codeOf(doc), ErrorCode::SchemaMismatch);
  EXPECT_EQ(paramsFromJson("{\"schema\": ").error().code, ErrorCode::MalformedFile);
  EXPECT_EQ(paramsFromJson("[1, 2]").error().code, ErrorCode::SchemaMismatch);
}

TEST(ParamsJson, FilesAreWrittenAtomicallyAndReadBack) {
  const auto dir = std::filesystem::temp_directory_path() / "exofit_params_json_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "params.json";
  ASSERT_TRUE(writeParams(path, sampleParams()));
  const auto back = readParams(path);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->subjectId, "unit_left");
  EXPECT_EQ(readParams(dir / "missing.json").error().code, ErrorCode::FileNotFound);
  std::ofstream(dir / "bad.json") << "{\"schema\": \"exofit.params\", \"schema_version\": 1}";
  const auto bad = readParams(dir / "bad.json");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("bad.json"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace exofit::io
