// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/truth_json.h"

#include <fmt/format.h>

#include "exofit/core/atomic_file.h"
#include "file_access.h"
#include "json_support.h"

namespace exofit::io {

namespace {

using nlohmann::json;
using namespace detail;

constexpr std::string_view kSchema = "exofit.truth";
constexpr std::array<std::pair<const char*, int>, 5> kAxisNames{
    {{"A1", 0}, {"A2", 1}, {"A3", 2}, {"A4", 3}, {"A5", 4}}};

Axis& axisAt(AxisSet& s, int i) {
  Axis* all[] = {&s.a1, &s.a2, &s.a3, &s.a4, &s.a5};
  return *all[i];
}
const Axis& axisAt(const AxisSet& s, int i) { return axisAt(const_cast<AxisSet&>(s), i); }

template <class T>
Result<T> propagate(const Error& e) {
  return std::unexpected(e);
}

}  // namespace

std::string truthToJson(const SubjectTruth& t) {
  json landmarks = json::object();
  for (const auto& [id, p] : t.landmarksMm) landmarks[std::string(landmarkName(id))] = vec3Json(p);
  json points = json::object();
  for (const auto& [name, p] : t.pointsMm) points[name] = vec3Json(p);
  json doc = {
      {"schema", kSchema},
      {"schema_version", kTruthSchemaVersion},
      {"subject_id", t.subjectId},
      {"generator", t.generator},
      {"side", std::string(sideName(t.side))},
      {"units", "mm"},
      {"mesh_unit", std::string(unitName(t.meshUnit))},
      {"body_from_mesh", rigidJson(t.bodyFromMesh)},
      {"joint_centres_mm",
       {{"SC", vec3Json(t.joints.scMm)},
        {"GH", vec3Json(t.joints.ghMm)},
        {"elbow", vec3Json(t.joints.elbowMm)},
        {"wrist", vec3Json(t.joints.wristMm)}}},
      {"landmarks_mm", landmarks},
      {"points_mm", points},
      {"pose", t.pose},
      {"parameters", t.parameters},
      {"provenance", t.provenance},
  };
  if (t.axes) {
    json axes = json::object();
    for (const auto& [name, i] : kAxisNames)
      axes[name] = {{"point_mm", vec3Json(axisAt(*t.axes, i).pointMm)},
                    {"direction", vec3Json(axisAt(*t.axes, i).direction)}};
    doc["axes"] = axes;
  }
  if (t.dimensions) {
    const SubjectDimensions& d = *t.dimensions;
    doc["dimensions_mm"] = {
        {"d1", d.d1Mm}, {"d2", d.d2Mm}, {"d3", d.d3Mm}, {"d4", d.d4Mm}, {"t", d.tMm}};
  }
  return doc.dump(1) + "\n";
}

Result<SubjectTruth> truthFromJson(std::string_view text) {
  auto parsed = parseJson(text, "truth");
  if (!parsed) return propagate<SubjectTruth>(parsed.error());
  const json& doc = *parsed;
  const std::string_view where = "truth";
  auto schema = requireString(doc, "schema", where);
  if (!schema) return propagate<SubjectTruth>(schema.error());
  if (*schema != kSchema)
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("truth.schema is '{}', expected '{}'", *schema, kSchema));
  auto version = requireNumber(doc, "schema_version", where);
  if (!version) return propagate<SubjectTruth>(version.error());
  if (static_cast<int>(*version) != kTruthSchemaVersion)
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("truth.schema_version is {}, this exofit reads {}", *version,
                            kTruthSchemaVersion));
  auto units = requireString(doc, "units", where);
  if (!units) return propagate<SubjectTruth>(units.error());
  if (*units != "mm")
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("truth.units is '{}', expected 'mm'", *units));

  SubjectTruth t;
  auto id = requireString(doc, "subject_id", where);
  auto side = requireString(doc, "side", where);
  auto meshUnit = requireString(doc, "mesh_unit", where);
  auto frame = requireRigid(doc, "body_from_mesh", where);
  for (const auto* r : {&id, &side, &meshUnit})
    if (!*r) return propagate<SubjectTruth>(r->error());
  if (!frame) return propagate<SubjectTruth>(frame.error());
  t.subjectId = *id;
  t.generator = doc.value("generator", "");
  const auto parsedSide = parseSide(*side);
  const auto parsedUnit = parseUnit(*meshUnit);
  if (!parsedSide) return fail(ErrorCode::SchemaMismatch, "truth.side must be 'left' or 'right'");
  if (!parsedUnit)
    return fail(ErrorCode::SchemaMismatch, "truth.mesh_unit must be mm, cm, dm or m");
  t.side = *parsedSide;
  t.meshUnit = *parsedUnit;
  t.bodyFromMesh = *frame;

  auto joints = requireField(doc, "joint_centres_mm", where);
  if (!joints) return propagate<SubjectTruth>(joints.error());
  const std::string_view jw = "truth.joint_centres_mm";
  Eigen::Vector3d* slots[] = {&t.joints.scMm, &t.joints.ghMm, &t.joints.elbowMm, &t.joints.wristMm};
  const char* names[] = {"SC", "GH", "elbow", "wrist"};
  for (int i = 0; i < 4; ++i) {
    auto p = requireVec3(**joints, names[i], jw);
    if (!p) return propagate<SubjectTruth>(p.error());
    *slots[i] = *p;
  }
  if (doc.contains("landmarks_mm")) {
    for (const auto& [name, value] : doc["landmarks_mm"].items()) {
      const auto lid = parseLandmark(name);
      if (!lid)
        return fail(ErrorCode::SchemaMismatch,
                    fmt::format("truth.landmarks_mm.{} is not a landmark name", name));
      auto p = requireVec3(doc["landmarks_mm"], name, "truth.landmarks_mm");
      if (!p) return propagate<SubjectTruth>(p.error());
      t.landmarksMm[*lid] = *p;
    }
  }
  if (doc.contains("points_mm"))
    for (const auto& [name, value] : doc["points_mm"].items()) {
      auto p = requireVec3(doc["points_mm"], name, "truth.points_mm");
      if (!p) return propagate<SubjectTruth>(p.error());
      t.pointsMm[name] = *p;
    }
  if (doc.contains("axes")) {
    AxisSet axes;
    for (const auto& [name, i] : kAxisNames) {
      auto a = requireField(doc["axes"], name, "truth.axes");
      if (!a) return propagate<SubjectTruth>(a.error());
      const std::string aw = fmt::format("truth.axes.{}", name);
      auto p = requireVec3(**a, "point_mm", aw);
      auto d = requireVec3(**a, "direction", aw);
      if (!p) return propagate<SubjectTruth>(p.error());
      if (!d) return propagate<SubjectTruth>(d.error());
      if (d->norm() < 1e-9) return fail(ErrorCode::SchemaMismatch, aw + ".direction is zero");
      axisAt(axes, i) = Axis{.pointMm = *p, .direction = d->normalized()};
    }
    t.axes = axes;
  }
  if (doc.contains("dimensions_mm")) {
    SubjectDimensions d;
    double* slotsD[] = {&d.d1Mm, &d.d2Mm, &d.d3Mm, &d.d4Mm, &d.tMm};
    const char* namesD[] = {"d1", "d2", "d3", "d4", "t"};
    for (int i = 0; i < 5; ++i) {
      auto v = requireNumber(doc["dimensions_mm"], namesD[i], "truth.dimensions_mm");
      if (!v) return propagate<SubjectTruth>(v.error());
      *slotsD[i] = *v;
    }
    t.dimensions = d;
  }
  try {
    if (doc.contains("pose")) t.pose = doc["pose"].get<std::map<std::string, double>>();
    if (doc.contains("parameters"))
      t.parameters = doc["parameters"].get<std::map<std::string, double>>();
    if (doc.contains("provenance"))
      t.provenance = doc["provenance"].get<std::map<std::string, std::string>>();
  } catch (const json::exception& e) {
    return fail(
        ErrorCode::SchemaMismatch,
        fmt::format("truth.pose/parameters/provenance have a mistyped value ({})", e.what()));
  }
  return t;
}

Result<SubjectTruth> readTruth(const std::filesystem::path& path) {
  auto text = readWholeFile(path);
  if (!text) return propagate<SubjectTruth>(text.error());
  auto truth = truthFromJson(*text);
  if (!truth) return propagate<SubjectTruth>(withContext(truth.error(), path.string()));
  return truth;
}

Status writeTruth(const std::filesystem::path& path, const SubjectTruth& truth) {
  return writeFileAtomically(path, truthToJson(truth));
}

}  // namespace exofit::io
