// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/point_cloud_io.h"

#include <gtest/gtest.h>

#include <cmath>

#include "exofit/io/mesh_io.h"
#include "test_files.h"
#include "test_meshes.h"

namespace exofit::io {
namespace {

namespace fs = std::filesystem;

// Vertices and unit normals of a body-sized sphere.
PointCloud bodyCloud() { return toPointCloud(test::uvSphere(900.0, 24, 48)); }

void expectSameCloud(const PointCloud& expected, const PointCloud& actual, bool normals) {
  ASSERT_EQ(actual.size(), expected.size());
  EXPECT_LT((actual.points - expected.points).cwiseAbs().maxCoeff(), 1e-6 * 1800.0);
  ASSERT_EQ(actual.hasNormals(), normals);
  if (normals) {
    EXPECT_LT((actual.normals - expected.normals).cwiseAbs().maxCoeff(), 1e-6);
  }
}

class CloudRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(CloudRoundTrip, PointsAndNormalsSurvive) {
  test::TempDir dir("exofit_io_cloud");
  const PointCloud cloud = bodyCloud();
  for (bool normals : {true, false}) {
    PointCloud c = cloud;
    if (!normals) c.normals.resize(0, 3);
    const fs::path path = dir / ((normals ? "n." : "p.") + GetParam());
    ASSERT_TRUE(writePointCloud(path, c));
    const auto loaded = readPointCloud(path);
    ASSERT_TRUE(loaded) << loaded.error().message;
    EXPECT_EQ(loaded->format, GetParam());
    expectSameCloud(c, loaded->cloud, normals);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryCloudFormat, CloudRoundTrip,
                         ::testing::Values("ply", "pcd", "xyz", "csv"));

TEST(ReadPointCloud, TextIsExactAndUnitsCanBeInferred) {
  test::TempDir dir("exofit_io_cloud_units");
  PointCloud metres = bodyCloud();
  metres.points /= 1000.0;
  ASSERT_TRUE(writePointCloud(dir / "m.xyz", metres));
  const auto loaded = readPointCloud(dir / "m.xyz", {.units = std::nullopt});
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->unit, LengthUnit::Metre);
  EXPECT_LT((loaded->cloud.points - bodyCloud().points).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ReadPointCloud, HeaderSeparatorsAndCommentsAreUnderstood) {
  const auto loaded = readPointCloud(test::fixture("header_and_comments.csv"));
  ASSERT_TRUE(loaded) << loaded.error().message;
  ASSERT_EQ(loaded->cloud.size(), 3);
  ASSERT_TRUE(loaded->cloud.hasNormals());
  EXPECT_EQ(loaded->cloud.points.row(1), Eigen::RowVector3d(400, 300, 500));
  EXPECT_EQ(loaded->cloud.normals.row(2), Eigen::RowVector3d(0, 1, 0));
}

TEST(ReadPointCloud, HeaderlessSixColumnsAreNormalsOnlyWhenUnitLength) {
  test::TempDir dir("exofit_io_cloud_columns");
  test::writeBytes(dir / "normals.xyz", "0 0 0 0 0 1\n400\t300\t500\t0.6\t0.8\t0\n");
  test::writeBytes(dir / "colours.xyz", "0 0 0 255 0 0\n400 300 500 0 128 255\n");
  const auto n = readPointCloud(dir / "normals.xyz");
  const auto c = readPointCloud(dir / "colours.xyz");
  ASSERT_TRUE(n && c);
  EXPECT_TRUE(n->cloud.hasNormals());
  EXPECT_FALSE(c->cloud.hasNormals());
  EXPECT_EQ(c->cloud.size(), 2);
}

TEST(ReadPointCloud, BadNumbersNameTheirLine) {
  const fs::path path = test::fixture("bad_number.xyz");
  const auto r = readPointCloud(path);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::MalformedFile);
  EXPECT_TRUE(r.error().message.starts_with(path.string() + ": line 3: ")) << r.error().message;
  const auto columns = readPointCloud(test::fixture("inconsistent_columns.csv"));
  ASSERT_FALSE(columns);
  EXPECT_EQ(columns.error().code, ErrorCode::MalformedFile);
  EXPECT_NE(columns.error().message.find("line 3"), std::string::npos) << columns.error().message;
}

TEST(ReadPointCloud, TextDefectsGetTheirCodes) {
  test::TempDir dir("exofit_io_cloud_bad");
  test::writeBytes(dir / "nan.xyz", "0 0 0\nnan 1 2\n");
  test::writeBytes(dir / "comments.xyz", "# nothing\n// here\n");
  test::writeBytes(dir / "empty.csv", "");
  test::writeBytes(dir / "header_only.csv", "x,y,z\n");
  test::writeBytes(dir / "two_columns.xyz", "1 2\n");
  test::writeBytes(dir / "bad_header.csv", "a,b,c\n1,2,3\n");
  const std::vector<std::pair<const char*, ErrorCode>> cases = {
      {"nan.xyz", ErrorCode::NonFiniteValue},        {"comments.xyz", ErrorCode::MissingData},
      {"empty.csv", ErrorCode::EmptyFile},           {"header_only.csv", ErrorCode::MissingData},
      {"two_columns.xyz", ErrorCode::MalformedFile}, {"bad_header.csv", ErrorCode::MalformedFile}};
  for (const auto& [name, code] : cases) {
    const auto r = readPointCloud(dir / name);
    ASSERT_FALSE(r) << name;
    EXPECT_EQ(errorCodeName(r.error().code), errorCodeName(code))
        << name << ": " << r.error().message;
    EXPECT_TRUE(r.error().message.starts_with((dir / name).string() + ": "));
  }
}

TEST(ReadPointCloud, PlyMeshFacesAreIgnored) {
  test::TempDir dir("exofit_io_cloud_mesh");
  const Mesh sphere = test::uvSphere(900.0, 24, 48);
  ASSERT_TRUE(writeMesh(dir / "mesh.ply", sphere));
  const auto loaded = readPointCloud(dir / "mesh.ply");
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->cloud.size(), sphere.vertexCount());
  EXPECT_FALSE(loaded->cloud.hasNormals());
}

TEST(ReadPointCloud, PcdNanPointsAreNoMeasurementsAndAreDropped) {
  test::TempDir dir("exofit_io_pcd_nan");
  test::writeBytes(dir / "organised.pcd",
                   "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                   "WIDTH 2\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n"
                   "0 0 0\nnan nan nan\n400 300 500\n10 20 30\n");
  const auto loaded = readPointCloud(dir / "organised.pcd");
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->cloud.size(), 3);
  EXPECT_EQ(loaded->droppedInvalidPoints, 1);
}

TEST(ReadPointCloud, TruncatedBinaryFilesAreRefused) {
  test::TempDir dir("exofit_io_cloud_truncated");
  const PointCloud cloud = bodyCloud();
  for (const char* ext : {"ply", "pcd"}) {
    const fs::path good = dir / (std::string("good.") + ext);
    ASSERT_TRUE(writePointCloud(good, cloud));
    const std::string bytes = test::readBytes(good);
    const fs::path cut = dir / (std::string("cut.") + ext);
    for (size_t length : {bytes.size() / 3, bytes.size() - 7}) {
      test::writeBytes(cut, std::string_view(bytes).substr(0, length));
      const auto r = readPointCloud(cut);
      ASSERT_FALSE(r) << ext << " " << length;
      EXPECT_EQ(r.error().code, ErrorCode::TruncatedFile) << r.error().message;
    }
  }
}

TEST(ReadPointCloud, PathErrors) {
  test::TempDir dir("exofit_io_cloud_paths");
  EXPECT_EQ(readPointCloud(dir / "absent.ply").error().code, ErrorCode::FileNotFound);
  EXPECT_EQ(readPointCloud(dir.path()).error().code, ErrorCode::NotARegularFile);
  test::writeBytes(dir / "a.las", "x");
  EXPECT_EQ(readPointCloud(dir / "a.las").error().code, ErrorCode::UnsupportedFormat);
}

TEST(WritePointCloud, RefusesWhatCannotBeWritten) {
  test::TempDir dir("exofit_io_cloud_write");
  EXPECT_EQ(writePointCloud(dir / "a.ply", PointCloud{}).error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(writePointCloud(dir / "a.las", bodyCloud()).error().code, ErrorCode::UnsupportedFormat);
  PointCloud bad = bodyCloud();
  bad.points(3, 1) = std::nan("");
  EXPECT_EQ(writePointCloud(dir / "a.pcd", bad).error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(writePointCloud(dir / "missing" / "a.pcd", bodyCloud()).error().code,
            ErrorCode::OutputWriteFailed);
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

}  // namespace
}  // namespace exofit::io
