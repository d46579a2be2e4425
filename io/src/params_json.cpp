// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/params_json.h"

#include <fmt/format.h>

#include "device_json_detail.h"
#include "exofit/core/atomic_file.h"
#include "file_access.h"
#include "json_support.h"

namespace exofit::io {

namespace {

using nlohmann::json;
using namespace detail;

constexpr std::string_view kSchema = "exofit.params";
constexpr std::array<std::string_view, 5> kAxisNames{"A1", "A2", "A3", "A4", "A5"};
constexpr std::array<std::string_view, 4> kJointCentreNames{"SC", "GH", "elbow", "wrist"};
constexpr std::array<std::string_view, 14> kChainNames{"x1", "y1", "z1", "c1", "c2", "h1", "h2",
                                                       "b1", "b2", "t",  "e1", "a1", "a2", "m"};

Axis& axisAt(AxisSet& s, size_t i) {
  Axis* all[] = {&s.a1, &s.a2, &s.a3, &s.a4, &s.a5};
  return *all[i];
}

std::array<double*, 14> chainSlots(ChainDimensions& c) {
  return {&c.x1Mm, &c.y1Mm, &c.z1Mm, &c.c1Mm, &c.c2Mm, &c.h1Mm, &c.h2Mm,
          &c.b1Mm, &c.b2Mm, &c.tMm,  &c.e1Mm, &c.a1Mm, &c.a2Mm, &c.mMm};
}

std::array<Eigen::Vector3d*, 4> jointSlots(JointCentres& j) {
  return {&j.scMm, &j.ghMm, &j.elbowMm, &j.wristMm};
}

std::array<double*, 5> dimensionSlots(SubjectDimensions& d) {
  return {&d.d1Mm, &d.d2Mm, &d.d3Mm, &d.d4Mm, &d.tMm};
}

template <class T>
std::unexpected<Error> parameterError(const Result<T>& r) {
  return std::unexpected(asParameterError(r.error()));
}

// The reader's door: every field of the object must be known, every required field present.
class ObjectReader {
 public:
  ObjectReader(const json& object, std::string where) : object_(object), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

  Result<double> number(std::string_view key) const {
    auto v = requireNumber(object_, key, where_);
    if (!v) return parameterError(v);
    return *v;
  }
  Result<std::string> string(std::string_view key) const {
    auto v = requireString(object_, key, where_);
    if (!v) return parameterError(v);
    return *v;
  }
  Result<Eigen::Vector3d> vec3(std::string_view key) const {
    auto v = requireVec3(object_, key, where_);
    if (!v) return parameterError(v);
    return *v;
  }
  Result<const json*> object(std::string_view key) const {
    auto v = requireField(object_, key, where_);
    if (!v) return parameterError(v);
    if (!(*v)->is_object())
      return fail(ErrorCode::InvalidParameters,
                  fmt::format("{}.{} must be a JSON object", where_, key));
    return *v;
  }
  Result<const json*> array(std::string_view key) const {
    auto v = requireField(object_, key, where_);
    if (!v) return parameterError(v);
    if (!(*v)->is_array())
      return fail(ErrorCode::InvalidParameters,
                  fmt::format("{}.{} must be a JSON array", where_, key));
    return *v;
  }
  ObjectReader child(const json& object, std::string_view key) const {
    return ObjectReader(object, fmt::format("{}.{}", where_, key));
  }

 private:
  const json& object_;
  std::string where_;
};

// Unwraps `expr` (a Result) into `var`, or returns its error: keeps the reader a list of steps.
#define EXOFIT_ASSIGN(var, expr)                                 \
  auto var##Result = (expr);                                     \
  if (!var##Result) return std::unexpected(var##Result.error()); \
  auto& var = *var##Result

json axisJson(const Axis& a) {
  return {{"point_mm", vec3Json(a.pointMm)}, {"direction", vec3Json(a.direction)}};
}

Result<Axis> parseAxis(const ObjectReader& r) {
  EXOFIT_ASSIGN(point, r.vec3("point_mm"));
  EXOFIT_ASSIGN(direction, r.vec3("direction"));
  if (direction.norm() < 1e-9)
    return fail(ErrorCode::InvalidParameters, r.where() + ".direction is the zero vector");
  return Axis{.pointMm = point, .direction = direction.normalized()};
}

Result<std::map<LandmarkId, Landmark>> parseLandmarks(const json& object,
                                                      const ObjectReader& parent) {
  std::map<LandmarkId, Landmark> out;
  for (const auto& [name, value] : object.items()) {
    const auto id = parseLandmark(name);
    const std::string w = fmt::format("{}.landmarks_mm.{}", parent.where(), name);
    if (!id)
      return fail(ErrorCode::InvalidParameters, w + " is not a landmark name (P1 … P11, P4prime)");
    if (!value.is_object()) return fail(ErrorCode::InvalidParameters, w + " must be a JSON object");
    if (auto s = refuseUnknownKeys(value, {"position", "source", "confidence", "measure"}, w); !s)
      return std::unexpected(s.error());
    const ObjectReader r(value, w);
    EXOFIT_ASSIGN(position, r.vec3("position"));
    EXOFIT_ASSIGN(source, r.string("source"));
    EXOFIT_ASSIGN(confidence, r.number("confidence"));
    EXOFIT_ASSIGN(measure, r.string("measure"));
    Landmark l{.positionMm = position, .confidence = confidence, .measure = measure};
    bool known = false;
    for (LandmarkSource s :
         {LandmarkSource::Detected, LandmarkSource::Override, LandmarkSource::Truth})
      if (landmarkSourceName(s) == source) {
        l.source = s;
        known = true;
      }
    if (!known)
      return fail(ErrorCode::InvalidParameters,
                  w + ".source must be 'detected', 'override' or 'truth'");
    if (!(confidence >= 0.0 && confidence <= 1.0))
      return fail(ErrorCode::InvalidParameters,
                  fmt::format("{}.confidence = {} must lie in [0, 1]", w, confidence));
    out[*id] = l;
  }
  return out;
}

Result<QualityFlag> parseFlag(const json& value, const std::string& w) {
  if (!value.is_object()) return fail(ErrorCode::InvalidParameters, w + " must be a JSON object");
  if (auto s = refuseUnknownKeys(value, {"code", "severity", "message"}, w); !s)
    return std::unexpected(s.error());
  const ObjectReader r(value, w);
  EXOFIT_ASSIGN(code, r.string("code"));
  EXOFIT_ASSIGN(severity, r.string("severity"));
  EXOFIT_ASSIGN(message, r.string("message"));
  const auto parsed = parseSeverity(severity);
  if (!parsed)
    return fail(ErrorCode::InvalidParameters, w + ".severity must be 'info' or 'warning'");
  if (code.empty()) return fail(ErrorCode::InvalidParameters, w + ".code is empty");
  return QualityFlag{code, *parsed, message};
}

}  // namespace

std::string paramsToJson(const SubjectParameters& p) {
  json landmarks = json::object();
  for (const auto& [id, l] : p.landmarks)
    landmarks[std::string(landmarkName(id))] = {
        {"position", vec3Json(l.positionMm)},
        {"source", std::string(landmarkSourceName(l.source))},
        {"confidence", l.confidence},
        {"measure", l.measure}};
  json joints = json::object();
  JointCentres j = p.jointsBody;
  const auto jSlots = jointSlots(j);
  for (size_t i = 0; i < kJointCentreNames.size(); ++i)
    joints[std::string(kJointCentreNames[i])] = vec3Json(*jSlots[i]);
  json axes = json::object();
  AxisSet a = p.axesBody;
  for (size_t i = 0; i < kAxisNames.size(); ++i)
    axes[std::string(kAxisNames[i])] = axisJson(axisAt(a, i));
  SubjectDimensions d = p.dimensions;
  const auto dSlots = dimensionSlots(d);
  json dims = {{"d1", *dSlots[0]},
               {"d2", *dSlots[1]},
               {"d3", *dSlots[2]},
               {"d4", *dSlots[3]},
               {"t", *dSlots[4]}};
  ChainDimensions c = p.chain;
  const auto cSlots = chainSlots(c);
  json chain = json::object();
  for (size_t i = 0; i < kChainNames.size(); ++i) chain[std::string(kChainNames[i])] = *cSlots[i];
  json ranges = json::object(), rest = json::object();
  for (int i = 0; i < kJointCount; ++i) {
    const JointRange& r = p.jointRanges[static_cast<size_t>(i)];
    ranges[std::string(jointName(i))] = {{"min", degrees(r.minRad)}, {"max", degrees(r.maxRad)}};
    rest[std::string(jointName(i))] = degrees(p.restAnglesRad[i]);
  }
  json flags = json::array();
  for (const QualityFlag& f : p.qualityFlags)
    flags.push_back({{"code", f.code},
                     {"severity", std::string(severityName(f.severity))},
                     {"message", f.message}});
  const json doc = {
      {"schema", kSchema},
      {"schema_version", kParamsSchemaVersion},
      {"subject_id", p.subjectId},
      {"source_scan_sha256", p.sourceScanSha256},
      {"exofit_version", p.exofitVersion},
      {"units", {{"length", "mm"}, {"angle", "deg"}}},
      {"side", std::string(sideName(p.side))},
      {"input", {{"kind", p.inputKind}, {"file", p.inputFile}}},
      {"frames",
       {{"body_from_source", rigidJson(p.bodyFromSource)},
        {"base_origin_body_mm", vec3Json(p.baseFrame.originBodyMm)},
        {"base_mirrors_x", p.baseFrame.side == Side::Left}}},
      {"landmarks_mm", landmarks},
      {"joint_centres_mm", joints},
      {"back_plate_mm", vec3Json(p.backPlateBodyMm)},
      {"axes", axes},
      {"dimensions_mm", dims},
      {"chain_mm", chain},
      {"ring_inner_radius_mm", p.ringInnerRadiusMm},
      {"joint_ranges_deg", ranges},
      {"rest_angles_deg", rest},
      {"no_clavicle_angle_deg", degrees(p.noClavicleAngleRad)},
      {"device", deviceObjectJson(p.device)},
      {"quality_flags", flags},
  };
  return doc.dump(1) + "\n";
}

Result<SubjectParameters> paramsFromJson(std::string_view text) {
  auto parsed = parseJson(text, "params");
  if (!parsed) return std::unexpected(parsed.error());
  const json& doc = *parsed;
  if (!doc.is_object())
    return fail(ErrorCode::SchemaMismatch, "params: the document must be a JSON object");
  const ObjectReader r(doc, "params");
  // The header decides whether this is a params file at all.
  auto schema = requireString(doc, "schema", "params");
  if (!schema) return std::unexpected(schema.error());
  if (*schema != kSchema)
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("params.schema is '{}', expected '{}'", *schema, kSchema));
  auto version = requireNumber(doc, "schema_version", "params");
  if (!version) return std::unexpected(version.error());
  if (*version != kParamsSchemaVersion)
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("params.schema_version is {}, this exofit reads {}", *version,
                            kParamsSchemaVersion));
  if (auto s = refuseUnknownKeys(doc,
                                 {"schema",
                                  "schema_version",
                                  "subject_id",
                                  "source_scan_sha256",
                                  "exofit_version",
                                  "units",
                                  "side",
                                  "input",
                                  "frames",
                                  "landmarks_mm",
                                  "joint_centres_mm",
                                  "back_plate_mm",
                                  "axes",
                                  "dimensions_mm",
                                  "chain_mm",
                                  "ring_inner_radius_mm",
                                  "joint_ranges_deg",
                                  "rest_angles_deg",
                                  "no_clavicle_angle_deg",
                                  "device",
                                  "quality_flags"},
                                 "params");
      !s)
    return std::unexpected(s.error());
  if (auto s = requireMmDegUnits(doc, "params"); !s) return std::unexpected(s.error());

  SubjectParameters p;
  EXOFIT_ASSIGN(subjectId, r.string("subject_id"));
  EXOFIT_ASSIGN(sha, r.string("source_scan_sha256"));
  EXOFIT_ASSIGN(exofitVersion, r.string("exofit_version"));
  EXOFIT_ASSIGN(side, r.string("side"));
  p.subjectId = subjectId;
  p.sourceScanSha256 = sha;
  p.exofitVersion = exofitVersion;
  const auto parsedSide = parseSide(side);
  if (!parsedSide)
    return fail(ErrorCode::InvalidParameters, "params.side must be 'left' or 'right'");
  p.side = *parsedSide;

  EXOFIT_ASSIGN(input, r.object("input"));
  const ObjectReader in = r.child(*input, "input");
  if (auto s = refuseUnknownKeys(*input, {"kind", "file"}, in.where()); !s)
    return std::unexpected(s.error());
  EXOFIT_ASSIGN(kind, in.string("kind"));
  EXOFIT_ASSIGN(file, in.string("file"));
  if (kind != "truth" && kind != "landmarks")
    return fail(ErrorCode::InvalidParameters, "params.input.kind must be 'truth' or 'landmarks'");
  p.inputKind = kind;
  p.inputFile = file;

  EXOFIT_ASSIGN(frames, r.object("frames"));
  const ObjectReader fr = r.child(*frames, "frames");
  if (auto s = refuseUnknownKeys(
          *frames, {"body_from_source", "base_origin_body_mm", "base_mirrors_x"}, fr.where());
      !s)
    return std::unexpected(s.error());
  auto bodyFromSource = requireRigid(*frames, "body_from_source", fr.where());
  if (!bodyFromSource) return parameterError(bodyFromSource);
  p.bodyFromSource = *bodyFromSource;
  EXOFIT_ASSIGN(origin, fr.vec3("base_origin_body_mm"));
  if (!frames->contains("base_mirrors_x") || !(*frames)["base_mirrors_x"].is_boolean())
    return fail(ErrorCode::InvalidParameters, "params.frames.base_mirrors_x must be true or false");
  if ((*frames)["base_mirrors_x"].get<bool>() != (p.side == Side::Left))
    return fail(
        ErrorCode::InvalidParameters,
        "params.frames.base_mirrors_x must be true exactly for a left arm (the base frame's x "
        "points toward the scanned arm)");
  p.baseFrame = KinematicBaseFrame{.originBodyMm = origin, .side = p.side};

  EXOFIT_ASSIGN(landmarksObject, r.object("landmarks_mm"));
  EXOFIT_ASSIGN(landmarks, parseLandmarks(*landmarksObject, r));
  p.landmarks = landmarks;

  EXOFIT_ASSIGN(joints, r.object("joint_centres_mm"));
  const ObjectReader jr = r.child(*joints, "joint_centres_mm");
  if (auto s = refuseUnknownKeys(*joints, {"SC", "GH", "elbow", "wrist"}, jr.where()); !s)
    return std::unexpected(s.error());
  const auto jSlots = jointSlots(p.jointsBody);
  for (size_t i = 0; i < kJointCentreNames.size(); ++i) {
    EXOFIT_ASSIGN(v, jr.vec3(kJointCentreNames[i]));
    *jSlots[i] = v;
  }
  EXOFIT_ASSIGN(plate, r.vec3("back_plate_mm"));
  p.backPlateBodyMm = plate;

  EXOFIT_ASSIGN(axes, r.object("axes"));
  const ObjectReader ar = r.child(*axes, "axes");
  if (auto s = refuseUnknownKeys(*axes, {"A1", "A2", "A3", "A4", "A5"}, ar.where()); !s)
    return std::unexpected(s.error());
  for (size_t i = 0; i < kAxisNames.size(); ++i) {
    EXOFIT_ASSIGN(axisObject, ar.object(kAxisNames[i]));
    if (auto s = refuseUnknownKeys(*axisObject, {"point_mm", "direction"},
                                   fmt::format("{}.{}", ar.where(), kAxisNames[i]));
        !s)
      return std::unexpected(s.error());
    EXOFIT_ASSIGN(axis, parseAxis(ar.child(*axisObject, kAxisNames[i])));
    axisAt(p.axesBody, i) = axis;
  }

  EXOFIT_ASSIGN(dims, r.object("dimensions_mm"));
  const ObjectReader dr = r.child(*dims, "dimensions_mm");
  if (auto s = refuseUnknownKeys(*dims, {"d1", "d2", "d3", "d4", "t"}, dr.where()); !s)
    return std::unexpected(s.error());
  const auto dSlots = dimensionSlots(p.dimensions);
  const char* dNames[] = {"d1", "d2", "d3", "d4", "t"};
  for (size_t i = 0; i < dSlots.size(); ++i) {
    EXOFIT_ASSIGN(v, dr.number(dNames[i]));
    *dSlots[i] = v;
  }

  EXOFIT_ASSIGN(chain, r.object("chain_mm"));
  const ObjectReader cr = r.child(*chain, "chain_mm");
  if (auto s = refuseUnknownKeys(
          *chain,
          {"x1", "y1", "z1", "c1", "c2", "h1", "h2", "b1", "b2", "t", "e1", "a1", "a2", "m"},
          cr.where());
      !s)
    return std::unexpected(s.error());
  const auto cSlots = chainSlots(p.chain);
  for (size_t i = 0; i < kChainNames.size(); ++i) {
    EXOFIT_ASSIGN(v, cr.number(kChainNames[i]));
    *cSlots[i] = v;
  }
  EXOFIT_ASSIGN(ringRadius, r.number("ring_inner_radius_mm"));
  p.ringInnerRadiusMm = ringRadius;

  EXOFIT_ASSIGN(ranges, r.object("joint_ranges_deg"));
  EXOFIT_ASSIGN(rest, r.object("rest_angles_deg"));
  const ObjectReader rr = r.child(*ranges, "joint_ranges_deg");
  const ObjectReader sr = r.child(*rest, "rest_angles_deg");
  const std::initializer_list<std::string_view> jointNames{"sc", "abduction", "flexion",
                                                           "humeral_rotation", "elbow"};
  if (auto s = refuseUnknownKeys(*ranges, jointNames, rr.where()); !s)
    return std::unexpected(s.error());
  if (auto s = refuseUnknownKeys(*rest, jointNames, sr.where()); !s)
    return std::unexpected(s.error());
  for (int i = 0; i < kJointCount; ++i) {
    const std::string name(jointName(i));
    EXOFIT_ASSIGN(range, rr.object(name));
    const ObjectReader one = rr.child(*range, name);
    if (auto s = refuseUnknownKeys(*range, {"min", "max"}, one.where()); !s)
      return std::unexpected(s.error());
    EXOFIT_ASSIGN(minDeg, one.number("min"));
    EXOFIT_ASSIGN(maxDeg, one.number("max"));
    p.jointRanges[static_cast<size_t>(i)] = JointRange{radians(minDeg), radians(maxDeg)};
    EXOFIT_ASSIGN(restDeg, sr.number(name));
    p.restAnglesRad[i] = radians(restDeg);
  }
  EXOFIT_ASSIGN(lockDeg, r.number("no_clavicle_angle_deg"));
  p.noClavicleAngleRad = radians(lockDeg);

  EXOFIT_ASSIGN(deviceObject, r.object("device"));
  EXOFIT_ASSIGN(device,
                parseDeviceObject(*deviceObject, "params.device", DeviceFields::AllRequired));
  p.device = device;

  EXOFIT_ASSIGN(flags, r.array("quality_flags"));
  for (size_t i = 0; i < flags->size(); ++i) {
    EXOFIT_ASSIGN(flag, parseFlag((*flags)[i], fmt::format("params.quality_flags[{}]", i)));
    p.qualityFlags.push_back(flag);
  }

  if (auto s = validateSubjectParameters(p); !s)
    return std::unexpected(withContext(s.error(), "params"));
  return p;
}

#undef EXOFIT_ASSIGN

Result<SubjectParameters> readParams(const std::filesystem::path& path) {
  auto text = readWholeFile(path);
  if (!text) return std::unexpected(text.error());
  auto params = paramsFromJson(*text);
  if (!params) return std::unexpected(withContext(params.error(), path.string()));
  return params;
}

Status writeParams(const std::filesystem::path& path, const SubjectParameters& parameters) {
  return writeFileAtomically(path, paramsToJson(parameters));
}

}  // namespace exofit::io
