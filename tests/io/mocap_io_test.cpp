// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/mocap_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "exofit/core/atomic_file.h"
#include "test_files.h"

namespace exofit::io {
namespace {

namespace fs = std::filesystem;
using test::kSharedData;

TEST(MocapIo, ChoosesTheReaderByExtensionOrContent) {
  EXPECT_EQ(mocapFormatFromPath("a/B.C3D"), MocapFormat::C3d);
  EXPECT_EQ(mocapFormatFromPath("b.trc"), MocapFormat::Trc);
  EXPECT_EQ(mocapFormatFromPath("c.csv"), MocapFormat::ViconCsv);
  EXPECT_FALSE(mocapFormatFromPath("d.txt"));
  const fs::path dir = fs::temp_directory_path() / "exofit_mocap_io_test";
  fs::create_directories(dir);
  ASSERT_TRUE(writeFileAtomically(
      dir / "noext", "Trajectories\n100\n,,A,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n1,0,1,2,3\n"));
  Result<LoadedMocap> m = readMocap(dir / "noext");
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->info.format, MocapFormat::ViconCsv);
  ASSERT_TRUE(writeFileAtomically(dir / "junk.bin", "hello"));
  EXPECT_EQ(readMocap(dir / "junk.bin").error().code, ErrorCode::UnsupportedFormat);
  EXPECT_EQ(readMocap(dir / "missing.c3d").error().code, ErrorCode::FileNotFound);
  ASSERT_TRUE(writeFileAtomically(dir / "empty.trc", ""));
  EXPECT_EQ(readMocap(dir / "empty.trc").error().code, ErrorCode::EmptyFile);
  EXPECT_EQ(readMocap(dir).error().code, ErrorCode::NotARegularFile);
  fs::remove_all(dir);
}

// Half a unit in the last place of a value printed with 6 significant digits (the Vicon CSV
// export prints like %g, dropping trailing zeros, so the text alone can understate it).
double halfUnitOfSixDigits(double value) {
  const double magnitude = std::floor(std::log10(std::max(std::abs(value), 1e-3)));
  return 0.5 * std::pow(10.0, magnitude - 5.0);
}

// The same trial as C3D (float) and as the Vicon CSV export: same labels, same gaps, and the
// same positions to the CSV's printed resolution (6 significant digits: 5e-4 mm below 1000 mm).
TEST(MocapIo, C3dAndCsvOfTheSameTrialAgree) {
  const fs::path dir = kSharedData / "pyomeca-irsst-upperlimb";
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data not found at " << dir;
  Result<LoadedMocap> c3d = readMocap(dir / "markers_analogs.c3d");
  Result<LoadedMocap> csv = readMocap(dir / "markers.csv");
  ASSERT_TRUE(c3d) << c3d.error().message;
  ASSERT_TRUE(csv) << csv.error().message;
  const MarkerTrajectories &a = c3d->trajectories, &b = csv->trajectories;
  ASSERT_EQ(a.labels, b.labels);
  ASSERT_EQ(a.frameCount(), 580);
  ASSERT_EQ(b.frameCount(), 580);
  EXPECT_EQ(c3d->info.missingSamples, 305);
  EXPECT_EQ(csv->info.missingSamples, 305);

  double worstBelow1000 = 0.0, worstInResolution = 0.0;
  long compared = 0;
  for (Eigen::Index f = 0; f < a.frameCount(); ++f) {
    for (Eigen::Index m = 0; m < a.markerCount(); ++m) {
      ASSERT_EQ(a.visible(f, m), b.visible(f, m)) << "frame " << f << " marker " << a.labels[m];
      if (!a.visible(f, m)) continue;
      for (int k = 0; k < 3; ++k) {
        const double va = a.position(f, m)[k], vb = b.position(f, m)[k];
        const double diff = std::abs(va - vb);
        // Both files round the same measurement: the CSV to 6 digits, the C3D to float32 (seen
        // here to differ by up to two float steps from a correctly rounded copy).
        const double floatUlp = std::ldexp(1.0, std::ilogb(std::max(std::abs(va), 1e-3)) - 23);
        worstInResolution =
            std::max(worstInResolution, diff / (halfUnitOfSixDigits(vb) + 2.0 * floatUlp));
        if (std::abs(vb) < 1000.0) worstBelow1000 = std::max(worstBelow1000, diff);
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 80000);
  EXPECT_LE(worstBelow1000, 1e-3);
  EXPECT_LE(worstInResolution, 1.0);
}

}  // namespace
}  // namespace exofit::io
