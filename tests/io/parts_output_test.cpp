// SPDX-License-Identifier: GPL-3.0-or-later
// parts.json and the multi-object assembly 3MF.
#include <gtest/gtest.h>
#include <zip.h>

#include <nlohmann/json.hpp>

#include "exofit/io/mesh_io.h"
#include "exofit/io/parts_json.h"
#include "exofit/io/threemf_assembly.h"
#include "test_files.h"
#include "test_meshes.h"

namespace exofit::io {
namespace {

namespace fs = std::filesystem;

std::string modelXml(const fs::path& path) {
  int err = 0;
  zip_t* archive = zip_open(path.c_str(), ZIP_RDONLY, &err);
  std::string xml;
  if (!archive) return xml;
  zip_stat_t st;
  if (zip_stat(archive, "3D/3dmodel.model", 0, &st) == 0) {
    zip_file_t* f = zip_fopen(archive, "3D/3dmodel.model", 0);
    if (f) {
      xml.resize(st.size);
      zip_fread(f, xml.data(), st.size);
      zip_fclose(f);
    }
  }
  zip_close(archive);
  return xml;
}

std::size_t count(const std::string& text, const std::string& word) {
  std::size_t n = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

TEST(Assembly3mf, HoldsEveryPartPlacedInMillimetres) {
  test::TempDir dir("exofit_assembly");
  const Mesh a = test::box(10, 20, 30);
  Mesh b = test::uvSphere(5, 8, 16);
  const Rigid3 shift = makeRigid(Eigen::Matrix3d::Identity(), Eigen::Vector3d(100, 0, 0));
  ASSERT_TRUE(writeAssembly3mf(dir / "assembly.3mf", {{"plate", &a, Rigid3::Identity()},
                                                      {"ball", &b, shift}}));
  const std::string xml = modelXml(dir / "assembly.3mf");
  EXPECT_NE(xml.find("unit=\"millimeter\""), std::string::npos);
  EXPECT_EQ(count(xml, "<object "), 2u);
  EXPECT_EQ(count(xml, "<item "), 2u);
  EXPECT_NE(xml.find("name=\"plate\""), std::string::npos);
  EXPECT_NE(xml.find("name=\"ball\""), std::string::npos);
  EXPECT_NE(xml.find("transform=\"1 0 0 0 1 0 0 0 1 100 0 0\""), std::string::npos) << xml.substr(0, 2000);
  // exofit's own reader sees the first object's triangles.
  MeshReadOptions read;
  read.requireBodySize = false;
  const Result<LoadedMesh> back = readMesh(dir / "assembly.3mf", read);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_GE(back->mesh.faceCount(), 12);
}

TEST(Assembly3mf, RefusesAnEmptyAssembly) {
  test::TempDir dir("exofit_assembly");
  EXPECT_EQ(writeAssembly3mf(dir / "a.3mf", {}).error().code, ErrorCode::InvalidArgument);
  const Mesh empty;
  EXPECT_EQ(writeAssembly3mf(dir / "a.3mf", {{"x", &empty}}).error().code,
            ErrorCode::InvalidArgument);
  EXPECT_FALSE(fs::exists(dir / "a.3mf"));
}

TEST(PartsJson, CarriesEveryPartFieldWithUnits) {
  PartsManifest m;
  m.subjectId = "s1";
  m.shoulder = "serial";
  m.clearanceMm = 2;
  m.thicknessMm = 3;
  PartRecord p;
  p.name = "back_plate";
  p.role = "back_plate";
  p.file = "parts/back_plate.stl";
  p.volumeCm3 = 42.5;
  p.massG = 42.9;
  p.gate.checks.push_back({GateCriterion::Closed, CheckOutcome::Passed, "no boundary edge", 0.0, 0.0});
  p.gate.minWallMm = 3.05;
  p.gate.boundsMm = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3));
  p.fit = FitStatistics{.targetGapMm = 2, .meanMm = 2.01, .p5Mm = 1.9, .p95Mm = 2.1,
                        .fractionWithinTolerance = 0.99, .passed = true};
  p.bores.push_back({"J1", "bearing_seat", "688", 15.9, 5, Axis{}});
  m.parts.push_back(p);
  const auto doc = nlohmann::json::parse(partsToJson(m));
  EXPECT_EQ(doc["schema"], "exofit.parts");
  EXPECT_EQ(doc["schema_version"], kPartsSchemaVersion);
  EXPECT_EQ(doc["units"]["length"], "mm");
  const auto& part = doc["parts"][0];
  EXPECT_EQ(part["file"], "parts/back_plate.stl");
  EXPECT_DOUBLE_EQ(part["volume_cm3"], 42.5);
  EXPECT_DOUBLE_EQ(part["mass_g"], 42.9);
  EXPECT_DOUBLE_EQ(part["min_wall_mm"], 3.05);
  EXPECT_EQ(part["bounding_box_mm"]["size"], nlohmann::json({1.0, 2.0, 3.0}));
  EXPECT_EQ(part["gate"]["checks"][0]["criterion"], "closed");
  EXPECT_DOUBLE_EQ(part["fit"]["p95_mm"], 2.1);
  EXPECT_EQ(part["bores"][0]["bearing"], "688");
  EXPECT_TRUE(doc["passed"].get<bool>());
  m.failures.push_back("back_plate: minimum_wall failed");
  EXPECT_FALSE(nlohmann::json::parse(partsToJson(m))["passed"].get<bool>());
}

}  // namespace
}  // namespace exofit::io
