// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/workspace/device_workspace.h"

#include <gtest/gtest.h>

#include <numbers>

#include "exofit/core/angles.h"
#include "exofit/core/parameter_inputs.h"
#include "exofit/kinematics/parameter_derivation.h"
#include "synthetic_subject.h"
#include "test_clouds.h"

namespace exofit::workspace {
namespace {

using kinematics::Variant;

SubjectParameters syntheticParams() {
  const auto inputs = parameterInputsFromTruth(test::syntheticTruth());
  EXPECT_TRUE(inputs) << inputs.error().message;
  const auto params = kinematics::computeSubjectParameters(*inputs, DeviceConfig{});
  EXPECT_TRUE(params) << params.error().message;
  return *params;
}

DeviceWorkspaceOptions quick() {
  DeviceWorkspaceOptions o;
  o.sweep = {.sampling = SweepSampling::QuasiRandom, .samples = 20000};
  o.fit.columns.columns = 1L << 16;
  return o;
}

TEST(DeviceWorkspace, ParamsOverloadIsTheSweepOfTheParamsModel) {
  const SubjectParameters p = syntheticParams();
  DeviceWorkspaceOptions o = quick();
  o.sweep.samples = 5000;
  for (Variant v : {Variant::NoClavicle, Variant::CoronalClavicle, Variant::TransverseClavicle}) {
    Result<DeviceWorkspace> a = computeDeviceWorkspace(p, p.device, v, o);
    ASSERT_TRUE(a) << a.error().message;
    Result<AnalyticalWorkspace> b =
        computeAnalyticalWorkspace(*kinematics::modelFromParameters(p, v), o.sweep);
    ASSERT_TRUE(b);
    EXPECT_EQ(a->variant, v);
    EXPECT_TRUE(a->sweep.cloud.points == b->cloud.points);
    EXPECT_GT(a->volumeMm3(), 0.0);
    EXPECT_LE(a->volumeMm3(), a->solid.hull.convexHullVolumeMm3 * (1.0 + 1e-9));
    EXPECT_TRUE(a->solid.hull.radiusAutomatic);
    EXPECT_FALSE(a->solid.wrapped);  // the automatic R gives a valid solid
  }
}

TEST(DeviceWorkspace, TheDeviceRangesDecide) {
  const SubjectParameters p = syntheticParams();
  DeviceWorkspaceOptions o = quick();
  o.sweep.samples = 5000;
  DeviceConfig narrow = p.device;
  narrow.jointRanges[1] = {0.0, radians(60.0)};  // abduction stops at 60°
  Result<DeviceWorkspace> full = computeDeviceWorkspace(p, p.device, Variant::CoronalClavicle, o);
  Result<DeviceWorkspace> less = computeDeviceWorkspace(p, narrow, Variant::CoronalClavicle, o);
  ASSERT_TRUE(full && less);
  EXPECT_LT(less->solid.hull.convexHullVolumeMm3, 0.8 * full->solid.hull.convexHullVolumeMm3);
  EXPECT_LT(less->volumeMm3(), 0.8 * full->volumeMm3());
  EXPECT_DOUBLE_EQ(less->sweep.rangesRad[1].maxRad, radians(60.0));
  // γ1's range is taken from the subject's rest clavicle angle.
  EXPECT_NEAR(full->sweep.rangesRad[0].minRad, p.restAnglesRad[0] + p.device.jointRanges[0].minRad,
              1e-12);

  DeviceConfig bad = p.device;
  bad.ringPositionFraction = 1.5;
  Result<DeviceWorkspace> refused = computeDeviceWorkspace(p, bad, Variant::CoronalClavicle, o);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::InvalidParameters);
}

TEST(DeviceWorkspace, FitAgainstAHumanCloudIsConsistent) {
  const SubjectParameters p = syntheticParams();
  const DeviceWorkspaceOptions o = quick();
  Result<DeviceWorkspace> m = computeDeviceWorkspace(p, p.device, Variant::CoronalClavicle, o);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_TRUE(m->solid.hull.radiusAutomatic);
  // A ball of reach in front of the shoulder, partly outside the device's workspace.
  const Eigen::Vector3d centre = m->sweep.cloud.points.colwise().mean().transpose();
  const Vertices human = test::sampleBall(20000, 200.0, test::Boundary::Sampled, centre, 7);
  Result<DeviceFitResult> r = computeDeviceFit(p, p.device, Variant::CoronalClavicle, human, o);
  ASSERT_TRUE(r) << r.error().message;
  const FittingIndex& x = r->fit.index;
  EXPECT_NEAR(x.humanMm3, test::ballVolume(200.0), 0.03 * test::ballVolume(200.0));
  // The same sweep and hull (the volume is a parallel sum: equal to rounding).
  EXPECT_NEAR(x.deviceMm3, m->volumeMm3(), 1e-9 * x.deviceMm3);
  EXPECT_GT(x.p0(), 0.05);
  EXPECT_LE(x.p0(), 1.0);
  EXPECT_GT(x.p1(), 0.0);
  EXPECT_LT(x.p1(), x.p0());  // the device reaches far beyond the ball
  EXPECT_NEAR(x.p0() * x.humanMm3, x.p1() * x.deviceMm3, 1e-6 * x.intersectionMm3);
  EXPECT_NEAR(x.at(0.5), 0.5 * (x.p0() + x.p1()), 1e-12);
  // The exact intersection and the independent column estimate agree.
  EXPECT_NEAR(r->fit.columnIntersectionMm3, x.intersectionMm3, 0.02 * x.intersectionMm3);
  // The pieces give the same numbers as the one call.
  Result<WorkspaceSolid> h = computeHumanWorkspace(human, o.fit);
  ASSERT_TRUE(h);
  Result<WorkspaceFit> f = fitDeviceWorkspace(*m, *h, o.fit);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_NEAR(f->index.intersectionMm3, x.intersectionMm3, 1e-9 * x.intersectionMm3);
}

TEST(DeviceWorkspace, AFlatHumanCloudIsNamed) {
  const SubjectParameters p = syntheticParams();
  Vertices flat(100, 3);
  for (Eigen::Index i = 0; i < 100; ++i) flat.row(i) << i % 10, i / 10, 0.0;
  Result<DeviceFitResult> r =
      computeDeviceFit(p, p.device, Variant::CoronalClavicle, flat, quick());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::TooFewElements);
  EXPECT_NE(r.error().message.find("human workspace"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace exofit::workspace
