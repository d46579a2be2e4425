// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/mocap_vicon_csv.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_files.h"

namespace exofit::io {
namespace {

namespace fs = std::filesystem;
using test::kSharedData;

const std::string kGoodCsv =
    "\xEF\xBB\xBF"
    "Devices\r\n100\r\n,,Force\r\nFrame,Sub Frame,Fx\r\n,,N\r\n1,0,3.5\r\n\r\n"
    "Trajectories\r\n100\r\n,,S:A,,,S:B,,\r\nFrame,Sub Frame,X,Y,Z,X,Y,Z\r\n,,mm,mm,mm,mm,mm,mm\r\n"
    "1,0,1,2,3,4,5,6\r\n2,0,1.5,2.5,3.5,,,\r\n";

Result<LoadedMocap> parseCsvText(const std::string& text, const MocapReadOptions& o = {}) {
  return parseViconCsv(text, "test.csv", o);
}

TEST(MocapViconCsv, FindsTheTrajectoriesSection) {
  Result<LoadedMocap> m = parseCsvText(kGoodCsv);
  ASSERT_TRUE(m) << m.error().message;
  const MarkerTrajectories& t = m->trajectories;
  ASSERT_EQ(t.frameCount(), 2);
  EXPECT_EQ(t.labels[0], "S:A");
  EXPECT_EQ(t.position(1, 0), Eigen::Vector3d(1.5, 2.5, 3.5));
  EXPECT_FALSE(t.visible(1, 1));
  EXPECT_EQ(*findMarker(t, "b"), 1);  // prefix stripped, case ignored
}

TEST(MocapViconCsv, MalformedFilesGiveNamedErrors) {
  auto expect = [&](const std::string& text, ErrorCode code, const char* what) {
    SCOPED_TRACE(what);
    Result<LoadedMocap> m = parseCsvText(text);
    ASSERT_FALSE(m);
    EXPECT_EQ(m.error().code, code) << m.error().message;
  };
  expect("x,y,z\n1,2,3\n", ErrorCode::UnsupportedFormat, "not a Vicon export");
  expect(kGoodCsv.substr(0, kGoodCsv.find("Trajectories")), ErrorCode::MissingData,
         "no trajectories");
  expect(kGoodCsv.substr(0, kGoodCsv.find("Frame,Sub Frame,X")), ErrorCode::TruncatedFile,
         "header cut");
  expect(test::replacedOnce(kGoodCsv, "Trajectories\r\n100", "Trajectories\r\nfast"),
         ErrorCode::MalformedFile, "rate");
  expect(test::replacedOnce(kGoodCsv, "Frame,Sub Frame,X", "Frme,Sub Frame,X"),
         ErrorCode::MalformedFile, "component line");
  expect(test::replacedOnce(kGoodCsv, ",,mm,mm,mm,mm,mm,mm", ",,mm,mm,mm,ft,mm,mm"),
         ErrorCode::UnitsUndetermined, "unit");
  expect(test::replacedOnce(kGoodCsv, "1.5,2.5", "1.5,x"), ErrorCode::MalformedFile, "non-number");
  expect(test::replacedOnce(kGoodCsv, ",,S:A,,,S:B,,", ",,,,,,,"), ErrorCode::MissingData,
         "no markers");
  expect(kGoodCsv.substr(0, kGoodCsv.size() - 9), ErrorCode::TruncatedFile, "last row cut");
}

TEST(MocapViconCsv, ReadsEveryUeAdlFile) {
  const fs::path dir = kSharedData / "ue-adl-database";
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data not found at " << dir;
  int files = 0;
  for (const char* sub : {"static", "trials"})
    for (const auto& entry : fs::directory_iterator(dir / sub)) {
      const std::string name = entry.path().filename().string();
      if (entry.path().extension() != ".csv" || name.find("angles") != std::string::npos) continue;
      SCOPED_TRACE(name);
      ++files;
      Result<LoadedMocap> m = readViconCsv(entry.path());
      ASSERT_TRUE(m) << m.error().message;
      EXPECT_EQ(m->trajectories.markerCount(), 49);
      EXPECT_DOUBLE_EQ(m->trajectories.frameRateHz, 100.0);
      const Eigen::Index strn = *findMarker(m->trajectories, "STRN");
      EXPECT_EQ(visibleFrames(m->trajectories, strn), m->trajectories.frameCount());
    }
  EXPECT_EQ(files, 16 + 16);
  Result<LoadedMocap> fr1 = readViconCsv(dir / "trials" / "ADL001FR1.csv");
  ASSERT_TRUE(fr1);
  EXPECT_EQ(fr1->trajectories.frameCount(), 339);
  // The anatomical markers exist only in the static trials.
  EXPECT_EQ(visibleFrames(fr1->trajectories, *findMarker(fr1->trajectories, "RSPR")), 0);
}

}  // namespace
}  // namespace exofit::io
