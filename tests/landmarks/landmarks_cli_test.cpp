// SPDX-License-Identifier: GPL-3.0-or-later
// The exofit landmarks command: exit codes, no partial output on failure, the file it writes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "exofit/io/landmark_overrides_json.h"
#include "exofit/io/landmarks_json.h"
#include "exofit/io/mesh_io.h"
#include "landmark_samples.h"
#include "test_meshes.h"

namespace exofit {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("exofit_landmarks_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

int run(const std::string& args) {
  const std::string cmd = std::string(EXOFIT_CLI_PATH) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(LandmarksCli, WritesLandmarksAndPictures) {
  const fs::path scan = test::posedSampleDir() / "m_avg.ply";
  if (!fs::exists(scan)) GTEST_SKIP() << "shared data absent: " << scan;
  const fs::path out = scratch("m_avg.landmarks.json"), dbg = scratch("dbg");
  ASSERT_EQ(
      run("landmarks " + scan.string() + " --out " + out.string() + " --debug " + dbg.string()), 0);
  const auto doc = io::readLandmarks(out);
  ASSERT_TRUE(doc) << doc.error().message;
  EXPECT_EQ(doc->scanUnit, LengthUnit::Metre);
  EXPECT_EQ(doc->scanSha256.size(), 64u);
  EXPECT_EQ(doc->result.frame.side, Side::Left);
  for (const char* png :
       {"coronal.png", "sternum.png", "elbow.png", "axes_front.png", "axes_side.png"})
    EXPECT_GT(fs::file_size(dbg / png), 1000u) << png;

  // What the parameter stage needs travels in the file, and exofit params takes the file.
  ASSERT_TRUE(doc->result.parameterMeasures);
  const ParameterMeasures& m = *doc->result.parameterMeasures;
  EXPECT_GT(m.upperArmHalfThicknessMm, 25.0);
  EXPECT_LT(m.upperArmHalfThicknessMm, 80.0);
  EXPECT_GE(m.halfThicknessProfile.size(), 5u);
  const Rigid3& bodyFromScan = doc->result.frame.bodyFromScan;
  const Eigen::Vector3d plate = bodyFromScan * m.backPlateMm,
                        p1 = bodyFromScan * doc->result.landmarks.at(LandmarkId::P1).positionMm;
  EXPECT_LT(plate.y(), p1.y() - 120.0) << "the plate is on the back, behind the sternum";
  EXPECT_NEAR(plate.x(), p1.x(), 1.0) << "on A1";
  EXPECT_NEAR(plate.z(), p1.z(), 1.0) << "on A1";
  const fs::path params = scratch("m_avg.params.json");
  ASSERT_EQ(run("params " + out.string() + " --out " + params.string()), 0);
  EXPECT_TRUE(fs::exists(params));

  // Override round trip through the CLI: a hand-placed P8 comes back as given.
  LandmarkOverrides o;
  o.positionsMm[LandmarkId::P8] =
      doc->result.landmarks.at(LandmarkId::P8).positionMm + Eigen::Vector3d(5.0, 0.0, 0.0);
  const fs::path ov = scratch("override.json"), out2 = scratch("m_avg.override.json");
  ASSERT_TRUE(io::writeOverrides(ov, o, doc->scanSha256));
  ASSERT_EQ(
      run("landmarks " + scan.string() + " --out " + out2.string() + " --override " + ov.string()),
      0);
  const auto doc2 = io::readLandmarks(out2);
  ASSERT_TRUE(doc2);
  EXPECT_LT(
      (doc2->result.landmarks.at(LandmarkId::P8).positionMm - o.positionsMm[LandmarkId::P8]).norm(),
      1e-6);
  EXPECT_LT((doc2->result.joints.wristMm - o.positionsMm[LandmarkId::P8]).norm(), 1e-6);
  ASSERT_TRUE(io::writeOverrides(ov, o, std::string(64, '0')));  // another scan's hash
  EXPECT_EQ(run("landmarks " + scan.string() + " --out " + scratch("x.json").string() +
                " --override " + ov.string()),
            3);
  EXPECT_FALSE(fs::exists(scratch("x.json")));
}

// --gh-depth moves P4′ along A2 between P6 and P5 and nothing before it; the file records it.
TEST(LandmarksCli, GhDepthMovesTheGhCentreAlongA2) {
  const fs::path scan = test::posedSampleDir() / "m_avg.ply";
  if (!fs::exists(scan)) GTEST_SKIP() << "shared data absent: " << scan;
  const fs::path mid = scratch("depth_mid.json"), front = scratch("depth_front.json");
  ASSERT_EQ(run("landmarks " + scan.string() + " --out " + mid.string()), 0);
  ASSERT_EQ(run("landmarks " + scan.string() + " --out " + front.string() + " --gh-depth 0.56"), 0);
  const auto a = io::readLandmarks(mid), b = io::readLandmarks(front);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->result.options.ghDepthFraction, 0.5);
  EXPECT_EQ(b->result.options.ghDepthFraction, 0.56);
  const auto at = [](const io::LandmarksDocument& d, LandmarkId id) {
    return d.result.landmarks.at(id).positionMm;
  };
  for (const LandmarkId id : {LandmarkId::P2, LandmarkId::P4, LandmarkId::P5, LandmarkId::P6})
    EXPECT_LT((at(*a, id) - at(*b, id)).norm(), 1e-6) << landmarkName(id);
  const Eigen::Vector3d step = at(*b, LandmarkId::P4Prime) - at(*a, LandmarkId::P4Prime);
  const Eigen::Vector3d p6p5 = at(*a, LandmarkId::P5) - at(*a, LandmarkId::P6);
  EXPECT_LT((step - 0.06 * p6p5).norm(), 1e-6) << step.transpose();
  EXPECT_LT((b->result.joints.ghMm - at(*b, LandmarkId::P4Prime)).norm(), 1e-6);
  EXPECT_EQ(run("landmarks " + scan.string() + " --out " + scratch("depth_bad.json").string() +
                " --gh-depth 1.2"),
            2);
  EXPECT_FALSE(fs::exists(scratch("depth_bad.json")));
}

TEST(LandmarksCli, BadInputsExitThreeWithoutOutput) {
  const fs::path sphere = scratch("sphere.ply");
  ASSERT_TRUE(io::writeMesh(sphere, test::uvSphere(250.0, 40, 80)));
  const fs::path out = scratch("never.json");
  EXPECT_EQ(run("landmarks " + sphere.string() + " --out " + out.string()), 3);
  EXPECT_FALSE(fs::exists(out));
  const fs::path empty = scratch("empty.ply");
  std::ofstream(empty).close();
  EXPECT_EQ(run("landmarks " + empty.string() + " --out " + out.string()), 3);
  EXPECT_FALSE(fs::exists(out));
  const fs::path rest = test::posedSampleDir() / "m_avg_rest.ply";
  if (fs::exists(rest)) {
    EXPECT_EQ(run("landmarks " + rest.string() + " --out " + out.string()),
              3);  // no arm in the scan posture
    const fs::path posed = test::posedSampleDir() / "m_avg.ply";
    EXPECT_EQ(run("landmarks " + posed.string() + " --side right --out " + out.string()),
              3);  // wrong side
    EXPECT_FALSE(fs::exists(out));
  }
  EXPECT_EQ(run("landmarks " + sphere.string() + " --out " + out.string() + " --p4 sideways"), 2);
}

}  // namespace
}  // namespace exofit
