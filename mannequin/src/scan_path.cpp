// SPDX-License-Identifier: GPL-3.0-or-later
#include "scan_path.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace exofit::mannequin::detail {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// The camera frame looking along `forward` with the image's up as close to `up` as possible.
Eigen::Matrix3d cameraAxes(const Eigen::Vector3d& forward, const Eigen::Vector3d& up) {
  Eigen::Vector3d right = forward.cross(up);
  if (right.norm() < 1e-9) right = forward.unitOrthogonal();
  right.normalize();
  Eigen::Matrix3d axes;
  axes.col(0) = right;
  axes.col(1) = right.cross(forward).normalized();
  axes.col(2) = forward;
  return axes;
}

}  // namespace

BodyExtent measureBodyExtent(const Mesh& bodyMm, const Rigid3& bodyFromMesh) {
  const Vertices body = transformPoints(bodyFromMesh, bodyMm.vertices);
  BodyExtent e;
  // The area centroid rather than the box centre: an abducted arm widens the box but hardly
  // moves the centroid, so the path stays centred on the trunk as an operator's would.
  double area = 0.0;
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  for (Eigen::Index f = 0; f < bodyMm.faceCount(); ++f) {
    const Eigen::Vector3d a = body.row(bodyMm.faces(f, 0));
    const Eigen::Vector3d b = body.row(bodyMm.faces(f, 1));
    const Eigen::Vector3d c = body.row(bodyMm.faces(f, 2));
    const double faceArea = 0.5 * (b - a).cross(c - a).norm();
    area += faceArea;
    weighted += faceArea * ((a + b + c) / 3.0).head<2>();
  }
  e.axisXy = area > 0.0 ? Eigen::Vector2d(weighted / area)
                        : Eigen::Vector2d(body.leftCols<2>().colwise().mean().transpose());
  e.zLowMm = body.col(2).minCoeff();
  e.zHighMm = body.col(2).maxCoeff();
  e.maxRadiusMm = (body.leftCols<2>().rowwise() - e.axisXy.transpose()).rowwise().norm().maxCoeff();
  return e;
}

namespace {

struct HelixCounts {
  int viewsPerTurn = 0;
  long long viewsPerSweep = 0;
};

HelixCounts helixCounts(const BodyExtent& extent, const ScanSimulatorOptions& o) {
  const double span = extent.zHighMm + o.pathExtraAboveMm - (extent.zLowMm - o.pathExtraBelowMm);
  HelixCounts c;
  c.viewsPerTurn = std::max(3, static_cast<int>(std::lround(360.0 / o.azimuthStepDeg)));
  const double turns = std::max(1.0, std::ceil(span / o.helixRiseMm));
  c.viewsPerSweep = static_cast<long long>(turns) * c.viewsPerTurn + 1;
  return c;
}

}  // namespace

long long plannedViewCount(const BodyExtent& extent, const ScanSimulatorOptions& o) {
  return helixCounts(extent, o).viewsPerSweep * static_cast<long long>(o.sweepPitchesDeg.size());
}

std::vector<CameraPose> planScanPath(const BodyExtent& extent, const Rigid3& bodyFromMesh,
                                     const RayCaster& caster, const ScanSimulatorOptions& o) {
  const Rigid3 meshFromBody = bodyFromMesh.inverse();
  const double zLow = extent.zLowMm - o.pathExtraBelowMm;
  const double zHigh = extent.zHighMm + o.pathExtraAboveMm;
  const HelixCounts counts = helixCounts(extent, o);
  const int viewsPerTurn = counts.viewsPerTurn;
  const int viewsPerSweep = static_cast<int>(counts.viewsPerSweep);
  // Far enough that a line of sight starts outside everything.
  const double farMm = 2.0 * extent.maxRadiusMm + (extent.zHighMm - extent.zLowMm) + o.standoffMm;
  std::vector<CameraPose> path;
  path.reserve(o.sweepPitchesDeg.size() * static_cast<size_t>(viewsPerSweep));
  for (size_t s = 0; s < o.sweepPitchesDeg.size(); ++s) {
    const double pitch = o.sweepPitchesDeg[s] * kDegree;
    // Successive sweeps start a fraction of a step apart so their views interleave.
    const double azimuth0 = static_cast<double>(s) * o.azimuthStepDeg * kDegree /
                            static_cast<double>(o.sweepPitchesDeg.size());
    for (int i = 0; i < viewsPerSweep; ++i) {
      const double azimuth = azimuth0 + i * 2.0 * std::numbers::pi / viewsPerTurn;
      const double height = zLow + (zHigh - zLow) * i / (viewsPerSweep - 1);
      const Eigen::Vector3d radial(std::cos(azimuth), std::sin(azimuth), 0.0);
      // The operator aims at the vertical axis at `height`, tilted by the sweep's pitch.
      const Eigen::Vector3d forwardBody =
          (-std::cos(pitch) * radial + std::sin(pitch) * Eigen::Vector3d::UnitZ()).normalized();
      const Eigen::Vector3d aimBody(extent.axisXy.x(), extent.axisXy.y(), height);
      const Eigen::Vector3d forward = meshFromBody.linear() * forwardBody;
      const Eigen::Vector3d aim = meshFromBody * aimBody;
      const Eigen::Vector3d start = aim - farMm * forward;
      const std::optional<RayHit> hit = caster.firstHit(start, forward);
      // Hold the working distance from the first surface on the line of sight; where the line
      // misses the body, stand the working distance off the body's widest radius.
      const Eigen::Vector3d centre =
          hit ? Eigen::Vector3d(hit->pointMm - o.standoffMm * forward)
              : Eigen::Vector3d(aim - (extent.maxRadiusMm + o.standoffMm) * forward);
      path.push_back(CameraPose{
          .centreMm = centre,
          .axes = cameraAxes(forward, meshFromBody.linear() * Eigen::Vector3d::UnitZ())});
    }
  }
  return path;
}

namespace {

// The segment the rings are laid along: elbow → wrist and on over the hand.
struct ArmSegment {
  Eigen::Vector3d from, to;
};

ArmSegment forearmSegment(const JointCentres& j, const ScanSimulatorOptions& o) {
  const Eigen::Vector3d forearm = j.wristMm - j.elbowMm;
  const double length = forearm.norm();
  const Eigen::Vector3d hand =
      length > 1e-9 ? Eigen::Vector3d(j.wristMm + o.armHandReachMm * forearm / length) : j.wristMm;
  return {j.elbowMm, hand};
}

int ringsOn(const ArmSegment& s, const ScanSimulatorOptions& o) {
  return 1 + static_cast<int>(std::ceil((s.to - s.from).norm() / o.armRingStepMm));
}

int viewsPerRing(const ScanSimulatorOptions& o) {
  return std::max(3, static_cast<int>(std::lround(360.0 / o.armAzimuthStepDeg)));
}

}  // namespace

long long plannedArmViewCount(const JointCentres& jointsMm, const ScanSimulatorOptions& o) {
  const ArmSegment s = forearmSegment(jointsMm, o);
  if (o.armRingStepMm <= 0.0 || (s.to - s.from).norm() <= 1e-6) return 0;
  return static_cast<long long>(ringsOn(s, o)) * viewsPerRing(o);
}

std::vector<CameraPose> planArmPath(const JointCentres& jointsMm, const RayCaster& caster,
                                    const ScanSimulatorOptions& o) {
  std::vector<CameraPose> path;
  const ArmSegment s = forearmSegment(jointsMm, o);
  const double length = (s.to - s.from).norm();
  if (o.armRingStepMm <= 0.0 || length <= 1e-6) return path;
  const int perRing = viewsPerRing(o);
  constexpr double kApproachMm = 250.0;    // rays start this far off the limb's axis
  constexpr double kLimbRadiusMm = 100.0;  // no arm's surface lies farther from its axis
  const Eigen::Vector3d along = (s.to - s.from) / length;
  const Eigen::Vector3d u = along.unitOrthogonal(), w = along.cross(u);
  const int rings = ringsOn(s, o);
  for (int r = 0; r < rings; ++r) {
    const Eigen::Vector3d station = s.from + (length * r / std::max(1, rings - 1)) * along;
    // Successive rings turn by half a step, so their views interleave.
    const double offset = (r % 2) * 0.5 * o.armAzimuthStepDeg * kDegree;
    for (int k = 0; k < perRing; ++k) {
      const double phi = offset + k * 2.0 * std::numbers::pi / perRing;
      const Eigen::Vector3d radial = std::cos(phi) * u + std::sin(phi) * w;
      const Eigen::Vector3d forward = -radial;
      const std::optional<RayHit> hit = caster.firstHit(station + kApproachMm * radial, forward);
      // A ring looks at the forearm: a line of sight that meets another body part first (from
      // 250 mm off the axis, the torso beside the elbow) is no view of it.
      if (!hit || kApproachMm - hit->distanceMm > kLimbRadiusMm) continue;
      // The operator can stand there only if nothing lies between the scanner and the forearm
      // (no scanner fits between an arm and the trunk).
      const Eigen::Vector3d centre = hit->pointMm - o.standoffMm * forward;
      const std::optional<RayHit> seen = caster.firstHit(centre, forward);
      if (!seen || (seen->pointMm - hit->pointMm).norm() > 1.0) continue;
      // The image's long side (right) runs along the limb.
      path.push_back(
          CameraPose{.centreMm = centre, .axes = cameraAxes(forward, along.cross(forward))});
    }
  }
  return path;
}

}  // namespace exofit::mannequin::detail
