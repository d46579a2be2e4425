// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/mannequin/makehuman_subject.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numbers>

#include "exofit/mannequin/ray_caster.h"
#include "makehuman_geometry.h"

namespace exofit::mannequin {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Skin vertex lists of MakeHuman's measurement tab (upstream plugins/0_modeling_a_measurement.py,
// listed in the asset folder's SOURCE.md), left side; the right side follows by hm08.mirror.
constexpr std::array kUpperArmLoopLeft{8383, 8393,  8392,  8391, 8390, 8394, 8395,
                                       8399, 10455, 10516, 8396, 8397, 8398, 8388,
                                       8387, 8386,  10431, 8385, 8384, 8389};
constexpr std::array kWristLoopLeft{10208, 10211, 10212, 10216, 10471, 10533, 10213,
                                    10214, 10215, 10205, 10204, 10203, 10437, 10202,
                                    10201, 10206, 10200, 10210, 10209};
struct SkinLandmark {
  const char* name;
  int leftVertex;
};
constexpr std::array<SkinLandmark, 5> kSkinLandmarksLeft{{{"acromion", 8274},
                                                          {"elbow_posterior", 10037},
                                                          {"elbow_lateral", 10040},
                                                          {"wrist_ruler", 10548},
                                                          {"neck_base", 7478}}};

Side otherSide(Side side) { return side == Side::Left ? Side::Right : Side::Left; }

// The vertex lists above are hm08 numbers: a base mesh with another numbering (a proxy, an
// edited or foreign mesh) would send them past its body or onto the wrong skin.
Status checkHm08Numbering(const MakeHumanAssets& assets) {
  std::vector<int> used(kUpperArmLoopLeft.begin(), kUpperArmLoopLeft.end());
  used.insert(used.end(), kWristLoopLeft.begin(), kWristLoopLeft.end());
  for (const SkinLandmark& l : kSkinLandmarksLeft) used.push_back(l.leftVertex);
  const int body = assets.bodyVertexCount;
  for (const int v : used) {
    const bool fits = v < body && assets.mirror[static_cast<std::size_t>(v)] < body;
    if (!fits)
      return fail(ErrorCode::MalformedFile,
                  fmt::format("{}: the base mesh's body has {} vertices, but the truth's skin "
                              "landmarks use hm08's numbering (vertex {} and its mirror must be "
                              "body vertices; hm08 has 13 380); give a folder with MakeHuman's "
                              "hm08 base.obj and hm08.mirror",
                              assets.directory.string(), body, v));
  }
  return {};
}

int sideVertex(const MakeHumanAssets& assets, int leftVertex, Side side) {
  return side == Side::Left ? leftVertex : assets.mirror[leftVertex];
}

template <std::size_t N>
double loopPerimeter(const MakeHumanAssets& assets, const Vertices& v,
                     const std::array<int, N>& leftLoop, Side side) {
  std::vector<Eigen::Vector3d> points;
  for (const int i : leftLoop) points.push_back(v.row(sideVertex(assets, i, side)).transpose());
  return detail::closedPerimeter(points);
}

std::vector<std::string> realismWarnings(const MakeHumanSubjectOptions& o) {
  std::vector<std::string> w;
  const MakeHumanMacros& m = o.macros;
  const double* range = m.gender >= 0.5 ? kRealisticHeightMale : kRealisticHeightFemale;
  if (m.height < range[0] || m.height > range[1])
    w.push_back(
        fmt::format("height = {} is outside {}…{}, the realistic adult range for a {} "
                    "body; the result is a giant or a dwarf",
                    m.height, range[0], range[1], m.gender >= 0.5 ? "male" : "female"));
  if (inUpstreamAnomalyCorner(m))
    w.push_back(
        "age > 0.5, muscle > 0.5, weight > 0.5 and height < 0.5: upstream's height targets for "
        "this corner are nearly empty, so the short shape is applied only in part");
  if (o.pose) {
    const double a = o.pose->abductionRad / kDeg, f = o.pose->elbowFlexionRad / kDeg,
                 r = o.pose->internalRotationRad / kDeg;
    if (a < kScanAbductionMinDeg || a > kScanAbductionMaxDeg || f < kScanFlexionMinDeg ||
        f > kScanFlexionMaxDeg || r < kScanRotationMinDeg || r > kScanRotationMaxDeg)
      w.push_back(
          fmt::format("pose {:.1f}°, {:.1f}°, {:.1f}° is outside the scan posture of the "
                      "method (abduction 30–40°, elbow flexion 80–100°, internal rotation "
                      "0–20°)",
                      a, f, r));
  }
  return w;
}

// Every target of the subject: macros, then extra targets, then modifiers (MakeHuman's order).
Result<std::vector<WeightedTarget>> subjectTargets(const MakeHumanAssets& assets,
                                                   const MakeHumanSubjectOptions& o) {
  auto macros = macroTargets(o.macros, o.anomaly);
  if (!macros) return std::unexpected(macros.error());
  std::vector<WeightedTarget> all = *macros;
  all.insert(all.end(), o.targets.begin(), o.targets.end());
  for (const ModifierValue& m : o.modifiers) {
    auto pair = modifierTargets(assets, m);
    if (!pair) return std::unexpected(pair.error());
    all.insert(all.end(), pair->begin(), pair->end());
  }
  return combineTargets(assets, all);
}

Result<RayHit> skinHit(const RayCaster& body, const Eigen::Vector3d& from,
                       const Eigen::Vector3d& direction, std::string_view what) {
  auto hit = body.firstHit(from, direction);
  if (!hit)
    return fail(
        ErrorCode::ProcessingFailed,
        fmt::format("the ray for {} misses the skin; the morph is too extreme to measure", what));
  return *hit;
}

// The skin measurements the truth needs (mesh frame, mm).
struct SkinMeasures {
  RayHit scFront, scBack;           // from the rig SC along ±anterior: P1, the back plate
  RayHit ghFront, ghBack;           // from GH along ±anterior (A2): P5, P6
  double sectionPerimeterMm = 0.0;  // the mid-humerus section ⊥ A3
};

Result<SkinMeasures> measureSkin(const Mesh& body, const ArmJoints& j) {
  const Eigen::Vector3d anterior = Eigen::Vector3d::UnitZ();
  const RayCaster caster(body);
  auto scFront = skinHit(caster, j.sc, anterior, "SC_skin_anterior");
  auto scBack = skinHit(caster, j.sc, -anterior, "the back plate");
  auto ghFront = skinHit(caster, j.gh, anterior, "P5");
  auto ghBack = skinHit(caster, j.gh, -anterior, "P6");
  for (const auto* h : {&scFront, &scBack, &ghFront, &ghBack})
    if (!*h) return std::unexpected(h->error());
  const Eigen::Vector3d humerus = (j.elbow - j.gh).normalized();
  auto section =
      detail::sectionLoopAround(body.vertices, body.faces, 0.5 * (j.gh + j.elbow), humerus);
  if (!section)
    return fail(ErrorCode::ProcessingFailed,
                "no closed skin loop around the mid-humerus; the morph is too extreme to measure");
  return SkinMeasures{*scFront, *scBack, *ghFront, *ghBack, detail::closedPerimeter(*section)};
}

// Landmarks, axes and d1–d4, t (docs/makehuman.md, "Truth").
void fillGeometry(const ArmJoints& j, const SkinMeasures& skin, SubjectTruth& t) {
  const Eigen::Vector3d anterior = Eigen::Vector3d::UnitZ();
  t.joints = {.scMm = j.sc, .ghMm = j.gh, .elbowMm = j.elbow, .wristMm = j.wrist};
  // P1: the rig SC lies 5–7 cm deep, so the surface reference is the skin point straight
  // anterior of it; A1 (normal to the coronal plane through P1) is the same line for both.
  t.landmarksMm[LandmarkId::P1] = skin.scFront.pointMm;
  t.landmarksMm[LandmarkId::P4] = j.gh;  // only its coronal projection is defined (A2 ∥ y)
  t.landmarksMm[LandmarkId::P4Prime] = j.gh;
  t.landmarksMm[LandmarkId::P5] = skin.ghFront.pointMm;
  t.landmarksMm[LandmarkId::P6] = skin.ghBack.pointMm;
  t.landmarksMm[LandmarkId::P8] = j.wrist;
  t.landmarksMm[LandmarkId::P11] = j.elbow;  // A3 ∩ A5

  const Eigen::Vector3d humerus = (j.elbow - j.gh).normalized();
  t.axes = AxisSet{
      .a1 = {skin.scFront.pointMm, anterior},
      .a2 = {j.gh, anterior},
      .a3 = {j.gh, humerus},
      .a4 = {j.gh, anterior.cross(humerus).normalized()},
      .a5 = {j.elbow, (j.elbow - j.gh).cross(j.wrist - j.elbow).normalized()},  // the rig hinge
  };
  // [PM18] Table 3 with spec §3.1: d1 in the coronal plane (the anterior component dropped),
  // d2 from the back plate where A1 leaves the back.
  const Eigen::Vector3d scToGh = j.gh - j.sc;
  t.dimensions = SubjectDimensions{
      .d1Mm = (scToGh - scToGh.dot(anterior) * anterior).norm(),
      .d2Mm = (j.gh - skin.scBack.pointMm).dot(anterior),
      .d3Mm = (j.elbow - j.gh).norm(),
      .d4Mm = (j.wrist - j.elbow).norm(),
      .tMm = skin.sectionPerimeterMm / (2.0 * std::numbers::pi),
  };
}

// Named points: skin references, the other rig joints and the unposed arm.
void fillPoints(const MakeHumanAssets& assets, Side side, const Vertices& posedMm,
                const ArmJoints& j, const ArmJoints& other, const SkinMeasures& skin,
                SubjectTruth& t) {
  t.pointsMm["SC_skin_anterior"] = skin.scFront.pointMm;
  t.pointsMm["back_plate"] = skin.scBack.pointMm;
  t.pointsMm["clavicle_tail"] = j.clavicleTail;
  t.pointsMm["hand_end"] = j.handEnd;
  t.pointsMm["mid_humerus"] = 0.5 * (j.gh + j.elbow);
  for (const SkinLandmark& l : kSkinLandmarksLeft)
    t.pointsMm[l.name] = posedMm.row(sideVertex(assets, l.leftVertex, side)).transpose();
  t.pointsMm["other_SC"] = other.sc;
  t.pointsMm["other_GH"] = other.gh;
  t.pointsMm["other_elbow"] = other.elbow;
  t.pointsMm["other_wrist"] = other.wrist;
}

// Pose angles, degrees: measured, before posing and requested.
void fillPose(const MakeHumanSubjectOptions& o, const PosedArm& posed, SubjectTruth& t) {
  const ArmJoints& j = posed.joints;
  const ArmAngles angles = measureArmAngles(j, o.side);
  const ArmAngles& rest = posed.restAngles;
  const Eigen::Vector3d scToGh = j.gh - j.sc;
  const double lateral = o.side == Side::Left ? 1.0 : -1.0;
  t.pose = {
      {"abduction_deg", angles.abduction / kDeg},
      {"elevation_deg", angles.elevation / kDeg},
      {"elbow_flexion_deg", angles.elbowFlexion / kDeg},
      {"internal_rotation_deg", angles.internalRotation / kDeg},
      {"shoulder_flexion_deg", angles.shoulderFlexion / kDeg},
      // Spec §3.1: γ1,rest = atan2(z_GH − z_SC, lateral (x_GH − x_SC)), body frame.
      {"clavicle_elevation_deg", std::atan2(scToGh.y(), lateral * scToGh.x()) / kDeg},
      {"rest_abduction_deg", rest.abduction / kDeg},
      {"rest_elbow_flexion_deg", rest.elbowFlexion / kDeg},
      {"rest_internal_rotation_deg", rest.internalRotation / kDeg},
  };
  if (o.pose) {
    t.pose["requested_abduction_deg"] = o.pose->abductionRad / kDeg;
    t.pose["requested_elbow_flexion_deg"] = o.pose->elbowFlexionRad / kDeg;
    t.pose["requested_internal_rotation_deg"] = o.pose->internalRotationRad / kDeg;
  }
}

// Generator settings, anthropometry and every applied target.
void fillParameters(const MakeHumanAssets& assets, const MakeHumanSubjectOptions& o,
                    const Vertices& restMm, const Vertices& posedMm, const ArmJoints& j,
                    const SkinMeasures& skin, const MakeHumanSubject& s, SubjectTruth& t) {
  const MakeHumanMacros& m = o.macros;
  const Eigen::AlignedBox3d restBody = boundingBox(restMm.topRows(assets.bodyVertexCount));
  const double loopMm = loopPerimeter(assets, posedMm, kUpperArmLoopLeft, o.side);
  Eigen::Vector3d loopCentre = Eigen::Vector3d::Zero();
  for (const int i : kUpperArmLoopLeft)
    loopCentre += posedMm.row(sideVertex(assets, i, o.side)).transpose() /
                  static_cast<double>(kUpperArmLoopLeft.size());
  const Eigen::Vector3d humerus = j.elbow - j.gh;
  t.parameters = {
      {"gender", m.gender},
      {"age", m.age},
      {"age_years", ageYears(m.age)},
      {"muscle", m.muscle},
      {"weight", m.weight},
      {"height", m.height},
      {"proportions", m.proportions},
      {"african", m.african},
      {"asian", m.asian},
      {"caucasian", m.caucasian},
      {"stature_mm", restBody.sizes().y()},
      {"sc_gh_3d_mm", (j.gh - j.sc).norm()},
      {"sc_skin_depth_mm", skin.scFront.distanceMm},
      {"upper_arm_loop_perimeter_mm", loopMm},
      {"upper_arm_loop_t_mm", loopMm / (2.0 * std::numbers::pi)},
      {"upper_arm_loop_position", (loopCentre - j.gh).dot(humerus) / humerus.squaredNorm()},
      {"upper_arm_section_perimeter_mm", skin.sectionPerimeterMm},
      {"wrist_loop_perimeter_mm", loopPerimeter(assets, posedMm, kWristLoopLeft, o.side)},
      {"ground_offset_dm", s.groundDm},
  };
  for (const ModifierValue& mod : o.modifiers) t.parameters["modifier:" + mod.name] = mod.value;
  for (const WeightedTarget& target : s.appliedTargets)
    t.parameters["target:" + target.name] = target.weight;
}

void fillProvenance(const MakeHumanAssets& assets, const MakeHumanSubjectOptions& o,
                    SubjectTruth& t) {
  t.provenance = {
      {"source", "MakeHuman hm08 base mesh, default skeleton and weights, targets (CC0)"},
      {"asset_dir", std::filesystem::absolute(assets.directory).lexically_normal().string()},
      {"mesh_frame",
       "mm; MakeHuman axes: +Y up, +Z anterior, +X subject's LEFT; floor (joint-ground) at y = 0"},
      {"body_frame",
       "bodyFromMesh: x = -X (subject's right), y = +Z (anterior), z = +Y (up); "
       "origin = mesh origin"},
      {"joints", "MakeHuman rig joint centres (means of joint-cube vertices), posed by FK"},
      {"P1", "SC_skin_anterior: first skin hit of the ray from the rig SC along +Z"},
      {"t", "mid-humerus skin section perpendicular to A3: perimeter / 2 pi"},
      {"pose", o.pose ? "LBS, T_a T_i T_e about rest-pose GH/elbow (docs/makehuman.md)"
                      : "MakeHuman rest pose"},
  };
}

// The truth of the posed subject in the mesh frame (docs/makehuman.md, "Truth").
Status fillTruth(const MakeHumanAssets& assets, const MakeHumanSubjectOptions& o,
                 const Vertices& restMm, const PosedArm& posed, MakeHumanSubject& s) {
  auto skin = measureSkin(s.mesh, posed.joints);
  if (!skin) return std::unexpected(skin.error());
  auto other = armJoints(assets, restMm, otherSide(o.side));
  if (!other) return std::unexpected(other.error());
  SubjectTruth& t = s.truth;
  t.subjectId = o.subjectId;
  t.generator = "exofit mannequin (MakeHuman hm08)";
  t.side = o.side;
  t.meshUnit = LengthUnit::Millimetre;
  t.bodyFromMesh = makeHumanBodyFromMesh();
  fillGeometry(posed.joints, *skin, t);
  fillPoints(assets, o.side, posed.vertices, posed.joints, *other, *skin, t);
  fillPose(o, posed, t);
  fillParameters(assets, o, restMm, posed.vertices, posed.joints, *skin, s, t);
  fillProvenance(assets, o, t);
  return {};
}

// The body posed as requested, or kept in MakeHuman's rest pose.
Result<PosedArm> poseOrKeep(const MakeHumanAssets& assets, const Vertices& restMm,
                            const MakeHumanSubjectOptions& o) {
  if (o.pose) return poseArm(assets, restMm, o.side, *o.pose);
  auto j = armJoints(assets, restMm, o.side);
  if (!j) return std::unexpected(j.error());
  PosedArm kept;
  kept.vertices = restMm;
  kept.joints = *j;
  kept.restAngles = measureArmAngles(*j, o.side);
  return kept;
}

// splitmix64 (Steele, Lea, Flood 2014): the same stream on every platform and standard library.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

}  // namespace

Vertices toMeshFrameMm(const Vertices& verticesDm, double groundDm) {
  Vertices out = verticesDm * 100.0;
  out.col(1).array() -= 100.0 * groundDm;
  return out;
}

Rigid3 makeHumanBodyFromMesh() {
  Eigen::Matrix3d r;
  r << -1, 0, 0,  //
      0, 0, 1,    //
      0, 1, 0;
  return makeRigid(r, Eigen::Vector3d::Zero());
}

Status validateMakeHumanOptions(const MakeHumanSubjectOptions& options) {
  if (auto macros = macroTargets(options.macros, options.anomaly); !macros)
    return std::unexpected(macros.error());
  for (const ModifierValue& m : options.modifiers)
    if (!std::isfinite(m.value) || m.value < -1.0 || m.value > 1.0)
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("modifier {} = {} is outside [−1, 1]", m.name, m.value));
  if (options.pose) {
    const double a = options.pose->abductionRad / kDeg, f = options.pose->elbowFlexionRad / kDeg,
                 r = options.pose->internalRotationRad / kDeg;
    if (!(a >= kPoseArmMinAbductionDeg && a <= kPoseArmMaxAbductionDeg &&
          f >= kPoseArmMinElbowFlexionDeg && f <= kPoseArmMaxElbowFlexionDeg &&
          std::abs(r) <= kPoseArmMaxAbsInternalRotationDeg))
      return fail(ErrorCode::InvalidArgument,
                  fmt::format("pose {:.1f}°, {:.1f}°, {:.1f}° is outside the limits (abduction "
                              "{}…{}°, elbow flexion {}…{}°, internal rotation ±{}°)",
                              a, f, r, kPoseArmMinAbductionDeg, kPoseArmMaxAbductionDeg,
                              kPoseArmMinElbowFlexionDeg, kPoseArmMaxElbowFlexionDeg,
                              kPoseArmMaxAbsInternalRotationDeg));
  }
  return {};
}

Result<MakeHumanSubject> buildMakeHumanSubject(const MakeHumanAssets& assets,
                                               const MakeHumanSubjectOptions& options,
                                               const ProgressCallback& progress) {
  auto report = [&](std::string_view stage, double fraction) {
    if (progress) progress(stage, fraction);
  };
  if (Status ok = checkHm08Numbering(assets); !ok) return std::unexpected(ok.error());
  MakeHumanSubject s;
  auto targets = subjectTargets(assets, options);
  if (!targets) return std::unexpected(targets.error());
  s.appliedTargets = *targets;
  s.warnings = realismWarnings(options);

  auto morphed = morphVertices(assets, *targets, progress);
  if (!morphed) return std::unexpected(morphed.error());
  const Vertices& restDm = *morphed;

  // [SOURCE.md] the floor is the joint-ground helper's centroid.
  s.groundDm = meanOfVertices(restDm, assets.groups.at("joint-ground")).y();
  const Vertices restMm = toMeshFrameMm(restDm, s.groundDm);
  report("pose", 0.0);
  auto posed = poseOrKeep(assets, restMm, options);
  if (!posed) return std::unexpected(posed.error());
  report("pose", 1.0);
  auto rest = armJoints(assets, restMm, options.side);
  if (!rest) return std::unexpected(rest.error());
  s.restJoints = *rest;

  // The helper geometry (joint cubes, eyes, clothes helpers) goes only now.
  s.mesh.vertices = posed->vertices.topRows(assets.bodyVertexCount);
  s.mesh.faces = assets.bodyTriangles;
  report("truth", 0.0);
  if (Status ok = fillTruth(assets, options, restMm, *posed, s); !ok)
    return std::unexpected(ok.error());
  report("truth", 1.0);
  return s;
}

MakeHumanSubjectOptions randomMakeHumanOptions(std::uint64_t seed) {
  SplitMix64 rng{seed};
  MakeHumanSubjectOptions o;
  MakeHumanMacros& m = o.macros;
  const bool male = rng.uniform() < 0.5;
  m.gender = male ? rng.uniform(0.85, 1.0) : rng.uniform(0.0, 0.15);
  m.age = rng.uniform(0.5, ageFromYears(70.0));
  m.muscle = rng.uniform(0.3, 0.8);
  m.weight = rng.uniform(0.3, 0.85);
  const double* range = male ? kRealisticHeightMale : kRealisticHeightFemale;
  m.height = rng.uniform(range[0], range[1]);
  // Stay out of the upstream anomaly corner: redraw the height above 0.5 there.
  if (inUpstreamAnomalyCorner(m)) m.height = rng.uniform(0.5, range[1]);
  m.proportions = rng.uniform(0.35, 0.75);
  // A uniform point on the race simplex (normalised exponentials).
  std::array<double, 3> e{};
  for (double& x : e) x = -std::log(1.0 - rng.uniform());
  const double sum = e[0] + e[1] + e[2];
  m.african = e[0] / sum;
  m.asian = e[1] / sum;
  m.caucasian = 1.0 - m.african - m.asian;
  // MakeHuman's arms are short and its shoulders and wrists narrow against ANSUR II
  // (SOURCE.md caveats): the measure-* sliders move them toward it, by a varied amount.
  o.modifiers = {{"measure-upperarm-length", rng.uniform(0.0, 0.7)},
                 {"measure-shoulder-dist", rng.uniform(-0.1, 0.6)},
                 {"measure-upperarm-circ", rng.uniform(-0.3, 0.4)},
                 {"measure-wrist-circ", rng.uniform(0.0, 0.6)}};
  o.pose =
      ArmPose{.abductionRad = rng.uniform(kScanAbductionMinDeg, kScanAbductionMaxDeg) * kDeg,
              .elbowFlexionRad = rng.uniform(kScanFlexionMinDeg, kScanFlexionMaxDeg) * kDeg,
              .internalRotationRad = rng.uniform(kScanRotationMinDeg, kScanRotationMaxDeg) * kDeg};
  o.side = rng.uniform() < 0.5 ? Side::Left : Side::Right;
  o.subjectId = fmt::format("makehuman_seed{}", seed);
  return o;
}

}  // namespace exofit::mannequin
