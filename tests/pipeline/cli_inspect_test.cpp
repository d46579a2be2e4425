// SPDX-License-Identifier: GPL-3.0-or-later
// The exofit CLI as a user meets it: exit codes, one-line errors on stderr, --json on stdout.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "exofit/core/error.h"
#include "exofit/io/file_hash.h"
#include "exofit/io/mesh_io.h"
#include "test_files.h"
#include "test_meshes.h"

namespace exofit {
namespace {

namespace fs = std::filesystem;
using test::parseJson;
using test::runCli;

TEST(Cli, HelpAndVersionExitZero) {
  const auto help = runCli({"--help"});
  EXPECT_EQ(help.exitCode, kExitOk);
  EXPECT_NE(help.out.find("inspect"), std::string::npos);
  EXPECT_NE(help.out.find("Exit codes"), std::string::npos);
  const auto version = runCli({"--version"});
  EXPECT_EQ(version.exitCode, kExitOk);
  EXPECT_NE(version.out.find("exofit 0."), std::string::npos) << version.out;
  const auto inspectHelp = runCli({"inspect", "--help"});
  EXPECT_EQ(inspectHelp.exitCode, kExitOk);
  for (const char* word : {"--units", "--json", "--allow-non-manifold", "Example", "body-sized"})
    EXPECT_NE(inspectHelp.out.find(word), std::string::npos) << word;
}

TEST(Cli, BadUsageExitsTwo) {
  const std::string mesh = test::fixture("binary_header_starts_with_solid.stl").string();
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{},
                                             {"frobnicate"},
                                             {"inspect"},
                                             {"inspect", mesh, "--units", "furlong"},
                                             {"inspect", mesh, "--no-such-option"},
                                             {"inspect", mesh, mesh}}) {
    const auto r = runCli(args);
    EXPECT_EQ(r.exitCode, kExitUsage) << ::testing::PrintToString(args) << "\n" << r.err;
  }
}

TEST(Cli, SameMeshAsStlPlyObjOffGivesTheSameReport) {
  test::TempDir dir("exofit_cli_formats");
  const Mesh sphere = test::uvSphere(900.0, 24, 48);
  std::vector<nlohmann::json> reports;
  for (const char* ext : {"stl", "ply", "obj", "off"}) {
    const fs::path path = dir / (std::string("sphere.") + ext);
    ASSERT_TRUE(io::writeMesh(path, sphere));
    const auto r = runCli({"inspect", path.string(), "--json"});
    ASSERT_EQ(r.exitCode, kExitOk) << r.err;
    const nlohmann::json doc = parseJson(r.out);
    ASSERT_FALSE(doc.is_discarded()) << r.out;
    EXPECT_EQ(doc["status"], "ok");
    EXPECT_EQ(doc["format"], ext);
    EXPECT_EQ(doc["units"], "mm");
    EXPECT_EQ(doc["sha256"], *io::sha256File(path));
    reports.push_back(doc);
  }
  const nlohmann::json& first = reports.front();
  for (const nlohmann::json& doc : reports) {
    EXPECT_EQ(doc["validation"]["vertices"], sphere.vertexCount()) << doc["format"];
    EXPECT_EQ(doc["validation"]["faces"], sphere.faceCount()) << doc["format"];
    EXPECT_EQ(doc["validation"]["edges"], first["validation"]["edges"]);
    EXPECT_EQ(doc["validation"]["closed"], true);
    for (const char* corner : {"min", "max"})
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(doc["bounding_box_mm"][corner][k].get<double>(),
                    first["bounding_box_mm"][corner][k].get<double>(), 1e-6 * 1800.0);
    const double area = first["validation"]["surface_area_mm2"].get<double>();
    EXPECT_NEAR(doc["validation"]["surface_area_mm2"].get<double>(), area, 1e-6 * area);
  }
}

TEST(Cli, TextReportNamesUnitsAndDefects) {
  const auto r = runCli({"inspect", test::fixture("box_with_hole.obj").string()});
  ASSERT_EQ(r.exitCode, kExitOk) << r.err;
  EXPECT_NE(r.out.find("units: mm (inferred from extent 500)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("boundary loops (holes): 1: 1200.0 mm"), std::string::npos) << r.out;
}

TEST(Cli, UnitsOptionAndNonManifoldWaiver) {
  const std::string fin = test::fixture("three_faces_on_one_edge.obj").string();
  const auto refused = runCli({"inspect", fin});
  EXPECT_EQ(refused.exitCode, kExitBadInput);
  const auto r = runCli({"inspect", fin, "--allow-non-manifold", "--units", "cm", "--json"});
  ASSERT_EQ(r.exitCode, kExitOk) << r.err;
  const nlohmann::json doc = parseJson(r.out);
  EXPECT_EQ(doc["units"], "cm");
  EXPECT_EQ(doc["units_source"], "option");
  EXPECT_EQ(doc["validation"]["non_manifold_edges"], 1);
  EXPECT_NEAR(doc["bounding_box_mm"]["size"][2].get<double>(), 6000.0, 1e-9);
}

struct BadCase {
  const char* fixture;
  ErrorCode code;
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.fixture; }

class CliBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(CliBadInput, ExitsThreeWithOneLineNamingTheFile) {
  const std::string path = test::fixture(GetParam().fixture).string();
  const auto r = runCli({"inspect", path});
  EXPECT_EQ(r.exitCode, kExitBadInput) << r.err;
  const auto errLines = test::lines(r.err);
  ASSERT_EQ(errLines.size(), 1u) << r.err;
  EXPECT_TRUE(errLines[0].starts_with("exofit: error: " + path + ": ")) << errLines[0];
  EXPECT_TRUE(r.out.empty()) << r.out;
  const auto withJson = runCli({"inspect", path, "--json"});
  EXPECT_EQ(withJson.exitCode, kExitBadInput);
  const nlohmann::json doc = parseJson(withJson.out);
  ASSERT_FALSE(doc.is_discarded()) << withJson.out;
  EXPECT_EQ(doc["status"], "error");
  EXPECT_EQ(doc["error"]["code"], std::string(errorCodeName(GetParam().code)));
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, CliBadInput,
    ::testing::Values(BadCase{"zero_bytes.stl", ErrorCode::EmptyFile},
                      BadCase{"whitespace_only.obj", ErrorCode::EmptyFile},
                      BadCase{"truncated_binary.stl", ErrorCode::TruncatedFile},
                      BadCase{"triangle_count_exceeds_size.stl", ErrorCode::TruncatedFile},
                      BadCase{"nan_vertex.ply", ErrorCode::NonFiniteValue},
                      BadCase{"nan_vertex_binary.stl", ErrorCode::NonFiniteValue},
                      BadCase{"index_out_of_range.ply", ErrorCode::IndexOutOfRange},
                      BadCase{"three_faces_on_one_edge.obj", ErrorCode::NonManifoldInput},
                      BadCase{"box.unknownext", ErrorCode::UnsupportedFormat},
                      BadCase{"three_vertices.obj", ErrorCode::TooFewElements},
                      BadCase{"truncated_binary.ply", ErrorCode::TruncatedFile},
                      BadCase{"not_a_zip.3mf", ErrorCode::MalformedFile}),
    [](const auto& p) {
      std::string name = p.param.fixture;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

TEST(Cli, MissingFileAndDirectoryExitThree) {
  test::TempDir dir("exofit_cli_paths");
  fs::create_directory(dir / "scan.ply");
  for (const fs::path& p : {dir / "absent.stl", dir / "scan.ply"}) {
    const auto r = runCli({"inspect", p.string()});
    EXPECT_EQ(r.exitCode, kExitBadInput) << p;
    ASSERT_EQ(test::lines(r.err).size(), 1u) << r.err;
    EXPECT_TRUE(r.err.starts_with("exofit: error: " + p.string() + ": ")) << r.err;
  }
}

TEST(Cli, UnreadableFileExitsThree) {
  test::TempDir dir("exofit_cli_unreadable");
  const fs::path path = dir / "locked.stl";
  fs::copy_file(test::fixture("binary_header_starts_with_solid.stl"), path);
  ::chmod(path.c_str(), 0);
  std::optional<test::CliResult> r;
  if (test::runningAsRoot()) {
    r = test::runCliAsNobody({"inspect", path.string()});
    if (!r) GTEST_SKIP() << "running as root and cannot switch to user nobody";
  } else {
    r = runCli({"inspect", path.string()});
  }
  EXPECT_EQ(r->exitCode, kExitBadInput) << r->err;
  EXPECT_TRUE(r->err.starts_with("exofit: error: " + path.string() + ": cannot be read")) << r->err;
}

}  // namespace
}  // namespace exofit
