// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/kinematics/parameter_derivation.h"

#include <algorithm>
#include <cmath>

#include "exofit/kinematics/forward_kinematics.h"
#include "message_text.h"

namespace exofit::kinematics {

using detail::num;

namespace {

constexpr double kMinSegmentMm = 20.0;
constexpr double kMinHalfThicknessMm = 5.0;
constexpr double kMaxHalfThicknessMm = 150.0;

// Everything of the inputs in the body frame.
struct BodyGeometry {
  JointCentres joints;
  AxisSet axes;
  Eigen::Vector3d plate;
};

Axis moveAxis(const Rigid3& t, const Axis& a) {
  return {t * a.pointMm, (t.linear() * a.direction).normalized()};
}

BodyGeometry toBody(const ParameterInputs& in) {
  const Rigid3& t = in.bodyFromSource;
  return {{t * in.joints.scMm, t * in.joints.ghMm, t * in.joints.elbowMm, t * in.joints.wristMm},
          {moveAxis(t, in.axes.a1), moveAxis(t, in.axes.a2), moveAxis(t, in.axes.a3),
           moveAxis(t, in.axes.a4), moveAxis(t, in.axes.a5)},
          t * in.backPlateMm};
}

bool allFinite(const ParameterInputs& in) {
  const Axis* axes[] = {&in.axes.a1, &in.axes.a2, &in.axes.a3, &in.axes.a4, &in.axes.a5};
  for (const Axis* a : axes)
    if (!a->pointMm.allFinite() || !a->direction.allFinite() || a->direction.norm() < 1e-12)
      return false;
  return in.joints.scMm.allFinite() && in.joints.ghMm.allFinite() &&
         in.joints.elbowMm.allFinite() && in.joints.wristMm.allFinite() &&
         in.backPlateMm.allFinite() && std::isfinite(in.upperArmHalfThicknessMm) &&
         in.bodyFromSource.matrix().allFinite();
}

// Collects the geometric rules of spec §2 that the inputs break, as warnings.
class FlagCollector {
 public:
  FlagCollector(const ParameterCheckOptions& o, std::vector<QualityFlag>& out)
      : options_(o), out_(out) {}

  void angle(const char* code, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
             const std::string& what) {
    const double off = angleBetweenLines(a, b);
    if (off > options_.axisAngleToleranceRad)
      out_.push_back({code, FlagSeverity::Warning,
                      what + " by " + num(degrees(off), 3) + "° (tolerance " +
                          num(degrees(options_.axisAngleToleranceRad), 3) + "°)"});
  }

  void offAxis(const char* code, const Axis& axis, const Eigen::Vector3d& p,
               const std::string& what) {
    const double d = distanceToAxis(axis, p);
    if (d > options_.pointOffAxisToleranceMm)
      out_.push_back({code, FlagSeverity::Warning,
                      what + " by " + num(d, 3) + " mm (tolerance " +
                          num(options_.pointOffAxisToleranceMm, 3) + " mm)"});
  }

  void add(QualityFlag flag) { out_.push_back(std::move(flag)); }

 private:
  const ParameterCheckOptions& options_;
  std::vector<QualityFlag>& out_;
};

void checkAxes(const BodyGeometry& g, const ParameterCheckOptions& options,
               std::vector<QualityFlag>& flags) {
  FlagCollector c(options, flags);
  const Eigen::Vector3d coronalNormal = Eigen::Vector3d::UnitY();
  const JointCentres& j = g.joints;
  const Eigen::Vector3d upperArm = (j.elbowMm - j.ghMm).normalized();
  const Eigen::Vector3d forearm = (j.wristMm - j.elbowMm).normalized();
  // Spec §2 rules 1–5.
  c.angle("a1_not_coronal_normal", g.axes.a1.direction, coronalNormal,
          "A1 leaves the normal of the coronal plane");
  c.offAxis("sc_off_a1", g.axes.a1, j.scMm, "the SC centre lies off A1");
  c.offAxis("back_plate_off_a1", g.axes.a1, g.plate,
            "the back plate point lies off A1 (x1, z1 become non-zero)");
  c.angle("a2_not_coronal_normal", g.axes.a2.direction, coronalNormal,
          "A2 leaves the normal of the coronal plane");
  c.offAxis("gh_off_a2", g.axes.a2, j.ghMm, "the GH centre lies off A2");
  c.angle("a3_not_gh_to_elbow", g.axes.a3.direction, upperArm, "A3 leaves the GH → elbow line");
  c.offAxis("gh_off_a3", g.axes.a3, j.ghMm, "the GH centre lies off A3");
  c.offAxis("elbow_off_a3", g.axes.a3, j.elbowMm, "the elbow centre lies off A3");
  const Eigen::Vector3d a2xa3 = g.axes.a2.direction.cross(g.axes.a3.direction);
  if (a2xa3.norm() > 1e-9)
    c.angle("a4_not_orthogonal", g.axes.a4.direction, a2xa3, "A4 leaves the normal of A2 and A3");
  c.offAxis("gh_off_a4", g.axes.a4, j.ghMm, "the GH centre lies off A4");
  const Eigen::Vector3d planeNormal = upperArm.cross(forearm);
  if (planeNormal.norm() > 1e-9)
    c.angle("a5_not_plane_normal", g.axes.a5.direction, planeNormal,
            "A5 leaves the normal of the shoulder rotation plane (A3, wrist)");
  c.offAxis("elbow_off_a5", g.axes.a5, j.elbowMm, "the elbow centre lies off A5");
}

}  // namespace

JointAngles restAnglesFromJoints(const Eigen::Vector3d& sc, const Eigen::Vector3d& gh,
                                 const Eigen::Vector3d& elbow, const Eigen::Vector3d& wrist,
                                 double straightElbowRad) {
  JointAngles q = JointAngles::Zero();
  // [PM18] eqs. 6–8 at m = 0 put GH at (c1·cγ1, ·, c1·sγ1) from A1 and the elbow at
  // GH + d3·(s12·c3, s3, −c12·c3); the forearm adds m·(c5·u + s5·(c4·eA + s4·eB)).
  q[0] = std::atan2(gh.z() - sc.z(), gh.x() - sc.x());
  const Eigen::Vector3d u = (elbow - gh).normalized();
  q[2] = std::asin(std::clamp(u.y(), -1.0, 1.0));
  const double g12 = std::hypot(u.x(), u.z()) > 1e-12 ? std::atan2(u.x(), -u.z()) : q[0];
  q[1] = wrapAngle(g12 - q[0]);
  const Eigen::Vector3d f = (wrist - elbow).normalized();
  q[4] = std::acos(std::clamp(f.dot(u), -1.0, 1.0));
  if (std::sin(q[4]) > std::sin(straightElbowRad)) {
    const double s12 = std::sin(g12), c12 = std::cos(g12), s3 = std::sin(q[2]), c3 = std::cos(q[2]);
    const Eigen::Vector3d eA(-s12 * s3, c3, c12 * s3);
    const Eigen::Vector3d eB(-c12, 0.0, -s12);
    const Eigen::Vector3d w = (f - std::cos(q[4]) * u) / std::sin(q[4]);
    q[3] = std::atan2(w.dot(eB), w.dot(eA));
  }
  return q;
}

Result<SubjectParameters> computeSubjectParameters(const ParameterInputs& in,
                                                   const DeviceConfig& device,
                                                   const ParameterCheckOptions& checks) {
  if (auto s = validateDeviceConfig(device); !s) return std::unexpected(s.error());
  if (!allFinite(in))
    return fail(ErrorCode::NonFiniteValue,
                "parameter inputs hold a non-finite coordinate, axis or thickness");
  const BodyGeometry g = toBody(in);
  SubjectParameters p;
  p.subjectId = in.subjectId;
  p.sourceScanSha256 = in.sourceScanSha256;
  p.inputKind = in.inputKind;
  p.side = in.side;
  p.bodyFromSource = in.bodyFromSource;
  p.baseFrame = KinematicBaseFrame{.originBodyMm = g.plate, .side = in.side};
  p.jointsBody = g.joints;
  p.axesBody = g.axes;
  p.backPlateBodyMm = g.plate;
  for (const auto& [id, l] : in.landmarks) {
    Landmark moved = l;
    moved.positionMm = in.bodyFromSource * l.positionMm;
    p.landmarks[id] = moved;
  }
  p.device = device;
  p.qualityFlags = in.qualityFlags;

  // Spec §3.1: the base frame sits on the back plate, x lateral toward the scanned arm.
  const KinematicBaseFrame& base = p.baseFrame;
  const Eigen::Vector3d sc = toBaseFrame(base, g.joints.scMm);
  const Eigen::Vector3d gh = toBaseFrame(base, g.joints.ghMm);
  const Eigen::Vector3d elbow = toBaseFrame(base, g.joints.elbowMm);
  const Eigen::Vector3d wrist = toBaseFrame(base, g.joints.wristMm);

  if (gh.x() - sc.x() <= 0.0)
    return fail(ErrorCode::SideMismatch,
                "the GH centre is not lateral of the SC centre toward the " +
                    std::string(sideName(in.side)) +
                    " arm (x_GH − x_SC = " + num(gh.x() - sc.x(), 4) +
                    " mm in the base frame); check the side and the "
                    "body frame");
  SubjectDimensions& dim = p.dimensions;
  dim.d1Mm = std::hypot(gh.x() - sc.x(), gh.z() - sc.z());  // coronal projection
  dim.d2Mm = gh.y();                                        // plate → GH, antero-posterior
  dim.d3Mm = (elbow - gh).norm();
  dim.d4Mm = (wrist - elbow).norm();
  dim.tMm = in.upperArmHalfThicknessMm;
  const std::pair<double, const char*> segments[] = {
      {dim.d1Mm, "SC → GH (d1)"}, {dim.d3Mm, "GH → elbow (d3)"}, {dim.d4Mm, "elbow → wrist (d4)"}};
  for (const auto& [length, name] : segments)
    if (length < kMinSegmentMm)
      return fail(ErrorCode::NotABody, std::string(name) + " is " + num(length, 4) +
                                           " mm; a human arm segment is longer than " +
                                           num(kMinSegmentMm) + " mm (are the joints in mm?)");
  if (dim.tMm < kMinHalfThicknessMm || dim.tMm > kMaxHalfThicknessMm)
    return fail(ErrorCode::NotABody, "upper-arm half-thickness t = " + num(dim.tMm, 4) +
                                         " mm is outside " + num(kMinHalfThicknessMm) + "–" +
                                         num(kMaxHalfThicknessMm) + " mm");

  const DesignOffsets& o = device.offsets;
  ChainDimensions& c = p.chain;
  c.x1Mm = sc.x() + 0.0;  // 0 when the plate sits on A1 (spec §3.1); + 0.0 drops a −0
  c.y1Mm = o.y1Mm;
  c.z1Mm = sc.z() + 0.0;
  c.c1Mm = dim.d1Mm;
  c.c2Mm = o.c2Mm;
  c.h1Mm = o.h1Mm;
  c.h2Mm = dim.d2Mm + o.c2Mm - o.y1Mm;  // [PM18] Table 3: d2 = h2 − c2 + y1
  c.b1Mm = device.ringPositionFraction * dim.d3Mm;
  c.b2Mm = dim.d3Mm - c.b1Mm;
  c.tMm = dim.tMm;
  c.e1Mm = o.e1Mm;
  c.a1Mm = o.a1Mm;
  c.a2Mm = o.a2Mm;
  c.mMm = dim.d4Mm;
  p.ringInnerRadiusMm = dim.tMm + device.ringClearanceMm;

  p.restAnglesRad = restAnglesFromJoints(sc, gh, elbow, wrist, checks.straightElbowRad);
  p.jointRanges = device.jointRanges;
  p.jointRanges[0].minRad += p.restAnglesRad[0];  // the SC range is measured from rest
  p.jointRanges[0].maxRad += p.restAnglesRad[0];
  p.noClavicleAngleRad =
      device.noClavicleLock == ClavicleLock::AtRestAngle ? p.restAnglesRad[0] : 0.0;

  checkAxes(g, checks, p.qualityFlags);
  if (dim.d2Mm <= 0.0)
    p.qualityFlags.push_back({"gh_not_anterior_of_plate", FlagSeverity::Warning,
                              "the GH centre is " + num(-dim.d2Mm, 4) +
                                  " mm behind the back plate point; d2 should be positive"});
  if (std::sin(p.restAnglesRad[4]) <= std::sin(checks.straightElbowRad))
    p.qualityFlags.push_back({"humeral_rotation_undetermined", FlagSeverity::Warning,
                              "the elbow is nearly straight in the scan (" +
                                  num(degrees(p.restAnglesRad[4]), 3) +
                                  "°), so the rest humeral rotation is set to 0"});
  for (int i = 1; i < kJointCount; ++i)
    if (!p.jointRanges[static_cast<size_t>(i)].contains(p.restAnglesRad[i]))
      p.qualityFlags.push_back({"rest_outside_range", FlagSeverity::Warning,
                                "the scan pose's " + std::string(jointName(i)) + " angle " +
                                    num(degrees(p.restAnglesRad[i]), 4) +
                                    "° lies outside the device's range"});
  const double transverseGhOffset = 2.0 * dim.d1Mm * std::abs(std::sin(p.restAnglesRad[0] / 2.0));
  p.qualityFlags.push_back({"transverse_gh_offset", FlagSeverity::Info,
                            "the transverse-clavicle variant holds GH level with SC, " +
                                num(transverseGhOffset, 4) +
                                " mm from the subject's GH (its clavicle rests at " +
                                num(degrees(p.restAnglesRad[0]), 3) + "°)"});

  // The coronal chain at the rest angles must reproduce the scan pose.
  auto model = modelFromParameters(p, Variant::CoronalClavicle);
  if (!model) return std::unexpected(model.error());
  const double residual = (trackedPoint(*model, p.restAnglesRad) - wrist).norm();
  if (residual > 1e-6)
    p.qualityFlags.push_back(
        {"rest_pose_residual", FlagSeverity::Warning,
         "the chain at the rest angles misses the wrist by " + num(residual, 3) + " mm"});
  if (auto s = validateSubjectParameters(p); !s) return std::unexpected(s.error());
  return p;
}

Result<ExoskeletonModel> modelFromParameters(const SubjectParameters& p, Variant variant) {
  ModelSpec spec{.dimensions = p.chain,
                 .jointRanges = p.jointRanges,
                 .variant = variant,
                 .fixedClavicleRad = p.noClavicleAngleRad};
  // The transverse clavicle turns about the vertical axis from 0 (it has no rest elevation),
  // over the device's range as configured.
  if (variant == Variant::TransverseClavicle) spec.jointRanges[0] = p.device.jointRanges[0];
  return ExoskeletonModel::create(spec);
}

}  // namespace exofit::kinematics
