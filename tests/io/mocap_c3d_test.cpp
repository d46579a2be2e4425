// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/mocap_c3d.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "c3d_writer.h"
#include "test_files.h"

namespace exofit::io {
namespace {

namespace fs = std::filesystem;
using test::C3dProcessor;
using test::C3dSpec;
using test::writeC3d;

using test::kSharedData;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

C3dSpec twoMarkers(C3dProcessor p, bool floats) {
  C3dSpec s;
  s.processor = p;
  s.floats = floats;
  s.scale = 0.1;
  s.labels = {"Subject:WRIST", "STER"};
  s.frames = {{{{100.0, -200.5, 1234.5}}, {{0.0, 0.0, 0.0}}},
              {{{101.0, -201.5, 1235.5}}, {{kNaN, kNaN, kNaN}}},
              {{{102.5, -202.0, 1236.0}}, {{-3276.7, 3276.7, 12.3}}}};
  return s;
}

Result<LoadedMocap> parse(const std::string& bytes, const MocapReadOptions& o = {}) {
  return parseC3d(bytes, "test.c3d", o);
}

void skipWithoutData() {
  if (!fs::exists(kSharedData)) GTEST_SKIP() << "shared data not found at " << kSharedData;
}

// Every processor format and both storages decode to the positions written (integer storage
// to within half a scale step).
TEST(MocapC3d, DecodesEveryProcessorAndStorage) {
  for (C3dProcessor p : {C3dProcessor::Intel, C3dProcessor::Dec, C3dProcessor::Mips})
    for (bool floats : {true, false}) {
      SCOPED_TRACE(testing::Message()
                   << "processor " << static_cast<int>(p) << " float " << floats);
      const C3dSpec spec = twoMarkers(p, floats);
      Result<LoadedMocap> m = parse(writeC3d(spec));
      ASSERT_TRUE(m) << m.error().message;
      const MarkerTrajectories& t = m->trajectories;
      ASSERT_EQ(t.frameCount(), 3);
      ASSERT_EQ(t.markerCount(), 2);
      EXPECT_EQ(t.labels[0], "Subject:WRIST");
      EXPECT_DOUBLE_EQ(t.frameRateHz, 100.0);
      const double tolerance = floats ? 1e-4 : 0.05 + 1e-9;
      for (int f = 0; f < 3; ++f)
        for (int mk = 0; mk < 2; ++mk) {
          const auto& want = spec.frames[static_cast<size_t>(f)][static_cast<size_t>(mk)];
          if (!std::isfinite(want[0])) {
            EXPECT_FALSE(t.visible(f, mk));
            continue;
          }
          ASSERT_TRUE(t.visible(f, mk));
          for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(t.position(f, mk)[k], want[static_cast<size_t>(k)], tolerance);
        }
      EXPECT_EQ(m->info.missingSamples, 1);
      EXPECT_EQ(m->info.encoding, std::string(p == C3dProcessor::Intel ? "intel"
                                              : p == C3dProcessor::Dec ? "dec"
                                                                       : "mips") +
                                      (floats ? "-float" : "-integer"));
    }
}

TEST(MocapC3d, SkipsAnalogSamplesBetweenFrames) {
  C3dSpec spec = twoMarkers(C3dProcessor::Intel, true);
  spec.analogWordsPerFrame = 37;
  Result<LoadedMocap> m = parse(writeC3d(spec));
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_NEAR(m->trajectories.position(2, 0).x(), 102.5, 1e-4);
  EXPECT_EQ(m->info.analogChannelsPerFrame, 37);
}

TEST(MocapC3d, ScalesMetresToMillimetres) {
  C3dSpec spec = twoMarkers(C3dProcessor::Intel, true);
  spec.units = "m";
  for (auto& frame : spec.frames)
    for (auto& p : frame)
      for (double& v : p) v /= 1000.0;
  Result<LoadedMocap> m = parse(writeC3d(spec));
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_NEAR(m->trajectories.position(0, 0).z(), 1234.5, 1e-3);
  EXPECT_EQ(m->info.unit, LengthUnit::Metre);
}

// Corrupt a good file and expect the exact named error.
TEST(MocapC3d, MalformedFilesGiveNamedErrors) {
  const std::string good = writeC3d(twoMarkers(C3dProcessor::Intel, true));
  ASSERT_TRUE(parse(good));
  auto expect = [&](std::string bytes, ErrorCode code, const char* what) {
    SCOPED_TRACE(what);
    Result<LoadedMocap> m = parse(bytes);
    ASSERT_FALSE(m);
    EXPECT_EQ(m.error().code, code) << m.error().message;
    EXPECT_NE(m.error().message.find("test.c3d"), std::string::npos) << m.error().message;
  };
  expect(good.substr(0, 300), ErrorCode::TruncatedFile, "shorter than the header");
  std::string badKey = good;
  badKey[1] = 0x51;
  expect(badKey, ErrorCode::UnsupportedFormat, "no C3D key byte");
  std::string zeroBlock = good;
  zeroBlock[0] = 0;
  expect(zeroBlock, ErrorCode::MalformedFile, "parameter block 0");
  std::string farBlock = good;
  farBlock[0] = 100;
  expect(farBlock, ErrorCode::TruncatedFile, "parameter block past the end");
  std::string badProcessor = good;
  badProcessor[512 + 3] = 83;
  expect(badProcessor, ErrorCode::MalformedFile, "unknown processor");
  expect(good.substr(0, 512 + 40), ErrorCode::TruncatedFile, "cut inside the parameters");
  std::string badType = good;
  badType[512 + 4 + 2 + 5 + 3 + 2 + 6 + 3 + 2 + 4 + 2] = 3;  // type byte of POINT:USED
  expect(badType, ErrorCode::MalformedFile, "parameter data type 3");
  std::string backwards = good;
  backwards[512 + 4 + 2 + 5] = static_cast<char>(0xF0);  // offset of the first group record
  backwards[512 + 4 + 2 + 5 + 1] = static_cast<char>(0xFF);
  expect(backwards, ErrorCode::MalformedFile, "record pointing backwards");
  expect(good.substr(0, good.size() - 10), ErrorCode::TruncatedFile, "last frame cut");
  C3dSpec furlongs = twoMarkers(C3dProcessor::Intel, true);
  furlongs.units = "furlong";
  expect(writeC3d(furlongs), ErrorCode::UnitsUndetermined, "unit not a length");
  C3dSpec empty = twoMarkers(C3dProcessor::Intel, true);
  empty.labels.clear();
  for (auto& f : empty.frames) f.clear();
  expect(writeC3d(empty), ErrorCode::MissingData, "no points");
  C3dSpec noFrames = twoMarkers(C3dProcessor::Intel, true);
  noFrames.frames.clear();
  noFrames.declaredFrames = 0;
  expect(writeC3d(noFrames), ErrorCode::MissingData, "no frames");
  std::string noDataStart = good;
  noDataStart[16] = noDataStart[17] = 0;  // header word 9
  const size_t at = noDataStart.find("DATA_START");
  ASSERT_NE(at, std::string::npos);
  noDataStart[at + 10 + 4] = noDataStart[at + 10 + 5] = 0;  // the parameter's value
  expect(noDataStart, ErrorCode::MalformedFile, "no data start");
}

TEST(MocapC3d, TruncatedFramesCanBeKept) {
  C3dSpec spec = twoMarkers(C3dProcessor::Intel, true);
  spec.declaredFrames = 10;
  const std::string bytes = writeC3d(spec);
  Result<LoadedMocap> strict = parse(bytes);
  ASSERT_FALSE(strict);
  EXPECT_EQ(strict.error().code, ErrorCode::TruncatedFile);
  Result<LoadedMocap> kept = parse(bytes, {.truncated = TruncatedData::KeepCompleteFrames});
  ASSERT_TRUE(kept) << kept.error().message;
  EXPECT_EQ(kept->trajectories.frameCount(), 3);
  EXPECT_EQ(kept->info.declaredFrames, 10);
  EXPECT_FALSE(kept->info.warnings.empty());
}

TEST(MocapC3d, ReadsTheEzc3dVendorFiles) {
  skipWithoutData();
  const fs::path dir = kSharedData / "ezc3d-testfiles";
  {
    Result<LoadedMocap> q = readC3d(dir / "Qualisys.c3d");
    ASSERT_TRUE(q) << q.error().message;
    EXPECT_EQ(q->trajectories.frameCount(), 340);
    EXPECT_EQ(q->trajectories.markerCount(), 55);
    EXPECT_EQ(q->trajectories.firstFrame, 705);
    EXPECT_DOUBLE_EQ(q->trajectories.frameRateHz, 200.0);
    EXPECT_EQ(q->info.encoding, "intel-float");
    EXPECT_EQ(q->info.analogChannelsPerFrame, 690);
    ASSERT_TRUE(findMarker(q->trajectories, "SNJ"));
  }
  {
    // Declares 1149 frames and holds 29: an error by default, 29 frames when allowed.
    Result<LoadedMocap> strict = readC3d(dir / "Optotrak.c3d");
    ASSERT_FALSE(strict);
    EXPECT_EQ(strict.error().code, ErrorCode::TruncatedFile);
    Result<LoadedMocap> o =
        readC3d(dir / "Optotrak.c3d", {.truncated = TruncatedData::KeepCompleteFrames});
    ASSERT_TRUE(o) << o.error().message;
    EXPECT_EQ(o->trajectories.frameCount(), 29);
    EXPECT_EQ(o->info.declaredFrames, 1149);
    EXPECT_EQ(o->trajectories.labels[53], "Marker_54");
  }
  {
    // DEC integer storage, POINT:DATA_START = 0 (the header word holds it), first frame 0.
    Result<LoadedMocap> d = readC3d(dir / "read_NOTworking2.c3d");
    ASSERT_TRUE(d) << d.error().message;
    EXPECT_EQ(d->info.encoding, "dec-integer");
    EXPECT_EQ(d->trajectories.frameCount(), 670);
    EXPECT_EQ(d->trajectories.firstFrame, 0);
    const MarkerTrajectories& t = d->trajectories;
    const Eigen::Index c7 = *findMarker(t, "C7"), rwra = *findMarker(t, "RWRA");
    // Z is vertical (POINT:Y_SCREEN +Z): C7 near shoulder height, the wrist below it.
    EXPECT_GT(t.position(0, c7).z(), 1300.0);
    EXPECT_LT(t.position(0, c7).z(), 1700.0);
    EXPECT_LT(t.position(0, rwra).z(), t.position(0, c7).z() - 200.0);
  }
  {
    Result<LoadedMocap> m = readC3d(dir / "FP_Type1.c3d");
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m->info.unit, LengthUnit::Metre);
    EXPECT_EQ(m->trajectories.frameCount(), 634);
    const MarkerTrajectories& t = m->trajectories;
    const Eigen::Index c7 = *findMarker(t, "c7");
    // Stored in metres, read in mm: C7 of a standing subject is over a metre up (Y vertical).
    EXPECT_GT(t.position(0, c7).y(), 1000.0);
    EXPECT_LT(t.position(0, c7).y(), 2000.0);
  }
}

}  // namespace
}  // namespace exofit::io
