// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/device_json.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace exofit::io {
namespace {

using nlohmann::json;

json header() {
  return {{"schema", "exofit.device"},
          {"schema_version", 1},
          {"units", {{"length", "mm"}, {"angle", "deg"}}}};
}

TEST(DeviceJson, HeaderAloneGivesTheDocumentedDefaults) {
  const auto c = deviceConfigFromJson(header().dump());
  ASSERT_TRUE(c) << c.error().message;
  const DeviceConfig d;
  EXPECT_EQ(c->offsets.y1Mm, -14.0);  // [PM18] Table 2
  EXPECT_EQ(c->offsets.c2Mm, 21.89);
  EXPECT_EQ(c->ringPositionFraction, 0.5);
  EXPECT_EQ(c->ssm.rhombi, 2);  // [C19] prototype
  EXPECT_NEAR(degrees(c->ssm.alphaRad), 35.0, 1e-12);
  EXPECT_NEAR(degrees(c->jointRanges[2].maxRad), 180.0, 1e-12);  // [PM18] Table 4
  EXPECT_EQ(c->noClavicleLock, ClavicleLock::AtRestAngle);
}

TEST(DeviceJson, PartialFilesOverrideOnlyWhatTheyName) {
  json doc = header();
  doc["offsets_mm"] = {{"h1", 55.0}};
  doc["joint_ranges_deg"] = {{"elbow", {{"min", 5.0}, {"max", 140.0}}}};
  doc["ssm"] = {{"rhombi", 3}, {"alpha_deg", 25.0}};
  doc["no_clavicle_lock"] = "zero";
  doc["description"] = "prototype 2";
  const auto c = deviceConfigFromJson(doc.dump());
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->offsets.h1Mm, 55.0);
  EXPECT_EQ(c->offsets.y1Mm, -14.0);
  EXPECT_NEAR(degrees(c->jointRanges[4].minRad), 5.0, 1e-12);
  EXPECT_NEAR(degrees(c->jointRanges[0].maxRad), 15.0, 1e-12);
  EXPECT_EQ(c->ssm.rhombi, 3);
  EXPECT_NEAR(degrees(c->ssm.betaRad), 8.0, 1e-12);
  EXPECT_EQ(c->noClavicleLock, ClavicleLock::AtZero);
}

TEST(DeviceJson, RoundTrip) {
  DeviceConfig c;
  c.offsets.e1Mm = 7.5;
  c.ringClearanceMm = 3.0;
  c.ssm.sphereRadiusMm = 72.0;
  const auto back = deviceConfigFromJson(deviceConfigToJson(c));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(deviceConfigToJson(*back), deviceConfigToJson(c));
}

TEST(DeviceJson, BadFieldsAreNamed) {
  const auto refused = [](const json& doc, ErrorCode code, const std::string& named) {
    const auto r = deviceConfigFromJson(doc.dump());
    ASSERT_FALSE(r) << named;
    EXPECT_EQ(r.error().code, code) << named;
    EXPECT_NE(r.error().message.find(named), std::string::npos) << r.error().message;
  };
  json doc = header();
  doc.erase("units");
  refused(doc, ErrorCode::InvalidParameters, "units");
  doc = header();
  doc["units"]["length"] = "cm";
  refused(doc, ErrorCode::InvalidParameters, "'mm'");
  doc = header();
  doc["offsets_mm"] = {{"y_1", 3.0}};
  refused(doc, ErrorCode::InvalidParameters, "offsets_mm.y_1");
  doc = header();
  doc["ring"] = {{"position_fraction", 0.0}};
  refused(doc, ErrorCode::InvalidParameters, "position_fraction");
  doc = header();
  doc["joint_ranges_deg"] = {{"elbow", {{"min", 10.0}}}};
  refused(doc, ErrorCode::InvalidParameters, "joint_ranges_deg.elbow.max");
  doc = header();
  doc["ssm"] = {{"alpha_deg", 50.0}};  // 2·50·2 ≥ 180
  refused(doc, ErrorCode::InvalidParameters, "eq. 23");
  doc = header();
  doc["ssm"] = {{"rhombi", 2.5}};
  refused(doc, ErrorCode::InvalidParameters, "rhombi");
  doc = header();
  doc["no_clavicle_lock"] = "locked";
  refused(doc, ErrorCode::InvalidParameters, "no_clavicle_lock");
  doc = header();
  doc["offsets_mm"] = {{"c2", "21.89"}};
  refused(doc, ErrorCode::InvalidParameters, "offsets_mm.c2");
  doc = header();
  doc["schema"] = "exofit.params";
  refused(doc, ErrorCode::SchemaMismatch, "device.schema");
  doc = header();
  doc["colour"] = "red";
  refused(doc, ErrorCode::InvalidParameters, "device.colour");
  EXPECT_EQ(deviceConfigFromJson("nope").error().code, ErrorCode::MalformedFile);
}

TEST(DeviceJson, MissingFileIsNamed) {
  EXPECT_EQ(readDeviceConfig("/nonexistent/DEVICE.json").error().code, ErrorCode::FileNotFound);
}

}  // namespace
}  // namespace exofit::io
