// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/mocap_trc.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_files.h"

namespace exofit::io {
namespace {

namespace fs = std::filesystem;
using test::kSharedData;

const std::string kGoodTrc =
    "PathFileType\t4\t(X/Y/Z)\tgood.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumF"
    "rames\n"
    "100\t100\t3\t2\tmm\t100\t1\t3\n"
    "Frame#\tTime\tA\t\t\tB\t\t\n"
    "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
    "\n"
    "1\t0\t1\t2\t3\t4\t5\t6\n"
    "2\t0.01\t1.5\t2.5\t3.5\t\t\t\n"
    "3\t0.02\t1\t2\t3\tNaN\tNaN\tNaN\n";

Result<LoadedMocap> parseTrcText(const std::string& text, const MocapReadOptions& o = {}) {
  return parseTrc(text, "test.trc", o);
}

TEST(MocapTrc, ReadsPositionsAndGaps) {
  Result<LoadedMocap> m = parseTrcText(kGoodTrc);
  ASSERT_TRUE(m) << m.error().message;
  const MarkerTrajectories& t = m->trajectories;
  ASSERT_EQ(t.frameCount(), 3);
  ASSERT_EQ(t.markerCount(), 2);
  EXPECT_EQ(t.labels[1], "B");
  EXPECT_EQ(t.position(1, 0), Eigen::Vector3d(1.5, 2.5, 3.5));
  EXPECT_FALSE(t.visible(1, 1));
  EXPECT_FALSE(t.visible(2, 1));
  EXPECT_EQ(m->info.missingSamples, 2);
  EXPECT_DOUBLE_EQ(t.frameRateHz, 100.0);
  EXPECT_TRUE(m->info.warnings.empty());
}

TEST(MocapTrc, CommaSeparatedAndMetres) {
  std::string text = kGoodTrc;
  for (char& c : text)
    if (c == '\t') c = ',';
  text = test::replacedOnce(text, ",mm,", ",m,");
  Result<LoadedMocap> m = parseTrcText(text);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->trajectories.position(0, 1), Eigen::Vector3d(4000, 5000, 6000));
}

TEST(MocapTrc, FrameCountMismatchIsAWarning) {
  Result<LoadedMocap> m = parseTrcText(test::replacedOnce(kGoodTrc, "100\t100\t3", "100\t100\t7"));
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->info.declaredFrames, 7);
  EXPECT_EQ(m->info.storedFrames, 3);
  ASSERT_EQ(m->info.warnings.size(), 1u);
}

TEST(MocapTrc, MalformedFilesGiveNamedErrors) {
  auto expect = [&](const std::string& text, ErrorCode code, const char* what) {
    SCOPED_TRACE(what);
    Result<LoadedMocap> m = parseTrcText(text);
    ASSERT_FALSE(m);
    EXPECT_EQ(m.error().code, code) << m.error().message;
  };
  expect("Frame#\tTime\n", ErrorCode::UnsupportedFormat, "no PathFileType");
  expect(kGoodTrc.substr(0, kGoodTrc.find("Frame#")), ErrorCode::TruncatedFile, "header cut");
  expect(test::replacedOnce(kGoodTrc, "Frame#", "Frame"), ErrorCode::MalformedFile,
         "no Frame# line");
  expect(test::replacedOnce(kGoodTrc, "1.5\t2.5", "1.5\tabc"), ErrorCode::MalformedFile,
         "non-number");
  expect(test::replacedOnce(kGoodTrc, "\tmm\t", "\tinch\t"), ErrorCode::UnitsUndetermined, "unit");
  expect(test::replacedOnce(kGoodTrc, "\tA\t\t\tB", "\t\t\t\t\t"), ErrorCode::MissingData,
         "no markers");
  expect(test::replacedOnce(kGoodTrc, "\tA\t\t\tB", "\tA\t\tB\t"), ErrorCode::MalformedFile,
         "label column");
  expect(kGoodTrc.substr(0, kGoodTrc.find("1\t0\t1")), ErrorCode::MissingData, "no rows");
  expect(test::replacedOnce(kGoodTrc, "4\t5\t6\n", "4\t5\t6\t7\n"), ErrorCode::MalformedFile,
         "extra column");
  expect(test::replacedOnce(kGoodTrc, "2\t0.01", "x\t0.01"), ErrorCode::MalformedFile,
         "frame number");
  const std::string cut = kGoodTrc.substr(0, kGoodTrc.size() - 8);
  expect(cut, ErrorCode::TruncatedFile, "last row cut");
  Result<LoadedMocap> kept = parseTrcText(cut, {.truncated = TruncatedData::KeepCompleteFrames});
  ASSERT_TRUE(kept) << kept.error().message;
  EXPECT_EQ(kept->trajectories.frameCount(), 2);
}

// Seth et al. 2019: 18 files, some with NumFrames ≠ rows and one with another marker order.
TEST(MocapTrc, ReadsEverySeth2019File) {
  const fs::path dir = kSharedData / "thoracoscapular-seth2019-trc";
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data not found at " << dir;
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".trc") continue;
    SCOPED_TRACE(entry.path().string());
    ++files;
    Result<LoadedMocap> m = readTrc(entry.path());
    ASSERT_TRUE(m) << m.error().message;
    const MarkerTrajectories& t = m->trajectories;
    EXPECT_EQ(t.markerCount(), 9);
    EXPECT_EQ(m->info.missingSamples, 0);
    EXPECT_EQ(t.firstFrame, 0);
    const Result<Eigen::Index> ij = findMarker(t, "ij");
    ASSERT_TRUE(ij);
    for (Eigen::Index f = 0; f < t.frameCount(); ++f) ASSERT_EQ(t.position(f, *ij).norm(), 0.0);
    // gu–centelbow is a model-derived humerus length: constant within a trial.
    const Eigen::Index gu = *findMarker(t, "gu"), elbow = *findMarker(t, "centelbow");
    const double first = (t.position(0, gu) - t.position(0, elbow)).norm();
    EXPECT_GT(first, 200.0);
    EXPECT_LT(first, 350.0);
  }
  EXPECT_EQ(files, 18);
  Result<LoadedMocap> shrug02 = readTrc(dir / "SHRUG02.trc");
  ASSERT_TRUE(shrug02);
  EXPECT_EQ(shrug02->info.declaredFrames, 462);
  EXPECT_EQ(shrug02->trajectories.frameCount(), 444);
  Result<LoadedMocap> shrug03 = readTrc(dir / "SHRUG03.trc");
  ASSERT_TRUE(shrug03);
  EXPECT_EQ(shrug03->trajectories.labels.back(), "ij");
  EXPECT_EQ(shrug03->trajectories.frameCount(), 498);
}

TEST(MocapTrc, ReadsThePyomecaCommaSeparatedFile) {
  const fs::path file = kSharedData / "pyomeca-irsst-upperlimb" / "markers.trc";
  if (!fs::exists(file)) GTEST_SKIP() << "shared data not found at " << file;
  Result<LoadedMocap> m = readTrc(file);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->info.encoding, "text-comma");
  EXPECT_EQ(m->trajectories.frameCount(), 93);
  EXPECT_EQ(m->info.declaredFrames, 652);
  EXPECT_EQ(m->trajectories.markerCount(), 51);
  EXPECT_FALSE(m->info.warnings.empty());
}

}  // namespace
}  // namespace exofit::io
