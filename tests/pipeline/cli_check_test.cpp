// SPDX-License-Identifier: GPL-3.0-or-later
// exofit check on deliberately broken STLs: each defect fails with its own named cause.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "exofit/core/error.h"
#include "exofit/io/mesh_io.h"
#include "test_files.h"

namespace exofit {
namespace {

using test::runCli;

std::string fixture(const char* name) { return test::fixture(std::string("cadgen/") + name).string(); }

struct Broken {
  const char* file;
  const char* extra;   // an option, or ""
  const char* cause;   // the first failing criterion
};

class CheckNamesTheCause : public ::testing::TestWithParam<Broken> {};

TEST_P(CheckNamesTheCause, ExitsFourWithTheCriterion) {
  const Broken b = GetParam();
  std::vector<std::string> args{"check", fixture(b.file), "--json"};
  if (*b.extra) {
    args.push_back(b.extra);
    args.push_back("2");
  }
  const auto r = runCli(args);
  EXPECT_EQ(r.exitCode, kExitProcessing) << r.out << r.err;
  const auto doc = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_FALSE(doc.is_discarded()) << r.out;
  EXPECT_EQ(doc["status"], "failed");
  EXPECT_EQ(doc["cause"], b.cause) << r.out;
  EXPECT_FALSE(doc["passed"].get<bool>());
  // The text form names the cause too.
  args.erase(args.begin() + 2);
  const auto text = runCli(args);
  EXPECT_EQ(text.exitCode, kExitProcessing);
  EXPECT_NE(text.out.find(std::string("FAILED: ") + b.cause), std::string::npos) << text.out;
}

INSTANTIATE_TEST_SUITE_P(
    Defects, CheckNamesTheCause,
    ::testing::Values(Broken{"box_missing_face.stl", "", "closed"},
                      Broken{"box_flipped_face.stl", "", "consistent_orientation"},
                      Broken{"box_vertex_pushed_through.stl", "", "no_self_intersections"},
                      Broken{"two_separate_boxes.stl", "", "single_component"},
                      Broken{"box_inward_faces.stl", "", "positive_volume"},
                      Broken{"plate_0p3mm_thin_wall.stl", "--min-wall", "minimum_wall"},
                      Broken{"plate_0p3mm_thin_wall.stl", "", "printer_resolution"}));

TEST(Check, GoodBoxPassesEveryCriterion) {
  const auto r = runCli({"check", fixture("box_20mm.stl"), "--min-wall", "3", "--json"});
  EXPECT_EQ(r.exitCode, kExitOk) << r.out << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["status"], "ok");
  EXPECT_EQ(doc["checks"].size(), 8u);
  for (const auto& c : doc["checks"]) EXPECT_EQ(c["outcome"], "passed") << c.dump();
  EXPECT_NEAR(doc["min_wall_mm"].get<double>(), 20.0, 1e-6);
  EXPECT_NEAR(doc["volume_mm3"].get<double>(), 8000.0, 1e-6);
}

// --wall-map colours the part by its walls against --min-wall: the 0.3 mm plate is red
// everywhere against 2 mm; the 20 mm box is green against 3 mm. The input is not touched.
TEST(Check, WallMapColoursThinWallsRed) {
  test::TempDir dir;
  const std::string plate = fixture("plate_0p3mm_thin_wall.stl");
  const auto thin = runCli({"check", plate, "--min-wall", "2", "--wall-map",
                            (dir / "plate.ply").string(), "--json"});
  EXPECT_EQ(thin.exitCode, kExitProcessing) << thin.out << thin.err;
  EXPECT_EQ(nlohmann::json::parse(thin.out)["wall_map"], (dir / "plate.ply").string());
  const auto box = runCli({"check", fixture("box_20mm.stl"), "--min-wall", "3", "--wall-map",
                           (dir / "box.ply").string()});
  EXPECT_EQ(box.exitCode, kExitOk) << box.out << box.err;
  for (const auto& [name, red] : {std::pair{"plate.ply", true}, std::pair{"box.ply", false}}) {
    const Result<io::LoadedMesh> map = io::readMesh(
        dir / name, {.units = LengthUnit::Millimetre, .requireBodySize = false});
    ASSERT_TRUE(map) << map.error().message;
    ASSERT_EQ(map->mesh.colors.rows(), map->mesh.vertexCount());
    for (Eigen::Index v = 0; v < map->mesh.colors.rows(); ++v) {
      EXPECT_EQ(map->mesh.colors(v, 0), red ? 230 : 0) << name << " vertex " << v;
      EXPECT_EQ(map->mesh.colors(v, 1), red ? 0 : 200) << name << " vertex " << v;
    }
  }
  // A map must not overwrite the part it maps, nor be anything but PLY.
  EXPECT_NE(runCli({"check", plate, "--wall-map", plate}).exitCode, kExitOk);
  EXPECT_EQ(runCli({"check", plate, "--wall-map", (dir / "map.stl").string()}).exitCode,
            kExitUsage);
}

TEST(Check, UnreadableInputExitsThree) {
  EXPECT_EQ(runCli({"check", "/no/such/part.stl"}).exitCode, kExitBadInput);
  EXPECT_EQ(runCli({"check", fixture("box_20mm.stl"), "--min-wall", "-1"}).exitCode, kExitUsage);
}

TEST(Cadgen, NeedsParamsOrTruthButNotBoth) {
  const std::string scan = fixture("box_20mm.stl");
  EXPECT_EQ(runCli({"cadgen", "--scan", scan, "--out", "/tmp/never"}).exitCode, kExitUsage);
  EXPECT_EQ(runCli({"cadgen", "--scan", scan, "--params", "a.json", "--truth", "b.json", "--out",
                    "/tmp/never"})
                .exitCode,
            kExitUsage);
  EXPECT_EQ(runCli({"cadgen", "--scan", scan, "--params", "/no/such/params.json", "--out",
                    "/tmp/never"})
                .exitCode,
            kExitBadInput);
}

TEST(Cadgen, OnlyAnUnknownPartIsAUsageErrorThatListsTheParts) {
  const auto r = runCli({"cadgen", "--scan", fixture("box_20mm.stl"), "--truth", "t.json",
                         "--out", "/tmp/never", "--only", "upper_arm_link,elbow_pad"});
  EXPECT_EQ(r.exitCode, kExitUsage) << r.out << r.err;
  EXPECT_NE(r.err.find("elbow_pad"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("wrist_bracelet"), std::string::npos) << r.err;
}

TEST(SsmOut, DesignTheFormulasForbidIsRefusedBeforeAnyPart) {
  const test::TempDir dir;
  const auto r = runCli({"ssm", "--alpha", "50", "--beta", "8", "--rhombi", "2", "--out",
                         (dir / "ssm").string(), "--json"});
  EXPECT_EQ(r.exitCode, kExitBadInput) << r.out << r.err;  // 2αn = 200° ≥ 180°
  EXPECT_FALSE(std::filesystem::exists(dir / "ssm" / "parts.json"));
}

}  // namespace
}  // namespace exofit
