// SPDX-License-Identifier: GPL-3.0-or-later
// The body frame kept between runs (landmarks::BodyFrameMemo): exofit design keeps it in
// .cache/body-frame.bin, so a re-run after an override does not search the mid-sagittal plane
// again. Taken back, it must give the landmarks a fresh detection gives, bit for bit; bytes that
// are damaged or belong to another scan must not be used.
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>

#include "exofit/io/mesh_io.h"
#include "exofit/landmarks/detect_landmarks.h"

namespace exofit {
namespace {

namespace fs = std::filesystem;

const fs::path kSamples = fs::path(EXOFIT_SOURCE_DIR) / "samples";

Mesh sample(const char* name) {
  io::MeshReadOptions read;
  read.requireManifold = false;
  auto loaded = io::readMesh(kSamples / name, read);
  EXPECT_TRUE(loaded) << (loaded ? "" : loaded.error().message);
  return loaded ? std::move(loaded->mesh) : Mesh{};
}

// A memo over one string, counting what the detection asked of it.
struct CountingMemo {
  std::optional<std::string> bytes;
  int reads = 0, keeps = 0;
  landmarks::BodyFrameMemo memo() {
    return {.read =
                [this] {
                  ++reads;
                  return bytes;
                },
            .keep = [this](const std::string& b) -> Status {
              ++keeps;
              bytes = b;
              return {};
            }};
  }
};

void expectSameLandmarks(const LandmarkResult& a, const LandmarkResult& b) {
  ASSERT_EQ(a.landmarks.size(), b.landmarks.size());
  for (const auto& [id, lm] : a.landmarks) {
    ASSERT_TRUE(b.landmarks.contains(id)) << landmarkName(id);
    EXPECT_TRUE(lm.positionMm == b.landmarks.at(id).positionMm) << landmarkName(id);
    EXPECT_EQ(lm.confidence, b.landmarks.at(id).confidence) << landmarkName(id);
  }
  EXPECT_TRUE(a.axes.a5.direction == b.axes.a5.direction);
  EXPECT_TRUE(a.joints.ghMm == b.joints.ghMm);
  EXPECT_TRUE(a.frame.bodyFromScan.matrix() == b.frame.bodyFromScan.matrix());
  EXPECT_EQ(a.overallConfidence, b.overallConfidence);
}

TEST(BodyFrameMemo, AKeptFrameGivesTheLandmarksOfAFreshDetectionAndDamageIsAMiss) {
  const Mesh scan = sample("subject_b.ply");
  ASSERT_GT(scan.faceCount(), 0);
  const auto fresh = landmarks::detectLandmarks(scan);
  ASSERT_TRUE(fresh) << fresh.error().message;

  CountingMemo kept;
  const landmarks::BodyFrameMemo memo = kept.memo();
  const auto first = landmarks::detectLandmarks(scan, {}, {}, {}, nullptr, &memo);
  ASSERT_TRUE(first) << first.error().message;
  EXPECT_EQ(kept.keeps, 1) << "found, then kept";
  ASSERT_TRUE(kept.bytes);
  expectSameLandmarks(first->result, fresh->result);

  // Taken back: not found again (nothing kept), the same landmarks, also with an override on top.
  const auto again = landmarks::detectLandmarks(scan, {}, {}, {}, nullptr, &memo);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(kept.keeps, 1) << "the kept frame was used";
  expectSameLandmarks(again->result, fresh->result);
  LandmarkOverrides moved;
  moved.positionsMm[LandmarkId::P8] =
      fresh->result.landmarks.at(LandmarkId::P8).positionMm + Eigen::Vector3d(0, 0, 8.0);
  const auto overriddenFresh = landmarks::detectLandmarks(scan, {}, moved);
  const auto overriddenKept = landmarks::detectLandmarks(scan, {}, moved, {}, nullptr, &memo);
  ASSERT_TRUE(overriddenFresh && overriddenKept);
  EXPECT_EQ(kept.keeps, 1);
  expectSameLandmarks(overriddenKept->result, overriddenFresh->result);

  // A damaged copy is not used: the frame is found again and kept anew.
  const std::string good = *kept.bytes;
  kept.bytes = good.substr(0, good.size() - 9);
  const auto truncated = landmarks::detectLandmarks(scan, {}, {}, {}, nullptr, &memo);
  ASSERT_TRUE(truncated);
  EXPECT_EQ(kept.keeps, 2) << "truncated bytes were used";
  expectSameLandmarks(truncated->result, fresh->result);

  // Nor is the frame of another scan (its surface sample is not this scan's).
  const Mesh other = sample("subject_a.ply");
  kept.bytes = good;
  const auto onOther = landmarks::detectLandmarks(other, {}, {}, {}, nullptr, &memo);
  ASSERT_TRUE(onOther) << onOther.error().message;
  EXPECT_EQ(kept.keeps, 3) << "subject_b's frame was used for subject_a";
  const auto otherFresh = landmarks::detectLandmarks(other);
  ASSERT_TRUE(otherFresh);
  expectSameLandmarks(onOther->result, otherFresh->result);
}

}  // namespace
}  // namespace exofit
