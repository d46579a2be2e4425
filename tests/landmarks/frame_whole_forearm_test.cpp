// SPDX-License-Identifier: GPL-3.0-or-later
// The body frame of a scan whose forearm and hand were scanned whole (slow: a mannequin, a
// simulated scan and a detection).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "exofit/landmarks/detect_landmarks.h"
#include "exofit/mannequin/anthropometry.h"
#include "exofit/mannequin/mannequin.h"
#include "exofit/mannequin/scan_simulator.h"

namespace exofit {
namespace {

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

double lineAngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) / kRadiansPerDegree;
}

// Virtual subject 22 of the accuracy study (docs/accuracy.md): a male_p50 mannequin, left arm at
// 39° abduction, 80° elbow flexion, 7° internal rotation, scanned with rings of views round the
// forearm. The whole scan's least-variance normal direction, forearm and hand included, was
// 9.8° off the vertical and the GH centre 48 mm off; the vertical is now taken again from the
// trunk's surface alone (docs/landmarks.md, step 1).
TEST(DetectLandmarks, AForearmScannedWholeDoesNotTiltTheBodyFrame) {
  mannequin::MannequinOptions o;
  o.body = *mannequin::presetAnthropometry("male_p50");
  o.side = Side::Left;
  o.pose.abductionRad = 39.0 * kRadiansPerDegree;
  o.pose.elbowFlexionRad = 80.0 * kRadiansPerDegree;
  o.pose.internalRotationRad = 7.0 * kRadiansPerDegree;
  o.resolutionMm = 2.0;
  o.seed = 23;
  const auto body = mannequin::makeMannequin(o);
  ASSERT_TRUE(body) << body.error().message;
  mannequin::ScanSimulatorOptions sim;
  sim.spacingMm = 3.0;
  sim.noiseMm = 1.0;
  sim.armRingStepMm = 100.0;
  sim.seed = 1022;
  const auto scan = mannequin::simulateScan(body->mesh, body->truth, sim);
  ASSERT_TRUE(scan) << scan.error().message;
  const auto found = landmarks::detectLandmarks(scan->mesh);
  ASSERT_TRUE(found) << found.error().message;
  const Eigen::Matrix3d detected = found->result.frame.bodyFromScan.linear();
  const Eigen::Matrix3d truth = scan->truth.bodyFromMesh.linear();
  EXPECT_LT(lineAngleDeg(detected.row(2).transpose(), truth.row(2).transpose()), 4.0) << "vertical";
  EXPECT_LT(lineAngleDeg(detected.row(0).transpose(), truth.row(0).transpose()), 4.0) << "lateral";
  EXPECT_LT((found->result.joints.ghMm - scan->truth.joints.ghMm).norm(), 35.0);
}

}  // namespace
}  // namespace exofit
