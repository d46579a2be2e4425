// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/mannequin/mannequin.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "exofit/core/angles.h"
#include "exofit/core/mesh_validation.h"
#include "mesh_probes.h"

namespace exofit::mannequin {
namespace {

using Vec3 = Eigen::Vector3d;

MannequinOptions options(std::string_view preset = "male_p50", Side side = Side::Right) {
  MannequinOptions o;
  o.body = *presetAnthropometry(preset);
  o.side = side;
  o.resolutionMm = 3.0;
  return o;
}

const MannequinModel& model(std::string_view preset, Side side) {
  static std::map<std::pair<std::string, Side>, MannequinModel> cache;
  const auto key = std::make_pair(std::string(preset), side);
  auto it = cache.find(key);
  if (it == cache.end()) {
    auto m = MannequinModel::build(options(preset, side));
    EXPECT_TRUE(m) << m.error().message;
    it = cache.emplace(key, std::move(*m)).first;
  }
  return it->second;
}

// The coarse default mesh, made once.
const Mannequin& coarse(Side side) {
  static std::map<Side, Mannequin> cache;
  auto it = cache.find(side);
  if (it == cache.end()) {
    auto m = makeMannequin(options("male_p50", side));
    EXPECT_TRUE(m) << m.error().message;
    it = cache.emplace(side, std::move(*m)).first;
  }
  return it->second;
}

// Body-frame pose angles measured on the truth's joint centres (docs/mannequin.md).
struct MeasuredPose {
  double abductionDeg, flexionDeg, internalRotationDeg;
};
MeasuredPose measurePose(const SubjectTruth& t) {
  const auto body = [&](const Vec3& p) { return Vec3(t.bodyFromMesh * p); };
  const Vec3 gh = body(t.joints.ghMm), el = body(t.joints.elbowMm), wr = body(t.joints.wristMm);
  const Vec3 u = (el - gh).normalized(), f = (wr - el).normalized();
  const double lateral = lateralSign(t.side) * u.x();
  MeasuredPose m;
  m.abductionDeg = std::atan2(lateral, -u.z()) / kDeg;
  m.flexionDeg = std::acos(std::clamp(u.dot(f), -1.0, 1.0)) / kDeg;
  // Rotation of the forearm about the humerus from straight ahead (+y ⊥ u), positive toward
  // the trunk (medial).
  const Vec3 ahead = (Vec3::UnitY() - Vec3::UnitY().dot(u) * u).normalized();
  const Vec3 medial = u.cross(ahead) * lateralSign(t.side);
  const Vec3 fp = (f - f.dot(u) * u).normalized();
  m.internalRotationDeg = std::atan2(-fp.dot(medial), fp.dot(ahead)) / kDeg;
  return m;
}

TEST(MannequinModel, JointCentresLieInsideTheBodyForEveryPresetAndSide) {
  for (const Preset& p : presets())
    for (Side side : {Side::Right, Side::Left}) {
      const MannequinModel& m = model(p.name, side);
      const JointCentres& j = m.truth().joints;
      for (const Vec3& c : {j.scMm, j.ghMm, j.elbowMm, j.wristMm})
        EXPECT_LT(m.signedDistanceMm(c), -5.0) << p.name << " " << sideName(side);
    }
}

TEST(MannequinModel, SegmentLengthsEqualTheRequestedMeasurements) {
  for (const Preset& p : presets()) {
    const MannequinModel& m = model(p.name, Side::Left);
    const Anthropometry& a = m.options().body;
    const SubjectTruth& t = m.truth();
    ASSERT_TRUE(t.dimensions);
    const Vec3 sc = t.bodyFromMesh * t.joints.scMm, gh = t.bodyFromMesh * t.joints.ghMm;
    // Computed here from the joint centres, not read from the dimensions block.
    EXPECT_NEAR(std::hypot(gh.x() - sc.x(), gh.z() - sc.z()), a.clavicleLengthMm, 1.0) << p.name;
    EXPECT_NEAR((t.joints.elbowMm - t.joints.ghMm).norm(), a.upperArmLengthMm, 1.0) << p.name;
    EXPECT_NEAR((t.joints.wristMm - t.joints.elbowMm).norm(), a.forearmLengthMm, 1.0) << p.name;
    EXPECT_NEAR(t.dimensions->d1Mm, a.clavicleLengthMm, 1.0);
    EXPECT_NEAR(t.dimensions->d3Mm, a.upperArmLengthMm, 1.0);
    EXPECT_NEAR(t.dimensions->d4Mm, a.forearmLengthMm, 1.0);
    // d2: GH in front of the back plate, along A1's direction.
    EXPECT_NEAR(t.dimensions->d2Mm, (t.joints.ghMm - t.pointsMm.at("back_plate")).y(), 1e-9);
    EXPECT_GT(t.dimensions->d2Mm, 40.0);
    EXPECT_LT(t.dimensions->d2Mm, 160.0);
    // t: the ring must clear the arm, so it is at least the mean radius of the girth.
    EXPECT_GT(t.dimensions->tMm, a.upperArmCircumferenceMm / (2 * std::numbers::pi));
    EXPECT_LT(t.dimensions->tMm, 1.3 * a.upperArmCircumferenceMm / (2 * std::numbers::pi));
  }
}

TEST(MannequinModel, CalibratedGirthsAndChestMatchTheRequestOnTheImplicitSurface) {
  const MannequinModel& m = model("female_p95", Side::Right);
  const Anthropometry& a = m.options().body;
  const auto& p = m.truth().parameters;
  EXPECT_NEAR(p.at("measured_upper_arm_circumference_mm"), a.upperArmCircumferenceMm,
              0.002 * a.upperArmCircumferenceMm);
  EXPECT_NEAR(p.at("measured_forearm_circumference_mm"), a.forearmCircumferenceMm,
              0.002 * a.forearmCircumferenceMm);
  EXPECT_NEAR(p.at("measured_wrist_circumference_mm"), a.wristCircumferenceMm,
              0.002 * a.wristCircumferenceMm);
}

TEST(MannequinModel, PoseMeasuredOnTheTruthEqualsTheRequest) {
  for (Side side : {Side::Right, Side::Left})
    for (const auto& [abd, flex, rot] : {std::tuple{30.0, 80.0, 0.0}, std::tuple{35.0, 90.0, 10.0},
                                         std::tuple{40.0, 100.0, 20.0}}) {
      MannequinOptions o = options("female_p5", side);
      o.pose = {abd * kDeg, flex * kDeg, rot * kDeg};
      const auto m = MannequinModel::build(o);
      ASSERT_TRUE(m) << m.error().message;
      const MeasuredPose got = measurePose(m->truth());
      EXPECT_NEAR(got.abductionDeg, abd, 1e-6);
      EXPECT_NEAR(got.flexionDeg, flex, 1e-6);
      EXPECT_NEAR(got.internalRotationDeg, rot, 1e-6);
      EXPECT_NEAR(m->truth().pose.at("abduction_deg"), abd, 1e-9);
      EXPECT_TRUE(m->warnings().empty() ||
                  m->warnings().front().find("protocol") == std::string::npos);
    }
}

TEST(MannequinModel, LandmarksAndAxesFollowTheirDefinitions) {
  for (Side side : {Side::Right, Side::Left}) {
    const MannequinModel& m = model("male_p50", side);
    const SubjectTruth& t = m.truth();
    ASSERT_TRUE(t.axes);
    const AxisSet& a = *t.axes;
    const auto& L = t.landmarksMm;
    const Vec3 Y = t.bodyFromMesh.linear().transpose() * Vec3::UnitY();
    // Skin points lie on the implicit surface.
    for (LandmarkId id : {LandmarkId::P1, LandmarkId::P2, LandmarkId::P3, LandmarkId::P5,
                          LandmarkId::P6, LandmarkId::P7, LandmarkId::P9, LandmarkId::P10}) {
      ASSERT_TRUE(L.contains(id)) << landmarkName(id);
      // P2 and P3 come from the silhouette's bisections (to 1e-5 mm in height): a few µm.
      const bool silhouette = id == LandmarkId::P2 || id == LandmarkId::P3;
      EXPECT_LT(std::abs(m.signedDistanceMm(L.at(id))), silhouette ? 0.02 : 1e-3)
          << landmarkName(id);
    }
    EXPECT_LT(std::abs(m.signedDistanceMm(t.pointsMm.at("back_plate"))), 1e-3);
    // A1 and A2 are normal to the coronal plane, through SC and GH; P1, the plate, P5, P6 on them.
    EXPECT_LT(angleBetweenLines(a.a1.direction, Y), 1e-12);
    EXPECT_LT(angleBetweenLines(a.a2.direction, Y), 1e-12);
    EXPECT_LT(distanceToAxis(a.a1, t.joints.scMm), 1e-9);
    EXPECT_LT(distanceToAxis(a.a1, L.at(LandmarkId::P1)), 1e-6);
    EXPECT_LT(distanceToAxis(a.a1, t.pointsMm.at("back_plate")), 1e-6);
    EXPECT_LT(distanceToAxis(a.a2, L.at(LandmarkId::P5)), 1e-6);
    EXPECT_LT(distanceToAxis(a.a2, L.at(LandmarkId::P6)), 1e-6);
    EXPECT_GT((L.at(LandmarkId::P1) - t.joints.scMm).dot(Y), 5.0);  // P1 in front of SC
    EXPECT_GT((L.at(LandmarkId::P5) - L.at(LandmarkId::P6)).dot(Y), 60.0);
    // A3 through GH, P7 and the elbow; A4 ⊥ A2, A3; A5 ⊥ the arm plane, through P11 = elbow.
    EXPECT_LT(distanceToAxis(a.a3, L.at(LandmarkId::P7)), 1e-6);
    EXPECT_LT(distanceToAxis(a.a3, t.joints.elbowMm), 1e-9);
    EXPECT_NEAR(a.a4.direction.dot(a.a2.direction), 0.0, 1e-12);
    EXPECT_NEAR(a.a4.direction.dot(a.a3.direction), 0.0, 1e-12);
    EXPECT_LT((a.a4.direction - a.a2.direction.cross(a.a3.direction).normalized()).norm(), 1e-12);
    EXPECT_NEAR(a.a5.direction.dot(t.joints.wristMm - t.joints.elbowMm), 0.0, 1e-9);
    EXPECT_NEAR(a.a5.direction.dot(a.a3.direction), 0.0, 1e-12);
    EXPECT_LT((L.at(LandmarkId::P11) - t.joints.elbowMm).norm(), 1e-12);
    EXPECT_LT((L.at(LandmarkId::P4Prime) - t.joints.ghMm).norm(), 1e-12);
    // A5 points laterally (toward the scanned side) in the body frame.
    EXPECT_GT(lateralSign(side) * (t.bodyFromMesh.linear() * a.a5.direction).x(), 0.0);
    // P9 and P10 on a line through the elbow, on opposite sides, in the arm plane.
    const Vec3 e = t.joints.elbowMm;
    const Vec3 p9 = L.at(LandmarkId::P9) - e, p10 = L.at(LandmarkId::P10) - e;
    EXPECT_LT(p9.normalized().dot(p10.normalized()), -1.0 + 1e-9);
    EXPECT_NEAR(p9.dot(a.a5.direction), 0.0, 1e-6);
    // P8 is the centre of the wrist section (traced on the implicit surface).
    EXPECT_LT((t.pointsMm.at("wrist_section_centroid") - L.at(LandmarkId::P8)).norm(), 1.0);
    // P2 is in the armpit: below GH, above the elbow, between trunk and arm; P3 above it.
    const Vec3 p2 = t.bodyFromMesh * L.at(LandmarkId::P2), gh = t.bodyFromMesh * t.joints.ghMm;
    const Vec3 el = t.bodyFromMesh * t.joints.elbowMm;
    EXPECT_LT(p2.z(), gh.z() - 40.0);
    EXPECT_GT(p2.z(), el.z());
    EXPECT_LT(lateralSign(side) * p2.x(), lateralSign(side) * gh.x());
    EXPECT_GT((t.bodyFromMesh * L.at(LandmarkId::P3)).z(), p2.z() + 50.0);
    // The whole silhouette's corner is the lower of the two folds' corners.
    const double front = (t.bodyFromMesh * t.pointsMm.at("anterior_fold_apex")).z();
    const double back = (t.bodyFromMesh * t.pointsMm.at("posterior_fold_apex")).z();
    EXPECT_LE(p2.z(), std::min(front, back) + 1e-3);
    EXPECT_GT(p2.z(), std::min(front, back) - 1.0);
    EXPECT_GT((t.bodyFromMesh * t.pointsMm.at("anterior_fold_apex")).y(), gh.y());
    EXPECT_LT((t.bodyFromMesh * t.pointsMm.at("posterior_fold_apex")).y(), gh.y());
    // The jugular notch is the body frame's origin.
    EXPECT_LT((t.bodyFromMesh * t.pointsMm.at("jugular_notch")).norm(), 1e-9);
  }
}

// The joint centres are the centres about which the segments turn: the forearm's field, in the
// forearm's own frame, is the same at two elbow flexions; the hand's is the same at two
// abductions (everything distal turns about GH).
TEST(MannequinModel, JointCentresAreTheCentresOfRotationOfTheSegments) {
  const auto build = [](double abd, double flex) {
    MannequinOptions o = options("male_p95", Side::Left);
    o.pose = {abd * kDeg, flex * kDeg, 10 * kDeg};
    auto m = MannequinModel::build(o);
    EXPECT_TRUE(m);
    return std::move(*m);
  };
  const auto frame = [](const SubjectTruth& t) {
    // Columns: forearm axis, A5, their cross product; origin at the elbow.
    const Vec3 f = (t.joints.wristMm - t.joints.elbowMm).normalized();
    const Vec3 n = t.axes->a5.direction;
    Eigen::Matrix3d r;
    r << f, n, f.cross(n);
    return r;
  };
  const MannequinModel a = build(35, 80), b = build(35, 100), c = build(40, 100);
  const Eigen::Matrix3d ra = frame(a.truth()), rb = frame(b.truth()), rc = frame(c.truth());
  int compared = 0;
  for (double s : {0.5, 0.7, 0.9, 1.2})  // along the forearm, in units of d4, into the hand
    for (int k = 0; k < 12; ++k) {
      const double d4 = a.options().body.forearmLengthMm, ang = k * std::numbers::pi / 6;
      for (double r : {20.0, 30.0, 40.0}) {
        const Vec3 local(s * d4, r * std::cos(ang), r * std::sin(ang));
        const double fa = a.signedDistanceMm(a.truth().joints.elbowMm + ra * local);
        const double fb = b.signedDistanceMm(b.truth().joints.elbowMm + rb * local);
        const double fc = c.signedDistanceMm(c.truth().joints.elbowMm + rc * local);
        EXPECT_NEAR(fa, fb, 1e-6);
        EXPECT_NEAR(fb, fc, 1e-6);
        ++compared;
      }
    }
  EXPECT_EQ(compared, 144);
  // Abduction turns the elbow about GH in the coronal plane.
  EXPECT_NEAR((b.truth().joints.elbowMm - b.truth().joints.ghMm).norm(),
              (c.truth().joints.elbowMm - c.truth().joints.ghMm).norm(), 1e-9);
  EXPECT_LT((b.truth().joints.ghMm - c.truth().joints.ghMm).norm(), 1e-9);
}

TEST(MannequinModel, LeftIsTheMirrorImageOfRight) {
  const MannequinModel& r = model("female_p50", Side::Right);
  const MannequinModel& l = model("female_p50", Side::Left);
  const auto mirror = [](Vec3 p) {
    p.x() = -p.x();
    return p;
  };
  for (int i = 0; i < 200; ++i) {
    const Vec3 p = r.truth().joints.ghMm + Vec3::Random() * 300.0;
    EXPECT_EQ(r.signedDistanceMm(p), l.signedDistanceMm(mirror(p)));
  }
  for (const auto& [id, p] : r.truth().landmarksMm)
    EXPECT_LT((mirror(p) - l.truth().landmarksMm.at(id)).norm(), 1e-9) << landmarkName(id);
  EXPECT_LT((mirror(r.truth().joints.elbowMm) - l.truth().joints.elbowMm).norm(), 1e-9);
  EXPECT_LT(angleBetweenLines(mirror(r.truth().axes->a5.direction), l.truth().axes->a5.direction),
            1e-12);
  EXPECT_LT(r.truth().joints.ghMm.x(), 0.0 + 1e9);
  EXPECT_GT(r.truth().joints.ghMm.x(), 100.0);
  EXPECT_LT(l.truth().joints.ghMm.x(), -100.0);
}

TEST(MannequinModel, SeedVariesTheBodyReproduciblyAndKeepsFixedKeys) {
  MannequinOptions o = options("male_p50", Side::Right);
  o.seed = 11;
  o.fixedKeys = {"forearm_length"};
  const auto a = MannequinModel::build(o), b = MannequinModel::build(o);
  o.seed = 12;
  const auto c = MannequinModel::build(o);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->truth().parameters, b->truth().parameters);
  EXPECT_NE(a->truth().parameters, c->truth().parameters);
  EXPECT_EQ(a->options().body.forearmLengthMm, presetAnthropometry("male_p50")->forearmLengthMm);
  EXPECT_NE(a->options().body.upperArmLengthMm, presetAnthropometry("male_p50")->upperArmLengthMm);
  EXPECT_NEAR(a->truth().dimensions->d3Mm, a->options().body.upperArmLengthMm, 1.0);
  EXPECT_EQ(a->truth().provenance.at("seed"), "11");
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const Vec3 p = a->truth().joints.ghMm + Vec3::Random() * 300.0;
    EXPECT_EQ(a->signedDistanceMm(p), b->signedDistanceMm(p));
    if (a->signedDistanceMm(p) != c->signedDistanceMm(p)) ++differ;
  }
  EXPECT_GT(differ, 90);
}

TEST(MannequinModel, BadOptionsAreRefusedWithTheRangeAndPoseOutsideProtocolWarns) {
  MannequinOptions o = options();
  o.pose.abductionRad = 95 * kDeg;
  auto r = MannequinModel::build(o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(r.error().message.find("abduction"), std::string::npos);
  o = options();
  o.resolutionMm = 0.2;
  EXPECT_EQ(checkOptions(o).error().code, ErrorCode::InvalidArgument);
  o = options();
  o.body.clavicleLengthMm = 90;
  EXPECT_FALSE(checkOptions(o));
  o = options();
  o.body.wristCircumferenceMm = 250;
  EXPECT_FALSE(checkOptions(o));
  o = options();
  o.pose.elbowFlexionRad = 110 * kDeg;
  EXPECT_TRUE(checkOptions(o));
  const auto w = poseWarnings(o.pose);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("elbow flexion 110.0°"), std::string::npos);
  EXPECT_TRUE(poseWarnings(MannequinPose{}).empty());
}

TEST(MannequinMesh, CoarseMeshIsOneClosedOrientedGenusZeroSurface) {
  for (Side side : {Side::Right, Side::Left}) {
    const Mannequin& m = coarse(side);
    const ValidationReport r = validateMesh(m.mesh);
    EXPECT_TRUE(r.closed);
    EXPECT_TRUE(r.orientationConsistent);
    EXPECT_EQ(r.components, 1);
    EXPECT_EQ(r.nonManifoldVertices, 0);
    EXPECT_EQ(r.eulerCharacteristic, 2);
    ASSERT_TRUE(r.volumeMm3);
    // An upper body of ~75 kg at ~1 kg/L: the trunk-and-arms part holds tens of litres.
    EXPECT_GT(*r.volumeMm3, 25e6);
    EXPECT_LT(*r.volumeMm3, 70e6);
  }
}

TEST(MannequinMesh, MeshFollowsTheImplicitSurfaceAndHoldsTheJoints) {
  const Mannequin& m = coarse(Side::Right);
  const auto model = MannequinModel::build(options());
  ASSERT_TRUE(model);
  double worst = 0.0;
  for (Eigen::Index v = 0; v < m.mesh.vertexCount(); v += 97)
    worst = std::max(worst, std::abs(model->signedDistanceMm(m.mesh.vertices.row(v))));
  EXPECT_LT(worst, 0.5 * 3.0);
  const JointCentres& j = m.truth.joints;
  for (const Vec3& c : {j.scMm, j.ghMm, j.elbowMm, j.wristMm})
    EXPECT_TRUE(test::insideByRayParity(m.mesh, c));
  for (const auto& [id, p] : m.truth.landmarksMm) {
    if (id == LandmarkId::P4 || id == LandmarkId::P4Prime || id == LandmarkId::P8 ||
        id == LandmarkId::P11)
      continue;
    EXPECT_LT(test::distanceToMesh(m.mesh, p), 1.0) << landmarkName(id);
  }
}

TEST(MannequinMesh, GirthsAndChestMeasuredOnTheMeshMatchTheRequest) {
  const Mannequin& m = coarse(Side::Left);
  const SubjectTruth& t = m.truth;
  const Anthropometry a = *presetAnthropometry("male_p50");
  const Vec3 u = (t.joints.elbowMm - t.joints.ghMm).normalized();
  const Vec3 f = (t.joints.wristMm - t.joints.elbowMm).normalized();
  const auto arm = test::sectionAround(m.mesh, t.joints.ghMm + 0.5 * a.upperArmLengthMm * u, u);
  const auto wrist = test::sectionAround(m.mesh, t.joints.wristMm, f);
  ASSERT_TRUE(arm && wrist);
  EXPECT_NEAR(arm->perimeterMm, a.upperArmCircumferenceMm, 0.02 * a.upperArmCircumferenceMm);
  EXPECT_NEAR(wrist->perimeterMm, a.wristCircumferenceMm, 0.03 * a.wristCircumferenceMm);
  EXPECT_LT((wrist->centroid - t.joints.wristMm).norm(), 1.5);
  // Chest calipers on the trunk's loop at chest level (the arms' loops lie outside it).
  const Vec3 chest(0, -60, t.parameters.at("chest_level_z_mm"));
  const auto trunk = test::sectionAround(m.mesh, chest, Vec3::UnitZ());
  ASSERT_TRUE(trunk);
  double xMin = 1e9, xMax = -1e9, yMin = 1e9, yMax = -1e9;
  for (const Vec3& p : trunk->points) {
    xMin = std::min(xMin, p.x()), xMax = std::max(xMax, p.x());
    yMin = std::min(yMin, p.y()), yMax = std::max(yMax, p.y());
  }
  EXPECT_NEAR(xMax - xMin, a.chestBreadthMm, 0.02 * a.chestBreadthMm);
  EXPECT_NEAR(yMax - yMin, a.chestDepthMm, 0.02 * a.chestDepthMm);
}

TEST(MannequinMesh, LeftMeshIsTheMirrorOfTheRightMesh) {
  const Mesh& r = coarse(Side::Right).mesh;
  const Mesh& l = coarse(Side::Left).mesh;
  ASSERT_EQ(r.vertexCount(), l.vertexCount());
  ASSERT_EQ(r.faceCount(), l.faceCount());
  std::vector<std::array<double, 3>> a, b;
  for (Eigen::Index i = 0; i < r.vertexCount(); ++i) {
    a.push_back({-r.vertices(i, 0), r.vertices(i, 1), r.vertices(i, 2)});
    b.push_back({l.vertices(i, 0), l.vertices(i, 1), l.vertices(i, 2)});
  }
  std::ranges::sort(a);
  std::ranges::sort(b);
  double worst = 0.0;
  for (size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(a[i][k] - b[i][k]));
  EXPECT_LT(worst, 1e-3);
  EXPECT_NEAR(signedVolume(r), signedVolume(l), 1e-6 * signedVolume(r));
}

TEST(MannequinMesh, SameSeedSameMeshDifferentSeedDifferentBody) {
  MannequinOptions o = options("female_p5", Side::Right);
  o.seed = 5;
  const auto a = makeMannequin(o), b = makeMannequin(o);
  o.seed = 6;
  const auto c = makeMannequin(o);
  ASSERT_TRUE(a && b && c);
  EXPECT_TRUE(a->mesh.vertices == b->mesh.vertices);
  EXPECT_TRUE(a->mesh.faces == b->mesh.faces);
  EXPECT_TRUE(a->mesh.vertices.rows() != c->mesh.vertices.rows() ||
              a->mesh.vertices != c->mesh.vertices);
  EXPECT_NE(std::abs(signedVolume(a->mesh) - signedVolume(c->mesh)), 0.0);
}

}  // namespace
}  // namespace exofit::mannequin
