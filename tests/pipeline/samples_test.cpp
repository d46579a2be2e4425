// SPDX-License-Identifier: GPL-3.0-or-later
// The committed virtual-subject scans in samples/ (docs/samples.md): small binary PLY scans that
// read cleanly, in the unit their truth states, with truth joint centres inside the scanned body,
// and three different subjects (preset, side, pose, unit, crop).
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <set>
#include <string>

#include "exofit/io/mesh_io.h"
#include "exofit/io/truth_json.h"
#include "test_files.h"

namespace exofit {
namespace {

namespace fs = std::filesystem;

const fs::path kSamples = fs::path(EXOFIT_SOURCE_DIR) / "samples";
const char* const kNames[] = {"subject_a", "subject_b", "subject_c"};

// Distance from p to the nearest vertex of the mesh (mm).
double nearestVertexMm(const Mesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index v = 0; v < mesh.vertexCount(); ++v)
    best = std::min(best, (mesh.vertices.row(v).transpose() - p).norm());
  return best;
}

TEST(Samples, AreSmallBinaryScansThatReadInTheUnitTheirTruthStates) {
  for (const char* name : kNames) {
    SCOPED_TRACE(name);
    const fs::path ply = kSamples / (std::string(name) + ".ply");
    ASSERT_TRUE(fs::exists(ply)) << ply << " is missing: run scripts/make-samples.sh";
    EXPECT_LE(fs::file_size(ply), 3'000'000u) << "issue 3 allows at most 3 MB per sample";
    EXPECT_EQ(test::readBytes(ply).rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
    const auto mesh = io::readMesh(ply);  // refuses non-manifold edges
    ASSERT_TRUE(mesh) << mesh.error().message;
    const auto truth = io::readTruth(kSamples / (std::string(name) + ".truth.json"));
    ASSERT_TRUE(truth) << truth.error().message;
    EXPECT_EQ(mesh->units.unit, truth->meshUnit);
    // Every landmark the mannequin defines is in the truth (P2 and P3 need the armpit gap).
    for (const LandmarkId id : kAllLandmarks)
      EXPECT_TRUE(truth->landmarksMm.contains(id)) << landmarkName(id);
    EXPECT_EQ(mesh->report.components, 1);
    EXPECT_FALSE(mesh->report.closed);  // a scan has holes where no view saw the body
    EXPECT_GT(mesh->mesh.vertexCount(), 30'000);
    // The joint centres lie inside the body, a few centimetres under the scanned skin.
    const JointCentres& j = truth->joints;
    for (const Eigen::Vector3d& p : {j.ghMm, j.elbowMm, j.wristMm}) {
      const double d = nearestVertexMm(mesh->mesh, p);
      EXPECT_GT(d, 5.0);
      EXPECT_LT(d, 80.0);
    }
  }
}

TEST(Samples, AreThreeDifferentSubjects) {
  std::set<std::string> presets, poses;
  std::set<Side> sides;
  std::set<LengthUnit> units;
  std::set<std::string> crops;
  for (const char* name : kNames) {
    const auto truth = io::readTruth(kSamples / (std::string(name) + ".truth.json"));
    ASSERT_TRUE(truth) << truth.error().message;
    presets.insert(truth->provenance.at("preset"));
    poses.insert(std::to_string(truth->pose.at("abduction_deg")) + "," +
                 std::to_string(truth->pose.at("elbow_flexion_deg")) + "," +
                 std::to_string(truth->pose.at("internal_rotation_deg")));
    sides.insert(truth->side);
    units.insert(truth->meshUnit);
    crops.insert(truth->provenance.at("scan_crop"));
    EXPECT_EQ(truth->provenance.at("scan_frame"), "random_rigid");
  }
  EXPECT_EQ(presets.size(), 3u);
  EXPECT_EQ(poses.size(), 3u);
  EXPECT_EQ(sides.size(), 2u);
  EXPECT_EQ(units.size(), 2u);
  EXPECT_EQ(crops.size(), 2u);
}

}  // namespace
}  // namespace exofit
