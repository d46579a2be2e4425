// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/kinematics/forward_kinematics.h"

#include <gtest/gtest.h>

#include <random>

#include "exofit/core/transform.h"

namespace exofit::kinematics {
namespace {

JointAngles degreesToAngles(double g1, double g2, double g3, double g4, double g5) {
  JointAngles q;
  q << radians(g1), radians(g2), radians(g3), radians(g4), radians(g5);
  return q;
}

struct TestVector {
  std::array<double, 5> anglesDeg;
  Eigen::Vector3d coronal, transverse;
};

// Spec §3, "Test vectors computed here from the closed form with those values (mm)".
const TestVector kSpecVectors[] = {
    {{0, 0, 0, 0, 90}, {172.55, 265.34, -253.08}, {172.55, 265.34, -253.08}},
    {{15, 15, 15, 15, 105}, {196.4493, 297.6887, -106.9192}, {75.8890, 329.0182, -154.1209}},
    {{10, -20, 45, -30, 60}, {230.2797, 421.0713, -126.4930}, {126.1550, 450.0275, -164.5590}},
};

JointAngles anglesOf(const TestVector& v) {
  const auto& a = v.anglesDeg;
  return degreesToAngles(a[0], a[1], a[2], a[3], a[4]);
}

void expectNear4Decimals(const Eigen::Vector3d& got, const Eigen::Vector3d& want) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(got[i], want[i], 5e-5) << "component " << i;
  }
}

TEST(ForwardKinematics, SpecTestVectorsCoronalAndTransverse) {
  const ExoskeletonModel coronal = table2Model(Variant::CoronalClavicle);
  const ExoskeletonModel transverse = table2Model(Variant::TransverseClavicle);
  for (const TestVector& v : kSpecVectors) {
    const JointAngles q = anglesOf(v);
    expectNear4Decimals(trackedPoint(coronal, q), v.coronal);
    expectNear4Decimals(trackedPointByChain(coronal, q), v.coronal);
    expectNear4Decimals(trackedPoint(transverse, q), v.transverse);
    expectNear4Decimals(trackedPointByChain(transverse, q), v.transverse);
  }
}

TEST(ForwardKinematics, NoClavicleIsCoronalWithTheClavicleFixed) {
  const ExoskeletonModel none = table2Model(Variant::NoClavicle);
  const ExoskeletonModel coronal = table2Model(Variant::CoronalClavicle);
  JointAngles q = anglesOf(kSpecVectors[2]);
  const Eigen::Vector3d p = trackedPoint(none, q);
  q[0] = 0.0;  // [PM18] eq. 9
  EXPECT_LT((p - trackedPoint(coronal, q)).norm(), 1e-12);
  EXPECT_LT((p - trackedPointByChain(none, anglesOf(kSpecVectors[2]))).norm(), 1e-9);
}

ChainDimensions randomDimensions(std::mt19937& rng) {
  std::uniform_real_distribution<double> len(20.0, 400.0), off(-80.0, 80.0);
  ChainDimensions d;
  d.x1Mm = off(rng);
  d.y1Mm = off(rng);
  d.z1Mm = off(rng);
  d.c1Mm = len(rng);
  d.c2Mm = off(rng);
  d.h1Mm = off(rng);
  d.h2Mm = len(rng);
  d.b1Mm = len(rng);
  d.b2Mm = len(rng);
  d.tMm = std::abs(off(rng));
  d.e1Mm = off(rng);
  d.a1Mm = off(rng);
  d.a2Mm = off(rng);
  d.mMm = len(rng);
  return d;
}

JointAngles randomAngles(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  JointAngles q;
  for (int i = 0; i < 5; ++i) q[i] = angle(rng);
  return q;
}

TEST(ForwardKinematics, ChainEqualsClosedFormForRandomAnglesAndOffsets) {
  std::mt19937 rng(20180603);
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const ChainDimensions d = randomDimensions(rng);
    for (Variant v : {Variant::NoClavicle, Variant::CoronalClavicle, Variant::TransverseClavicle}) {
      const auto model = ExoskeletonModel::create(
          {.dimensions = d, .variant = v, .fixedClavicleRad = radians(7.0)});
      ASSERT_TRUE(model) << model.error().message;
      const JointAngles q = randomAngles(rng);
      worst = std::max(worst, (trackedPoint(*model, q) - trackedPointByChain(*model, q)).norm());
    }
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(ForwardKinematics, LinkOffsetsCancelOutOfTheTrackedPoint) {
  std::mt19937 rng(7);
  ChainDimensions d = table2Dimensions();
  const JointAngles q = anglesOf(kSpecVectors[1]);
  const Eigen::Vector3d reference = trackedPointByChain(table2Model(Variant::CoronalClavicle), q);
  for (int trial = 0; trial < 50; ++trial) {
    const ChainDimensions r = randomDimensions(rng);
    d.h1Mm = r.h1Mm;
    d.tMm = r.tMm;
    d.e1Mm = r.e1Mm;
    d.a1Mm = r.a1Mm;
    d.a2Mm = r.a2Mm;
    const auto model = ExoskeletonModel::create({.dimensions = d});
    EXPECT_LT((trackedPointByChain(*model, q) - reference).norm(), 1e-9);
  }
}

TEST(ForwardKinematics, ElbowAngleIsTheAngleBetweenUpperArmAndForearm) {
  // Whatever the other joints do, |P − GH|² = d3² + m² + 2·d3·m·cos γ5 (law of cosines).
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    ChainDimensions d = randomDimensions(rng);
    const ExoskeletonModel model = *ExoskeletonModel::create({.dimensions = d});
    const JointAngles q = randomAngles(rng);
    const Eigen::Vector3d gh(d.x1Mm + d.c1Mm * std::cos(q[0]), d.h2Mm - d.c2Mm + d.y1Mm,
                             d.z1Mm + d.c1Mm * std::sin(q[0]));
    const double d3 = d.b1Mm + d.b2Mm;
    const double expected = d3 * d3 + d.mMm * d.mMm + 2.0 * d3 * d.mMm * std::cos(q[4]);
    EXPECT_NEAR((trackedPoint(model, q) - gh).squaredNorm(), expected, 1e-7 * expected);
  }
}

TEST(ForwardKinematics, PaperCadTrajectory) {
  // [PM18] §3.1: joints 1–4 from 0° and joint 5 from 90° at t = 0 s to 15° and 105° at
  // t = 10 s, constant rates; the paper's model-vs-CAD mean absolute error was 3.7e-9 mm.
  for (Variant v : {Variant::CoronalClavicle, Variant::TransverseClavicle}) {
    const ExoskeletonModel model = table2Model(v);
    double sumError = 0.0;
    int samples = 0;
    Eigen::Vector3d previous = Eigen::Vector3d::Zero();
    for (int step = 0; step <= 1000; ++step) {
      const double time = 10.0 * step / 1000.0;
      const double a = 1.5 * time;  // 15° over 10 s
      const JointAngles q = degreesToAngles(a, a, a, a, 90.0 + a);
      const Eigen::Vector3d p = trackedPoint(model, q);
      sumError += (p - trackedPointByChain(model, q)).cwiseAbs().sum() / 3.0;
      ++samples;
      // The point moves smoothly: a 15 ms step moves it by well under 1 mm.
      if (step > 0) {
        EXPECT_LT((p - previous).norm(), 1.0);
      }
      previous = p;
    }
    EXPECT_LT(sumError / samples, 1e-9);
    const TestVector& start = kSpecVectors[0];
    const TestVector& end = kSpecVectors[1];
    const Eigen::Vector3d& wantStart =
        v == Variant::CoronalClavicle ? start.coronal : start.transverse;
    const Eigen::Vector3d& wantEnd = v == Variant::CoronalClavicle ? end.coronal : end.transverse;
    expectNear4Decimals(trackedPoint(model, degreesToAngles(0, 0, 0, 0, 90)), wantStart);
    expectNear4Decimals(trackedPoint(model, degreesToAngles(15, 15, 15, 15, 105)), wantEnd);
  }
}

TEST(ForwardKinematics, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(3);
  constexpr double h = 1e-6;
  for (int trial = 0; trial < 300; ++trial) {
    const ChainDimensions d = randomDimensions(rng);
    for (Variant v : {Variant::NoClavicle, Variant::CoronalClavicle, Variant::TransverseClavicle}) {
      const ExoskeletonModel model = *ExoskeletonModel::create({.dimensions = d, .variant = v});
      const JointAngles q = randomAngles(rng);
      const Eigen::Matrix<double, 3, 5> j = trackedPointJacobian(model, q);
      for (int k = 0; k < 5; ++k) {
        JointAngles plus = q, minus = q;
        plus[k] += h;
        minus[k] -= h;
        const Eigen::Vector3d fd =
            (trackedPointByChain(model, plus) - trackedPointByChain(model, minus)) / (2.0 * h);
        EXPECT_LT((j.col(k) - fd).norm(), 1e-6 * (1.0 + fd.norm()))
            << variantName(v) << " column " << k;
      }
      if (v == Variant::NoClavicle) {
        EXPECT_EQ(j.col(0).norm(), 0.0);
      }
    }
  }
}

TEST(ForwardKinematics, FramesAreProperAndJointAxesFollowTheMethod) {
  const ExoskeletonModel model = table2Model(Variant::CoronalClavicle);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    const JointAngles q = randomAngles(rng);
    const auto frames = chainFrames(model, q);
    for (const Eigen::Matrix4d& f : frames) {
      EXPECT_TRUE(isProperRotation(f.topLeftCorner<3, 3>(), 1e-12));
      EXPECT_EQ(f.row(3), Eigen::RowVector4d(0, 0, 0, 1));
    }
    EXPECT_TRUE(frames.back().isApprox(endEffectorTransform(model, q), 1e-14));
    // A1 and A2 stay normal to the coronal plane (spec §2); A4 stays normal to A2 and A3.
    EXPECT_NEAR(std::abs(frames[0](1, 2)), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(frames[1](1, 2)), 1.0, 1e-12);
    const Eigen::Vector3d a2 = frames[1].block<3, 1>(0, 2), a4 = frames[2].block<3, 1>(0, 2),
                          a3 = frames[3].block<3, 1>(0, 2);
    EXPECT_NEAR(a4.dot(a2), 0.0, 1e-12);
    EXPECT_NEAR(a4.dot(a3), 0.0, 1e-12);
  }
}

TEST(ForwardKinematics, HomePoseHangsTheArmAndPointsTheForearmForward) {
  const ExoskeletonModel model = table2Model(Variant::CoronalClavicle);
  const ChainDimensions& d = model.dimensions();
  const Eigen::Vector3d straight = trackedPoint(model, degreesToAngles(0, 0, 0, 0, 0));
  EXPECT_NEAR(straight.z(), -(d.b1Mm + d.b2Mm + d.mMm), 1e-12);  // spec §1: arm along −z
  const Eigen::Vector3d flexed = trackedPoint(model, degreesToAngles(0, 0, 0, 0, 90));
  EXPECT_NEAR(flexed.y() - straight.y(), d.mMm, 1e-12);  // forearm along +y
}

TEST(ExoskeletonModel, RejectsImpossibleDimensions) {
  ChainDimensions d = table2Dimensions();
  d.c1Mm = 0.0;
  EXPECT_EQ(ExoskeletonModel::create({.dimensions = d}).error().code, ErrorCode::InvalidParameters);
  d = table2Dimensions();
  d.mMm = std::nan("");
  EXPECT_EQ(ExoskeletonModel::create({.dimensions = d}).error().code, ErrorCode::InvalidParameters);
  d = table2Dimensions();
  d.tMm = -1.0;
  EXPECT_EQ(ExoskeletonModel::create({.dimensions = d}).error().code, ErrorCode::InvalidParameters);
  JointRanges r = table4JointRanges();
  std::swap(r[2].minRad, r[2].maxRad);
  const auto bad = ExoskeletonModel::create({.dimensions = table2Dimensions(), .jointRanges = r});
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("flexion"), std::string::npos);
}

TEST(ExoskeletonModel, VariantsAndRanges) {
  EXPECT_EQ(parseVariant("none"), Variant::NoClavicle);
  EXPECT_EQ(parseVariant("transverse"), Variant::TransverseClavicle);
  EXPECT_FALSE(parseVariant("sagittal"));
  for (Variant v : {Variant::NoClavicle, Variant::CoronalClavicle, Variant::TransverseClavicle})
    EXPECT_EQ(parseVariant(variantName(v)), v);
  const ExoskeletonModel model = table2Model(Variant::CoronalClavicle);
  EXPECT_TRUE(withinRanges(model, degreesToAngles(0, 0, 0, 0, 90)));
  EXPECT_FALSE(withinRanges(model, degreesToAngles(20, 0, 0, 0, 90)));  // SC −5…15
  EXPECT_FALSE(withinRanges(model, degreesToAngles(0, 0, 0, 30, 90)));  // rotation −100…20
  // The no-clavicle device has no SC joint to leave.
  EXPECT_TRUE(
      withinRanges(model.withVariant(Variant::NoClavicle), degreesToAngles(20, 0, 0, 0, 90)));
}

}  // namespace
}  // namespace exofit::kinematics
