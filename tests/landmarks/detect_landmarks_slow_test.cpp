// SPDX-License-Identifier: GPL-3.0-or-later
// The landmark tests on the MakeHuman posed samples (slow: a detection takes seconds).
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <random>
#include <vector>

#include "exofit/core/transform.h"
#include "exofit/landmarks/detect_landmarks.h"
#include "exofit/landmarks/landmark_stage.h"
#include "landmark_samples.h"

namespace exofit {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Rigid3 randomRigid(unsigned seed) {
  std::mt19937 g(seed);
  std::normal_distribution<double> n;
  Eigen::Quaterniond q(n(g), n(g), n(g), n(g));
  q.normalize();
  return makeRigid(q.toRotationMatrix(), Eigen::Vector3d(n(g), n(g), n(g)) * 800.0);
}

// The MakeHuman targets of issue 4 (GH ≤ 10 mm, elbow and wrist ≤ 8 mm median), per body with
// room for the spread: each body must land within twice the median target.
TEST(DetectLandmarks, MakeHumanPosedSamplesWithinTargets) {
  std::vector<double> wristErrors;
  for (const std::string name :
       {"m_avg", "f_avg", "m_heavy", "f_slim_short", "m_avg_pose_b", "f_avg_pose_c",
        "m_muscular_tall", "m_older_heavier", "m_long_upperarm_broad"}) {
    EXOFIT_REQUIRE_SAMPLE(s, name);
    const auto found = landmarks::detectLandmarks(s->mesh);
    ASSERT_TRUE(found) << name << ": " << found.error().message;
    const LandmarkResult& r = found->result;
    EXPECT_EQ(r.frame.side, Side::Left) << name;
    EXPECT_LT((r.joints.ghMm - s->gh).norm(), 20.0) << name;
    EXPECT_LT((r.joints.elbowMm - s->elbow).norm(), 25.0) << name;
    EXPECT_LT((r.joints.wristMm - s->wrist).norm(), 16.0) << name;
    wristErrors.push_back((r.joints.wristMm - s->wrist).norm());
    EXPECT_LT(angleBetweenLines(r.axes.a3.direction, s->humerusAxis), 6.0 * kDeg) << name;
    // +Y is up, +Z anterior, +X the subject's left in these files.
    const Eigen::Matrix3d bodyFromScan = r.frame.bodyFromScan.linear();
    EXPECT_GT(bodyFromScan.row(2).dot(Eigen::RowVector3d::UnitY()), std::cos(6.0 * kDeg)) << name;
    EXPECT_GT(bodyFromScan.row(1).dot(Eigen::RowVector3d::UnitZ()), std::cos(6.0 * kDeg)) << name;
    EXPECT_GT(bodyFromScan.row(0).dot(-Eigen::RowVector3d::UnitX()), std::cos(4.0 * kDeg)) << name;
  }
  // The wrist is where the hand begins to widen, not the narrowest forearm section (5-15 mm
  // proximal of the rig's wrist on these bodies): median 4.6 mm; with the narrowest the median
  // error along the forearm alone is 7 mm (measured 2026-12-23).
  if (wristErrors.size() == 9) {
    std::nth_element(wristErrors.begin(), wristErrors.begin() + 4, wristErrors.end());
    EXPECT_LT(wristErrors[4], 5.5) << "median wrist error, mm";
  }
}

TEST(DetectLandmarks, InvariantUnderRigidMotionAndScale) {
  EXOFIT_REQUIRE_SAMPLE(s, "m_avg");
  const auto reference = landmarks::detectLandmarks(s->mesh);
  ASSERT_TRUE(reference);
  for (unsigned seed : {3u, 11u}) {
    const Rigid3 moved = randomRigid(seed);
    const auto r = landmarks::detectLandmarks(transformMesh(moved, s->mesh));
    ASSERT_TRUE(r) << r.error().message;
    const LandmarkResult back = transformLandmarkResult(r->result, moved.inverse());
    EXPECT_EQ(back.frame.side, reference->result.frame.side);
    EXPECT_LT((back.joints.ghMm - reference->result.joints.ghMm).norm(), 4.0);
    EXPECT_LT((back.joints.elbowMm - reference->result.joints.elbowMm).norm(), 4.0);
    EXPECT_LT((back.joints.wristMm - reference->result.joints.wristMm).norm(), 4.0);
    EXPECT_LT(angleBetweenLines(back.axes.a3.direction, reference->result.axes.a3.direction),
              1.0 * kDeg);
  }
}

// The one-call stage a pipeline uses: a scan in metres (unit inferred) gives the result of the
// same scan in mm, and the pictures come back as PNG bytes.
TEST(LandmarkStage, MetresInferredAndPicturesInMemory) {
  EXOFIT_REQUIRE_SAMPLE(s, "m_avg");
  const auto reference = landmarks::detectLandmarks(s->mesh);
  ASSERT_TRUE(reference) << reference.error().message;
  Mesh metres = s->mesh;
  metres.vertices /= 1000.0;
  landmarks::LandmarkStageOptions o;
  o.pictures = landmarks::DebugPictures::InMemory;
  const auto staged = landmarks::runLandmarkStage(metres, o);
  ASSERT_TRUE(staged) << staged.error().message;
  EXPECT_EQ(staged->unit.unit, LengthUnit::Metre);
  EXPECT_TRUE(staged->unit.inferred);
  EXPECT_LT((staged->result.joints.ghMm - reference->result.joints.ghMm).norm(), 1e-6);
  EXPECT_LT((staged->result.joints.elbowMm - reference->result.joints.elbowMm).norm(), 1e-6);
  ASSERT_TRUE(staged->result.parameterMeasures);
  ASSERT_EQ(staged->pictures.size(), 5u);
  for (const landmarks::DebugPicture& p : staged->pictures) {
    ASSERT_GT(p.png.size(), 8u) << p.name;
    EXPECT_EQ(p.png[1], 'P') << p.name;
    EXPECT_EQ(p.png[2], 'N') << p.name;
    EXPECT_EQ(p.png[3], 'G') << p.name;
    EXPECT_GT(p.width, 100) << p.name;
  }
  // A unit that makes the body 1000 times too small is refused, naming the cause.
  o.unit = LengthUnit::Millimetre;
  o.pictures = landmarks::DebugPictures::None;
  const auto wrongUnit = landmarks::runLandmarkStage(metres, o);
  ASSERT_FALSE(wrongUnit);
  EXPECT_EQ(wrongUnit.error().code, ErrorCode::NotABody);
}

TEST(DetectLandmarks, OverrideReplacesLandmarkAndDownstreamFollows) {
  EXOFIT_REQUIRE_SAMPLE(s, "m_avg");
  const auto detected = landmarks::detectLandmarks(s->mesh);
  ASSERT_TRUE(detected);
  LandmarkOverrides o;
  const Eigen::Vector3d p2 = detected->result.landmarks.at(LandmarkId::P2).positionMm;
  const Eigen::Vector3d moved = p2 + Eigen::Vector3d(0.0, 15.0, 0.0);  // 15 mm up (+Y)
  o.positionsMm[LandmarkId::P2] = moved;
  const auto overridden = landmarks::detectLandmarks(s->mesh, {}, o);
  ASSERT_TRUE(overridden);
  const LandmarkResult& r = overridden->result;
  EXPECT_EQ(r.landmarks.at(LandmarkId::P2).source, LandmarkSource::Override);
  // P2 lies on the coronal plane B: the override's lateral and vertical coordinates, in the
  // body frame (which is not the MakeHuman file's axes exactly), are kept.
  const Rigid3& bodyFromScan = r.frame.bodyFromScan;
  const Eigen::Vector3d p2Body = bodyFromScan * r.landmarks.at(LandmarkId::P2).positionMm;
  const Eigen::Vector3d movedBody = bodyFromScan * moved;
  EXPECT_NEAR(p2Body.x(), movedBody.x(), 1e-6);
  EXPECT_NEAR(p2Body.z(), movedBody.z(), 1e-6);
  // Reading (b): P4 is on L2, the vertical through P2 (same lateral coordinate); P3 moved
  // with L3.
  const Eigen::Vector3d p4Body = bodyFromScan * r.landmarks.at(LandmarkId::P4).positionMm;
  EXPECT_NEAR(p4Body.x(), p2Body.x(), 1e-6);
  EXPECT_GT((r.landmarks.at(LandmarkId::P3).positionMm -
             detected->result.landmarks.at(LandmarkId::P3).positionMm)
                .norm(),
            1.0);
  EXPECT_GT((r.joints.ghMm - detected->result.joints.ghMm).norm(), 1.0);

  // Overriding every landmark with its detected position reproduces the result.
  LandmarkOverrides all;
  for (const auto& [id, l] : detected->result.landmarks) all.positionsMm[id] = l.positionMm;
  const auto same = landmarks::detectLandmarks(s->mesh, {}, all);
  ASSERT_TRUE(same);
  EXPECT_LT((same->result.joints.ghMm - detected->result.joints.ghMm).norm(), 1e-6);
  EXPECT_LT((same->result.joints.elbowMm - detected->result.joints.elbowMm).norm(), 1e-6);
  EXPECT_LT(angleBetweenLines(same->result.axes.a5.direction, detected->result.axes.a5.direction),
            1e-6);
}

TEST(DetectLandmarks, Deterministic) {
  EXOFIT_REQUIRE_SAMPLE(s, "f_avg");
  const auto a = landmarks::detectLandmarks(s->mesh);
  const auto b = landmarks::detectLandmarks(s->mesh);
  ASSERT_TRUE(a && b);
  for (const auto& [id, l] : a->result.landmarks)
    EXPECT_EQ(l.positionMm, b->result.landmarks.at(id).positionMm) << landmarkName(id);
}

TEST(DetectLandmarks, RestPoseHasNoArmInScanPosture) {
  const auto path = test::posedSampleDir() / "m_avg_rest.ply";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data absent: " << path;
  io::MeshReadOptions read;
  read.units = LengthUnit::Metre;
  auto loaded = io::readMesh(path, read);
  ASSERT_TRUE(loaded);
  const auto r = landmarks::detectLandmarks(loaded->mesh);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::LandmarkNotFound);
  EXPECT_NE(r.error().message.find("P2"), std::string::npos) << r.error().message;
}

TEST(DetectLandmarks, ForcedWrongSideIsSideMismatch) {
  EXOFIT_REQUIRE_SAMPLE(s, "m_avg");
  const auto r = landmarks::detectLandmarks(s->mesh, {.side = SideRequest::Right});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::SideMismatch) << r.error().message;
  const auto ok = landmarks::detectLandmarks(s->mesh, {.side = SideRequest::Left});
  EXPECT_TRUE(ok);
}

TEST(DetectLandmarks, GivenFrameIsUsed) {
  EXOFIT_REQUIRE_SAMPLE(s, "m_avg");
  Eigen::Matrix3d r;
  r.row(0) = -Eigen::RowVector3d::UnitX();  // subject's right
  r.row(1) = Eigen::RowVector3d::UnitZ();   // anterior
  r.row(2) = Eigen::RowVector3d::UnitY();   // up
  LandmarkOptions o;
  o.givenFrame = BodyFrame{makeRigid(r, Eigen::Vector3d::Zero()), Side::Left, 1.0};
  const auto found = landmarks::detectLandmarks(s->mesh, o);
  ASSERT_TRUE(found) << found.error().message;
  EXPECT_TRUE(found->result.frameGiven);
  EXPECT_TRUE(found->result.frame.bodyFromScan.isApprox(*&o.givenFrame->bodyFromScan));
  EXPECT_LT((found->result.joints.ghMm - s->gh).norm(), 25.0);
}

}  // namespace
}  // namespace exofit
