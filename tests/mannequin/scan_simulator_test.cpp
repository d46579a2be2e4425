// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/mannequin/scan_simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include "exofit/core/mesh_validation.h"
#include "implicit_bodies.h"
#include "test_meshes.h"

namespace exofit::mannequin {
namespace {

constexpr double kPi = std::numbers::pi;

// A truth for an analytic body standing upright in its own frame (body frame = mesh frame).
SubjectTruth uprightTruth(const Eigen::Vector3d& scMm, const Eigen::Vector3d& ghMm) {
  SubjectTruth t;
  t.subjectId = "analytic";
  t.side = Side::Right;
  t.joints = {.scMm = scMm, .ghMm = ghMm, .elbowMm = ghMm, .wristMm = ghMm};
  return t;
}

// Options that keep a test fast: coarse sampling, output in the input frame.
ScanSimulatorOptions quickOptions() {
  ScanSimulatorOptions o;
  o.spacingMm = 3.0;
  o.azimuthStepDeg = 30.0;
  o.helixRiseMm = 200.0;
  o.frame = ScanFrame::Input;
  return o;
}

// Options under which a convex body is seen all round: the path reaches below it and nothing is
// trimmed at its bottom.
ScanSimulatorOptions allRoundOptions(double bodyHeightMm) {
  ScanSimulatorOptions o = quickOptions();
  o.pathExtraBelowMm = 0.5 * bodyHeightMm;
  o.bottomTrimMm = 0.0;
  return o;
}

// Where the ray from a sample's camera through the sample first meets the sphere, as a distance
// along the ray; NaN when it misses.
double sphereRange(const RangeSample& s, const Eigen::Vector3d& centre, double radius) {
  const Eigen::Vector3d d = (s.pointMm - s.originMm).normalized();
  const Eigen::Vector3d o = s.originMm - centre;
  const double b = o.dot(d);
  const double disc = b * b - (o.squaredNorm() - radius * radius);
  return disc < 0 ? std::nan("") : -b - std::sqrt(disc);
}

struct Moments {
  double mean = 0.0;
  double sd = 0.0;
};

Moments moments(const std::vector<double>& values) {
  double sum = 0.0, sum2 = 0.0;
  for (double v : values) sum += v;
  const double mean = sum / double(values.size());
  for (double v : values) sum2 += (v - mean) * (v - mean);
  return {mean, std::sqrt(sum2 / double(values.size()))};
}

// Signed distances of the mesh's vertices to the sphere.
std::vector<double> vertexDeviations(const Mesh& mesh, const Eigen::Vector3d& centre, double r) {
  std::vector<double> d;
  for (Eigen::Index v = 0; v < mesh.vertexCount(); ++v)
    d.push_back((mesh.vertices.row(v).transpose() - centre).norm() - r);
  return d;
}

double medianEdgeLength(const Mesh& mesh) {
  std::vector<double> lengths;
  for (Eigen::Index f = 0; f < mesh.faceCount(); ++f)
    for (int k = 0; k < 3; ++k)
      lengths.push_back(
          (mesh.vertices.row(mesh.faces(f, k)) - mesh.vertices.row(mesh.faces(f, (k + 1) % 3)))
              .norm());
  std::nth_element(lengths.begin(), lengths.begin() + long(lengths.size() / 2), lengths.end());
  return lengths[lengths.size() / 2];
}

class ScanNoise : public ::testing::TestWithParam<std::tuple<double, double>> {};

// The raw samples' error along their rays, measured against the analytic sphere (not against
// the noise the simulator drew), has the requested σ; the reconstruction keeps the correlated
// error (projected on the normal) and averages independent per-sample error away.
TEST_P(ScanNoise, RawSampleErrorAlongTheRayHasTheRequestedSigma) {
  const auto [sigma, correlation] = GetParam();
  const double radius = 120.0;
  const Mesh sphere = test::uvSphere(radius, 240, 480);  // facets within 0.003 mm of the ball
  ScanSimulatorOptions o = allRoundOptions(2 * radius);
  o.noiseMm = sigma;
  o.noiseCorrelationMm = correlation;
  o.keepSamples = KeepSamples::Yes;
  o.seed = 11;
  const auto scan = simulateScan(sphere, uprightTruth({0, 0, 0}, {0, 0, 0}), o);
  ASSERT_TRUE(scan) << scan.error().message;
  std::vector<double> alongRay;
  for (const RangeSample& s : scan->samples) {
    const double range = sphereRange(s, Eigen::Vector3d::Zero(), radius);
    if (!std::isnan(range)) alongRay.push_back((s.pointMm - s.originMm).norm() - range);
  }
  ASSERT_GT(alongRay.size(), 100000u);
  const Moments raw = moments(alongRay);
  EXPECT_NEAR(raw.sd, sigma, 0.1 * sigma) << "σ " << sigma << ", ℓ " << correlation;
  EXPECT_LT(std::abs(raw.mean), 0.1 * sigma);

  const Moments fused = moments(vertexDeviations(scan->mesh, Eigen::Vector3d::Zero(), radius));
  if (correlation > 0) {
    // Along the normal the error shrinks by the mean cosine of incidence of the views.
    EXPECT_GT(fused.sd, 0.45 * sigma);
    EXPECT_LT(fused.sd, 1.0 * sigma);
  } else {
    EXPECT_LT(fused.sd, 0.3 * sigma);
  }
  EXPECT_LT(std::abs(fused.mean), 0.15 * sigma + 0.1);
}

INSTANTIATE_TEST_SUITE_P(SigmaAndCorrelation, ScanNoise,
                         ::testing::Values(std::tuple{1.0, 0.0}, std::tuple{0.5, 5.0},
                                           std::tuple{2.0, 5.0}));

TEST(ScanSimulator, FullyVisibleConvexBodyComesOutClosedAndOnTheSurface) {
  const double radius = 90.0;
  const Mesh sphere = test::uvSphere(radius, 180, 360);
  ScanSimulatorOptions o = allRoundOptions(2 * radius);
  o.noiseMm = 0.0;
  const auto scan = simulateScan(sphere, uprightTruth({0, 0, 0}, {0, 0, 0}), o);
  ASSERT_TRUE(scan) << scan.error().message;
  const ValidationReport v = validateMesh(scan->mesh);
  EXPECT_EQ(v.nonManifoldEdges, 0);
  EXPECT_EQ(v.boundaryEdges, 0) << "a convex body seen from all round has no hole";
  EXPECT_EQ(v.components, 1);
  ASSERT_TRUE(v.volumeMm3);
  const double ball = 4.0 / 3.0 * kPi * radius * radius * radius;
  EXPECT_NEAR(*v.volumeMm3, ball, 0.01 * ball) << "outward-facing and in place";
  const Moments d = moments(vertexDeviations(scan->mesh, Eigen::Vector3d::Zero(), radius));
  // Noise-free, what is left is the fusion's discretisation (3 mm voxels here).
  EXPECT_LT(std::abs(d.mean), 0.1);
  EXPECT_LT(d.sd, 0.2);
}

TEST(ScanSimulator, StandingSubjectsUndersideStaysUnseenAndTheBottomIsTrimmed) {
  // With the default path (no views from below the body) and bottom trim, the lowest surface of
  // a standing body is open, as a real scan of a cut-off torso is.
  const double radius = 90.0;
  const Mesh sphere = test::uvSphere(radius, 180, 360);
  const auto scan = simulateScan(sphere, uprightTruth({0, 0, 0}, {0, 0, 0}), quickOptions());
  ASSERT_TRUE(scan) << scan.error().message;
  const ValidationReport v = validateMesh(scan->mesh);
  EXPECT_EQ(v.nonManifoldEdges, 0);
  ASSERT_GE(v.boundaryLoops.size(), 1u);
  EXPECT_GT(scan->mesh.vertices.col(2).minCoeff(), -radius + 6.0 - 1e-6);
  // The top is seen from above.
  EXPECT_GT(scan->mesh.vertices.col(2).maxCoeff(), radius - 1.0);
}

// A point P of ball A (centre a, radius r) is hidden from every viewpoint that could measure it
// when the cone of acceptable ray directions (half-angle θmax about the normal) lies inside the
// cone of directions blocked by ball B (centre b, radius r): angle(n, b − P) + θmax ≤
// asin(r / |b − P|).
bool provablyOccluded(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      double r, double maxIncidenceRad) {
  const Eigen::Vector3d n = (p - a).normalized();
  const Eigen::Vector3d toB = b - p;
  const double blocked = std::asin(std::min(1.0, r / toB.norm()));
  const double offAxis = std::acos(std::clamp(n.dot(toB.normalized()), -1.0, 1.0));
  return offAxis + maxIncidenceRad <= blocked;
}

TEST(ScanSimulator, TwoNearlyTouchingBallsHideTheirFacingSides) {
  const double r = 80.0, gap = 2.0;
  const Eigen::Vector3d a(-(r + gap / 2), 0, 0), b(r + gap / 2, 0, 0);
  Mesh balls = test::concatenate(test::uvSphere(r, 160, 320), test::uvSphere(r, 160, 320));
  balls.vertices.topRows(balls.vertexCount() / 2).rowwise() += a.transpose();
  balls.vertices.bottomRows(balls.vertexCount() / 2).rowwise() += b.transpose();
  ScanSimulatorOptions o = allRoundOptions(2 * r);
  o.noiseMm = 0.5;
  o.maxIncidenceDeg = 55.0;  // widens the hidden caps beyond the fusion's resolution
  o.keepSamples = KeepSamples::Yes;
  const auto scan = simulateScan(balls, uprightTruth({0, 0, 0}, {0, 0, 0}), o);
  ASSERT_TRUE(scan) << scan.error().message;
  const double maxIncidence = o.maxIncidenceDeg * kPi / 180.0;

  // No raw sample lands in the provably hidden caps (noise moves samples along their rays by a
  // few σ, so look a little outside the caps too: samples within 2 mm of a hidden point).
  auto hiddenNear = [&](const Eigen::Vector3d& q) {
    for (const auto& [own, other] : {std::pair{a, b}, std::pair{b, a}}) {
      const Eigen::Vector3d onBall = own + r * (q - own).normalized();
      if ((onBall - q).norm() < 2.0 && provablyOccluded(onBall, own, other, r, maxIncidence))
        return true;
    }
    return false;
  };
  long long inHidden = 0;
  for (const RangeSample& s : scan->samples) inHidden += hiddenNear(s.pointMm);
  EXPECT_EQ(inHidden, 0);

  // None of the reconstruction's vertices lies in the hidden caps shrunk by two voxels (fusion
  // may bridge the 2 mm gap around them, as a scanner's would).
  const ValidationReport v = validateMesh(scan->mesh);
  EXPECT_EQ(v.nonManifoldEdges, 0);
  const double capAngle = [&] {  // the hidden cap's angular radius, by bisection
    double lo = 0, hi = kPi / 2;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      const Eigen::Vector3d p = a + r * Eigen::Vector3d(std::cos(mid), std::sin(mid), 0);
      (provablyOccluded(p, a, b, r, maxIncidence) ? lo : hi) = mid;
    }
    return lo;
  }();
  ASSERT_GT(capAngle * r, 10.0) << "the geometry of this test hides a cap of at least 1 cm";
  const double shrunk = capAngle - 2 * o.spacingMm / r;
  for (Eigen::Index i = 0; i < scan->mesh.vertexCount(); ++i) {
    const Eigen::Vector3d p = scan->mesh.vertices.row(i).transpose();
    const Eigen::Vector3d own = p.x() < 0 ? a : b;
    const Eigen::Vector3d towardOther = (p.x() < 0 ? b - a : a - b).normalized();
    const double angle = std::acos(std::clamp((p - own).normalized().dot(towardOther), -1.0, 1.0));
    ASSERT_GT(angle, shrunk) << "vertex " << i << " lies in a hidden cap";
  }
  // The far sides are seen.
  EXPECT_LT(scan->mesh.vertices.col(0).minCoeff(), a.x() - r + 1.0);
  EXPECT_GT(scan->mesh.vertices.col(0).maxCoeff(), b.x() + r - 1.0);
}

// A standing "torso" (box) with an "arm" (vertical capsule of radius R) hanging a gap g beside
// its flat side x = 100.
constexpr double kArmRadius = 35.0, kArmGap = 1.0;
Mesh torsoWithHangingArm() {
  const double armX = 100 + kArmGap + kArmRadius;
  const auto body =
      test::unionOf({test::boxDistance({-100, -80, -150}, {100, 80, 150}),
                     test::capsuleDistance({armX, 0, -100}, {armX, 0, 120}, kArmRadius)});
  return test::meshSignedDistance(body, {-110, -90, -160}, {180, 90, 160}, 3.0);
}

// Half-width of the strip of the torso's side hidden behind the arm, in closed form: at height
// well inside the arm, the point (100, y) of the side sees only directions whose horizontal
// projection is within θmax of the normal +x; the arm, a circle of radius R about (100 + g + R, 0)
// in that projection, blocks the directions within asin(R / d) of the direction to its centre.
double hiddenStripHalfWidth(double maxIncidenceRad) {
  const double cx = kArmGap + kArmRadius;
  auto hidden = [&](double y) {
    return std::atan(y / cx) + maxIncidenceRad <= std::asin(kArmRadius / std::hypot(cx, y));
  };
  double lo = 0, hi = kArmRadius;
  for (int i = 0; i < 60; ++i) (hidden(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  return lo;
}

TEST(ScanSimulator, ArmHangingBesideTheTorsoLeavesAHoleBetweenThem) {
  const Mesh body = torsoWithHangingArm();
  ASSERT_TRUE(validateMesh(body).closed);
  ScanSimulatorOptions o = quickOptions();
  o.maxIncidenceDeg = 55.0;
  o.noiseMm = 0.0;  // samples of the side then lie on its plane, those of the arm 1 mm out
  o.keepSamples = KeepSamples::Yes;
  const auto scan = simulateScan(body, uprightTruth({0, 0, 200}, {150, 0, 150}), o);
  ASSERT_TRUE(scan) << scan.error().message;
  const double halfWidth = hiddenStripHalfWidth(o.maxIncidenceDeg * kPi / 180.0);
  ASSERT_GT(halfWidth, 3 * o.spacingMm) << "the geometry hides a strip wider than the voxels";
  // Points of the side (within `depth` of its plane; the arm's surface starts 1 mm out).
  auto inStrip = [&](const Eigen::Vector3d& p, double shrink, double depth) {
    return std::abs(p.x() - 100) < depth && std::abs(p.y()) < halfWidth - shrink &&
           std::abs(p.z()) < 50.0;
  };
  long long hiddenSamples = 0;
  // 1 mm of margin: the meshed arm's chords block slightly less than the analytic cylinder.
  for (const RangeSample& s : scan->samples) hiddenSamples += inStrip(s.pointMm, 1.0, 0.5);
  EXPECT_EQ(hiddenSamples, 0);
  const ValidationReport v = validateMesh(scan->mesh);
  EXPECT_EQ(v.nonManifoldEdges, 0);
  EXPECT_LE(v.components, 2);
  int stripVertices = 0, besideStrip = 0;
  for (Eigen::Index i = 0; i < scan->mesh.vertexCount(); ++i) {
    const Eigen::Vector3d p = scan->mesh.vertices.row(i).transpose();
    stripVertices += inStrip(p, 2 * o.spacingMm, 1.0);
    besideStrip += std::abs(p.x() - 100) < 3.0 && std::abs(p.y()) > halfWidth + 15 &&
                   std::abs(p.y()) < 70 && std::abs(p.z()) < 50.0;
  }
  EXPECT_EQ(stripVertices, 0) << "the side behind the arm is a hole";
  EXPECT_GT(besideStrip, 100) << "the side beside the arm is seen";
  EXPECT_GE(v.boundaryLoops.size(), 2u) << "the bottom rim and the hole behind the arm";
}

TEST(ScanSimulator, OutputEdgeSpacingFollowsTheRequestedSpacing) {
  const Mesh sphere = test::uvSphere(60.0, 120, 240);
  for (double spacing : {1.5, 3.0}) {
    ScanSimulatorOptions o = quickOptions();
    o.spacingMm = spacing;
    o.keepSamples = KeepSamples::Yes;
    const auto scan = simulateScan(sphere, uprightTruth({0, 0, 0}, {0, 0, 0}), o);
    ASSERT_TRUE(scan) << scan.error().message;
    const double median = medianEdgeLength(scan->mesh);
    EXPECT_GT(median, 0.8 * spacing) << spacing;
    EXPECT_LT(median, 1.3 * spacing) << spacing;
    // In one view the samples facing the camera lie one spacing apart (scaled by the range).
    const int view = scan->samples[scan->samples.size() / 2].view;
    std::vector<Eigen::Vector3d> seen;
    for (const RangeSample& s : scan->samples)
      if (s.view == view) seen.push_back(s.pointMm);
    std::vector<double> nearest;
    for (size_t i = 0; i < seen.size(); i += 97) {
      double d = 1e9;
      for (size_t j = 0; j < seen.size(); ++j)
        if (j != i) d = std::min(d, (seen[j] - seen[i]).norm());
      nearest.push_back(d);
    }
    std::nth_element(nearest.begin(), nearest.begin() + long(nearest.size() / 2), nearest.end());
    EXPECT_GT(nearest[nearest.size() / 2], 0.7 * spacing);
    EXPECT_LT(nearest[nearest.size() / 2], 1.6 * spacing);
  }
}

TEST(ScanSimulator, CropsRemoveTheHeadAndTheTorsoBelowTheChestButKeepTheArm) {
  // Torso, a head above it and an arm hanging on the right (+x).
  const auto shape = test::unionOf({test::capsuleDistance({0, 0, -80}, {0, 0, 80}, 60),
                                    test::sphereDistance({0, 0, 180}, 45),
                                    test::capsuleDistance({100, 0, -60}, {100, 0, 80}, 20)});
  const Mesh body = test::meshSignedDistance(shape, {-70, -70, -150}, {130, 70, 230}, 3.0);
  const SubjectTruth truth = uprightTruth({20, 25, 120}, {85, 0, 100});
  ScanSimulatorOptions o = quickOptions();
  o.crop = {CropRegion::Head, CropRegion::BelowChest};
  o.headCropAboveScMm = 30.0;
  o.chestCropBelowScMm = 100.0;
  const auto scan = simulateScan(body, truth, o);
  ASSERT_TRUE(scan) << scan.error().message;
  const double headPlane = 120 + o.headCropAboveScMm, chestPlane = 120 - o.chestCropBelowScMm;
  EXPECT_LE(scan->mesh.vertices.col(2).maxCoeff(), headPlane);
  double armLowest = 1e9;
  for (Eigen::Index i = 0; i < scan->mesh.vertexCount(); ++i) {
    const Eigen::Vector3d p = scan->mesh.vertices.row(i).transpose();
    if (p.z() < chestPlane) {
      EXPECT_GE(p.x(), 85.0) << "only the scanned arm reaches below the chest plane";
      armLowest = std::min(armLowest, p.z());
    }
  }
  EXPECT_LT(armLowest, -60.0) << "the arm is kept";
  EXPECT_GT(scan->report.croppedFaces, 0);
  EXPECT_EQ(validateMesh(scan->mesh).nonManifoldEdges, 0);

  // The same crop for a left arm keeps the −x side instead.
  SubjectTruth left = truth;
  left.side = Side::Left;
  Mesh mirrored = body;
  mirrored.vertices.col(0) *= -1.0;
  mirrored.faces.col(1).swap(mirrored.faces.col(2));
  left.joints.ghMm.x() *= -1.0;
  const auto leftScan = simulateScan(mirrored, left, o);
  ASSERT_TRUE(leftScan) << leftScan.error().message;
  for (Eigen::Index i = 0; i < leftScan->mesh.vertexCount(); ++i)
    if (leftScan->mesh.vertices(i, 2) < chestPlane) {
      EXPECT_LE(leftScan->mesh.vertices(i, 0), -85.0);
    }
}

// The share of `body`'s vertices on the distal half of the forearm (elbow → wrist, within
// 10 mm of its surface of radius `radius`) that have a scan vertex within 3 mm.
double distalForearmCoverage(const Mesh& body, const Mesh& scan, const Eigen::Vector3d& elbow,
                             const Eigen::Vector3d& wrist, double radius) {
  const Eigen::Vector3d axis = (wrist - elbow).normalized();
  const double length = (wrist - elbow).norm();
  auto onDistalHalf = [&](const Eigen::Vector3d& p, double margin) {
    const double t = (p - elbow).dot(axis);
    const double rho = ((p - elbow) - t * axis).norm();
    return t > 0.5 * length - margin && t < length + margin && std::abs(rho - radius) < 10.0;
  };
  std::vector<Eigen::Vector3d> near;
  for (Eigen::Index i = 0; i < scan.vertexCount(); ++i)
    if (onDistalHalf(scan.vertices.row(i).transpose(), 5.0))
      near.push_back(scan.vertices.row(i).transpose());
  int seen = 0, all = 0;
  for (Eigen::Index i = 0; i < body.vertexCount(); ++i) {
    const Eigen::Vector3d p = body.vertices.row(i).transpose();
    if (!onDistalHalf(p, 0.0)) continue;
    ++all;
    seen += std::any_of(near.begin(), near.end(),
                        [&](const Eigen::Vector3d& q) { return (q - p).norm() < 3.0; });
  }
  return all ? double(seen) / all : 0.0;
}

// A forearm held forward, as in the protocol's pose, is scanned all round its distal half by
// the rings of views round it (--arm-ring-step); the sweeps round the body alone see it only
// from in front, nearer than the scanner's minimum range, and from the side, outside the field
// of view.
TEST(ScanSimulator, TheArmPassSeesTheDistalForearmAllRound) {
  const Eigen::Vector3d gh(170, 0, 120), elbow(180, -20, -130), wrist(180, -300, -130);
  const Eigen::Vector3d hand(180, -400, -130);
  const auto shape = test::unionOf(
      {test::capsuleDistance({0, 0, -200}, {0, 0, 150}, 120), test::capsuleDistance(gh, elbow, 40),
       test::capsuleDistance(elbow, wrist, 30), test::capsuleDistance(wrist, hand, 25)});
  const Mesh body = test::meshSignedDistance(shape, {-130, -440, -330}, {230, 130, 280}, 3.0);
  SubjectTruth truth = uprightTruth({30, -60, 140}, gh);
  truth.joints.elbowMm = elbow;
  truth.joints.wristMm = wrist;
  ScanSimulatorOptions o = quickOptions();
  o.noiseMm = 0.5;
  o.armRingStepMm = 100.0;
  const auto withRings = simulateScan(body, truth, o);
  ASSERT_TRUE(withRings) << withRings.error().message;
  o.armRingStepMm = 0.0;
  const auto sweepsOnly = simulateScan(body, truth, o);
  ASSERT_TRUE(sweepsOnly) << sweepsOnly.error().message;
  EXPECT_GT(withRings->report.views, sweepsOnly->report.views);
  const double full = distalForearmCoverage(body, withRings->mesh, elbow, wrist, 30.0);
  const double sweeps = distalForearmCoverage(body, sweepsOnly->mesh, elbow, wrist, 30.0);
  // Measured: 100 % with the rings (255 views), 86.7 % with the sweeps alone (147 views).
  EXPECT_GE(full, 0.98);
  EXPECT_LT(sweeps, 0.92) << "the sweeps alone should miss part of a forearm held forward";
}

}  // namespace
}  // namespace exofit::mannequin
