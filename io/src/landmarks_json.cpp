// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/landmarks_json.h"

#include <fmt/format.h>

#include <cmath>

#include "exofit/core/atomic_file.h"
#include "file_access.h"
#include "json_support.h"

namespace exofit::io {

namespace {

using nlohmann::json;
using namespace detail;

constexpr std::string_view kSchema = "exofit.landmarks";
constexpr std::array<const char*, 5> kAxisNames{"A1", "A2", "A3", "A4", "A5"};

Axis* axisSlot(AxisSet& a, int i) {
  Axis* all[] = {&a.a1, &a.a2, &a.a3, &a.a4, &a.a5};
  return all[i];
}

json optionsJson(const LandmarkOptions& o) {
  return {{"side", std::string(sideRequestName(o.side))},
          {"p4", std::string(p4ReadingName(o.p4))},
          {"l3", std::string(l3SenseName(o.l3))},
          {"axilla_projection", std::string(axillaProjectionName(o.axilla))},
          {"gh_rule", std::string(ghRuleName(o.gh))},
          {"elbow_rule", std::string(elbowRuleName(o.elbow))},
          {"wrist_rule", std::string(wristRuleName(o.wrist))},
          {"sample_spacing_mm", o.sampleSpacingMm},
          {"silhouette_pixel_mm", o.silhouettePixelMm},
          {"sc_depth_mm", o.scDepthMm},
          {"bulge_scale_mm", o.bulgeScaleMm},
          {"min_confidence", o.minConfidence},
          {"ring_fraction", o.ringFraction},
          {"gh_depth_fraction", o.ghDepthFraction},
          {"frame_given", o.givenFrame.has_value()}};
}

template <class T>
std::unexpected<Error> pass(const Result<T>& r) {
  return std::unexpected(r.error());
}

// A rule field added after schema version 1 was first written: absent keeps `value`, the rule of
// that time; present, it must name one of `choices`.
template <class Rule>
Status readRule(const json& j, const char* key, std::optional<Rule> (*parse)(std::string_view),
                std::string_view choices, Rule& value) {
  if (!j.contains(key)) return {};
  const std::optional<Rule> r =
      j[key].is_string() ? parse(j[key].get<std::string>()) : std::nullopt;
  if (!r)
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("landmarks.options.{} must be {}", key, choices));
  value = *r;
  return {};
}

Result<LandmarkOptions> optionsFrom(const json& j) {
  LandmarkOptions o;
  const std::string_view w = "landmarks.options";
  auto side = requireString(j, "side", w);
  auto p4 = requireString(j, "p4", w);
  auto l3 = requireString(j, "l3", w);
  auto ax = requireString(j, "axilla_projection", w);
  for (const auto* r : {&side, &p4, &l3, &ax})
    if (!*r) return pass(*r);
  const auto s = parseSideRequest(*side);
  const auto r4 = parseP4Reading(*p4);
  const auto r3 = parseL3Sense(*l3);
  const auto ra = parseAxillaProjection(*ax);
  if (!s || !r4 || !r3 || !ra)
    return fail(ErrorCode::SchemaMismatch,
                "landmarks.options has an unknown side, p4, l3 or "
                "axilla_projection value");
  o.side = *s;
  o.p4 = *r4;
  o.l3 = *r3;
  o.axilla = *ra;
  // Files written before the rule fields existed were made with the paper's rules.
  o.gh = GhRule::DeltoidMidpoint;
  o.elbow = ElbowRule::FoldLine;
  o.wrist = WristRule::SectionCentroid;
  for (const Status& rule :
       {readRule(j, "gh_rule", parseGhRule, R"("deltoid_midpoint" or "humerus_axis")", o.gh),
        readRule(j, "elbow_rule", parseElbowRule, R"("fold_line" or "axes_crossing")", o.elbow),
        readRule(j, "wrist_rule", parseWristRule, R"("section_centroid" or "forearm_axis")",
                 o.wrist)})
    if (!rule) return std::unexpected(rule.error());
  double* slots[] = {&o.sampleSpacingMm, &o.silhouettePixelMm, &o.scDepthMm, &o.bulgeScaleMm,
                     &o.minConfidence};
  const char* names[] = {"sample_spacing_mm", "silhouette_pixel_mm", "sc_depth_mm",
                         "bulge_scale_mm", "min_confidence"};
  for (int i = 0; i < 5; ++i) {
    auto v = requireNumber(j, names[i], w);
    if (!v) return pass(v);
    *slots[i] = *v;
  }
  if (j.contains("ring_fraction")) {
    auto v = requireNumber(j, "ring_fraction", w);
    if (!v) return pass(v);
    o.ringFraction = *v;
  }
  // Absent in files written before it existed: the paper's midpoint, which they used.
  o.ghDepthFraction = 0.5;
  if (j.contains("gh_depth_fraction")) {
    auto v = requireNumber(j, "gh_depth_fraction", w);
    if (!v) return pass(v);
    if (!(*v >= 0.0 && *v <= 1.0))
      return fail(ErrorCode::SchemaMismatch,
                  fmt::format("landmarks.options.gh_depth_fraction is {}; it must lie in 0–1", *v));
    o.ghDepthFraction = *v;
  }
  return o;
}

}  // namespace

std::string landmarksToJson(const LandmarksDocument& doc) {
  const LandmarkResult& r = doc.result;
  json landmarks = json::object();
  for (const auto& [id, l] : r.landmarks) {
    json entry = {{"position_mm", vec3Json(l.positionMm)},
                  {"source", std::string(landmarkSourceName(l.source))},
                  {"confidence", l.confidence},
                  {"measure", l.measure}};
    if (const auto q = r.quality.find(id); q != r.quality.end())
      entry["quality"] = {{"figure", q->second.figure},
                          {"value", q->second.value},
                          {"unit", q->second.unit},
                          {"confidence", q->second.confidence}};
    landmarks[std::string(landmarkName(id))] = entry;
  }
  json axes = json::object();
  for (int i = 0; i < 5; ++i) {
    const Axis& a = *axisSlot(const_cast<AxisSet&>(r.axes), i);
    axes[kAxisNames[static_cast<std::size_t>(i)]] = {{"point_mm", vec3Json(a.pointMm)},
                                                     {"direction", vec3Json(a.direction)}};
  }
  json aux = json::object();
  for (const auto& [name, p] : r.auxiliaryMm) aux[name] = vec3Json(p);
  json measures = nullptr;
  if (const auto& m = r.parameterMeasures) {
    json profile = json::array();
    for (const auto& [f, t] : m->halfThicknessProfile) profile.push_back({f, t});
    measures = {{"back_plate_mm", vec3Json(m->backPlateMm)},
                {"ring_fraction", m->ringFraction},
                {"upper_arm_half_thickness_mm", m->upperArmHalfThicknessMm},
                {"half_thickness_profile", profile}};
  }
  json out = {
      {"schema", kSchema},
      {"schema_version", kLandmarksSchemaVersion},
      {"generator", doc.generator},
      {"units", "mm"},
      {"frame_of_coordinates", "input scan, in mm"},
      {"scan",
       {{"file", doc.scanFile},
        {"sha256", doc.scanSha256},
        {"unit", std::string(unitName(doc.scanUnit))},
        {"unit_inferred", doc.scanUnitInferred}}},
      {"body_frame",
       {{"body_from_scan", rigidJson(r.frame.bodyFromScan)},
        {"side", std::string(sideName(r.frame.side))},
        {"confidence", r.frame.confidence},
        {"given", r.frameGiven}}},
      {"status", std::string(detectionStatusName(r.status))},
      {"overall_confidence", r.overallConfidence},
      {"warnings", r.warnings},
      {"landmarks", landmarks},
      {"axes", axes},
      {"joint_centres_mm",
       {{"SC", vec3Json(r.joints.scMm)},
        {"GH", vec3Json(r.joints.ghMm)},
        {"elbow", vec3Json(r.joints.elbowMm)},
        {"wrist", vec3Json(r.joints.wristMm)}}},
      {"auxiliary_points_mm", aux},
      {"options", optionsJson(r.options)},
  };
  if (!measures.is_null()) out["parameter_measures"] = measures;
  return out.dump(1) + "\n";
}

Result<LandmarksDocument> landmarksFromJson(std::string_view text) {
  auto parsed = parseJson(text, "landmarks");
  if (!parsed) return pass(parsed);
  const json& j = *parsed;
  const std::string_view w = "landmarks";
  auto schema = requireString(j, "schema", w);
  if (!schema) return pass(schema);
  if (*schema != kSchema)
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("landmarks.schema is '{}', expected '{}'", *schema, kSchema));
  auto version = requireNumber(j, "schema_version", w);
  if (!version) return pass(version);
  if (static_cast<int>(*version) != kLandmarksSchemaVersion)
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("landmarks.schema_version is {}, this exofit reads {}", *version,
                            kLandmarksSchemaVersion));
  auto units = requireString(j, "units", w);
  if (!units) return pass(units);
  if (*units != "mm")
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("landmarks.units is '{}', expected 'mm'", *units));

  LandmarksDocument doc;
  LandmarkResult& r = doc.result;
  doc.generator = j.value("generator", "");
  auto scan = requireField(j, "scan", w);
  if (!scan) return pass(scan);
  auto file = requireString(**scan, "file", "landmarks.scan");
  auto sha = requireString(**scan, "sha256", "landmarks.scan");
  auto unit = requireString(**scan, "unit", "landmarks.scan");
  for (const auto* x : {&file, &sha, &unit})
    if (!*x) return pass(*x);
  doc.scanFile = *file;
  doc.scanSha256 = *sha;
  const auto u = parseUnit(*unit);
  if (!u) return fail(ErrorCode::SchemaMismatch, "landmarks.scan.unit must be mm, cm, dm or m");
  doc.scanUnit = *u;
  doc.scanUnitInferred = (**scan).value("unit_inferred", true);

  auto frame = requireField(j, "body_frame", w);
  if (!frame) return pass(frame);
  auto t = requireRigid(**frame, "body_from_scan", "landmarks.body_frame");
  auto side = requireString(**frame, "side", "landmarks.body_frame");
  auto conf = requireNumber(**frame, "confidence", "landmarks.body_frame");
  if (!t) return pass(t);
  if (!side) return pass(side);
  if (!conf) return pass(conf);
  const auto s = parseSide(*side);
  if (!s) return fail(ErrorCode::SchemaMismatch, "landmarks.body_frame.side must be left or right");
  r.frame = BodyFrame{*t, *s, *conf};
  r.frameGiven = (**frame).value("given", false);

  auto status = requireString(j, "status", w);
  if (!status) return pass(status);
  if (*status != "ok" && *status != "low_confidence")
    return fail(ErrorCode::SchemaMismatch, "landmarks.status must be ok or low_confidence");
  r.status = *status == "ok" ? DetectionStatus::Ok : DetectionStatus::LowConfidence;
  auto overall = requireNumber(j, "overall_confidence", w);
  if (!overall) return pass(overall);
  r.overallConfidence = *overall;
  if (j.contains("warnings") && j["warnings"].is_array())
    for (const auto& x : j["warnings"])
      if (x.is_string()) r.warnings.push_back(x.get<std::string>());

  auto lms = requireField(j, "landmarks", w);
  if (!lms) return pass(lms);
  if (!(*lms)->is_object())
    return fail(ErrorCode::SchemaMismatch, "landmarks.landmarks must be an object");
  for (const auto& [name, entry] : (*lms)->items()) {
    const auto id = parseLandmark(name);
    const std::string lw = "landmarks.landmarks." + name;
    if (!id)
      return fail(ErrorCode::SchemaMismatch, lw + " is not a landmark name (P1 … P11, P4prime)");
    auto p = requireVec3(entry, "position_mm", lw);
    if (!p) return pass(p);
    Landmark l;
    l.positionMm = *p;
    const std::string src = entry.value("source", "detected");
    l.source = src == "override" ? LandmarkSource::Override
               : src == "truth"  ? LandmarkSource::Truth
                                 : LandmarkSource::Detected;
    l.confidence = entry.value("confidence", 0.0);
    l.measure = entry.value("measure", "");
    r.landmarks[*id] = l;
    if (entry.contains("quality") && entry["quality"].is_object()) {
      const json& q = entry["quality"];
      r.quality[*id] = LandmarkQuality{q.value("confidence", 0.0), q.value("figure", ""),
                                       q.value("value", 0.0), q.value("unit", "")};
    }
  }
  auto axes = requireField(j, "axes", w);
  if (!axes) return pass(axes);
  for (int i = 0; i < 5; ++i) {
    const std::string aw =
        fmt::format("landmarks.axes.{}", kAxisNames[static_cast<std::size_t>(i)]);
    auto a = requireField(**axes, kAxisNames[static_cast<std::size_t>(i)], "landmarks.axes");
    if (!a) return pass(a);
    auto p = requireVec3(**a, "point_mm", aw);
    auto d = requireVec3(**a, "direction", aw);
    if (!p) return pass(p);
    if (!d) return pass(d);
    if (d->norm() < 1e-9) return fail(ErrorCode::SchemaMismatch, aw + ".direction is zero");
    *axisSlot(r.axes, i) = Axis{*p, d->normalized()};
  }
  auto joints = requireField(j, "joint_centres_mm", w);
  if (!joints) return pass(joints);
  Eigen::Vector3d* js[] = {&r.joints.scMm, &r.joints.ghMm, &r.joints.elbowMm, &r.joints.wristMm};
  const char* jn[] = {"SC", "GH", "elbow", "wrist"};
  for (int i = 0; i < 4; ++i) {
    auto p = requireVec3(**joints, jn[i], "landmarks.joint_centres_mm");
    if (!p) return pass(p);
    *js[i] = *p;
  }
  if (j.contains("auxiliary_points_mm") && j["auxiliary_points_mm"].is_object())
    for (const auto& [name, v] : j["auxiliary_points_mm"].items()) {
      auto p = requireVec3(j["auxiliary_points_mm"], name, "landmarks.auxiliary_points_mm");
      if (!p) return pass(p);
      r.auxiliaryMm[name] = *p;
    }
  if (j.contains("parameter_measures")) {
    const std::string_view mw = "landmarks.parameter_measures";
    auto mj = requireField(j, "parameter_measures", w);
    if (!mj) return pass(mj);
    auto plate = requireVec3(**mj, "back_plate_mm", mw);
    auto fraction = requireNumber(**mj, "ring_fraction", mw);
    auto thickness = requireNumber(**mj, "upper_arm_half_thickness_mm", mw);
    if (!plate) return pass(plate);
    if (!fraction) return pass(fraction);
    if (!thickness) return pass(thickness);
    ParameterMeasures m{.backPlateMm = *plate,
                        .ringFraction = *fraction,
                        .upperArmHalfThicknessMm = *thickness,
                        .halfThicknessProfile = {}};
    if ((*mj)->contains("half_thickness_profile")) {
      const json& profile = (**mj)["half_thickness_profile"];
      if (!profile.is_array())
        return fail(ErrorCode::SchemaMismatch,
                    "landmarks.parameter_measures.half_thickness_profile must be an array of "
                    "[fraction, mm] pairs");
      for (const json& e : profile) {
        if (!e.is_array() || e.size() != 2 || !e[0].is_number() || !e[1].is_number())
          return fail(ErrorCode::SchemaMismatch,
                      "landmarks.parameter_measures.half_thickness_profile must be an array of "
                      "[fraction, mm] pairs");
        const double f = e[0].get<double>(), v = e[1].get<double>();
        if (!std::isfinite(f) || !std::isfinite(v))
          return fail(ErrorCode::NonFiniteValue,
                      "landmarks.parameter_measures.half_thickness_profile holds a non-finite "
                      "number");
        if (!m.halfThicknessProfile.empty() && f <= m.halfThicknessProfile.back().first)
          return fail(ErrorCode::SchemaMismatch,
                      "landmarks.parameter_measures.half_thickness_profile fractions must "
                      "ascend");
        m.halfThicknessProfile.emplace_back(f, v);
      }
    }
    r.parameterMeasures = m;
  }
  auto opts = requireField(j, "options", w);
  if (!opts) return pass(opts);
  auto o = optionsFrom(**opts);
  if (!o) return pass(o);
  r.options = *o;
  return doc;
}

Result<LandmarksDocument> readLandmarks(const std::filesystem::path& path) {
  auto text = readWholeFile(path);
  if (!text) return pass(text);
  auto doc = landmarksFromJson(*text);
  if (!doc) return std::unexpected(withContext(doc.error(), path.string()));
  return doc;
}

Status writeLandmarks(const std::filesystem::path& path, const LandmarksDocument& doc) {
  return writeFileAtomically(path, landmarksToJson(doc));
}

}  // namespace exofit::io
