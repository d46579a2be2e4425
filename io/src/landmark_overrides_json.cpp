// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/landmark_overrides_json.h"

#include <fmt/format.h>

#include "exofit/core/atomic_file.h"
#include "file_access.h"
#include "json_support.h"

namespace exofit::io {

namespace {
using nlohmann::json;
using namespace detail;
constexpr std::string_view kSchema = "exofit.landmark_overrides";
}  // namespace

std::string overridesToJson(const LandmarkOverrides& overrides, const std::string& scanSha256) {
  json points = json::object();
  for (const auto& [id, p] : overrides.positionsMm)
    points[std::string(landmarkName(id))] = vec3Json(p);
  json doc = {{"schema", kSchema},
              {"schema_version", kOverridesSchemaVersion},
              {"units", "mm"},
              {"frame", "scan"},
              {"landmarks_mm", points}};
  if (!scanSha256.empty()) doc["scan_sha256"] = scanSha256;
  return doc.dump(1) + "\n";
}

Result<LandmarkOverrides> overridesFromJson(std::string_view text, std::string* namedSha256) {
  auto parsed = parseJson(text, "overrides");
  if (!parsed) return std::unexpected(parsed.error());
  const json& j = *parsed;
  const std::string_view w = "overrides";
  auto schema = requireString(j, "schema", w);
  if (!schema) return std::unexpected(schema.error());
  if (*schema != kSchema)
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("overrides.schema is '{}', expected '{}'", *schema, kSchema));
  auto version = requireNumber(j, "schema_version", w);
  if (!version) return std::unexpected(version.error());
  if (static_cast<int>(*version) != kOverridesSchemaVersion)
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("overrides.schema_version is {}, this exofit reads {}", *version,
                            kOverridesSchemaVersion));
  auto units = requireString(j, "units", w);
  if (!units) return std::unexpected(units.error());
  if (*units != "mm")
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("overrides.units is '{}'; write the points in mm", *units));
  auto frame = requireString(j, "frame", w);
  if (!frame) return std::unexpected(frame.error());
  if (*frame != "scan")
    return fail(
        ErrorCode::SchemaMismatch,
        fmt::format("overrides.frame is '{}'; points must be in the scan's own frame ('scan')",
                    *frame));
  auto points = requireField(j, "landmarks_mm", w);
  if (!points) return std::unexpected(points.error());
  if (!(*points)->is_object())
    return fail(ErrorCode::SchemaMismatch, "overrides.landmarks_mm must be an object");
  LandmarkOverrides out;
  for (const auto& [name, value] : (*points)->items()) {
    const auto id = parseLandmark(name);
    if (!id)
      return fail(
          ErrorCode::SchemaMismatch,
          fmt::format("overrides.landmarks_mm.{} is not a landmark name (P1 … P11, P4prime)",
                      name));
    auto p = requireVec3(**points, name, "overrides.landmarks_mm");
    if (!p) return std::unexpected(p.error());
    out.positionsMm[*id] = *p;
  }
  if (namedSha256) *namedSha256 = j.value("scan_sha256", "");
  return out;
}

Result<LandmarkOverrides> readOverrides(const std::filesystem::path& path,
                                        std::string* namedSha256) {
  auto text = readWholeFile(path);
  if (!text) return std::unexpected(text.error());
  auto o = overridesFromJson(*text, namedSha256);
  if (!o) return std::unexpected(withContext(o.error(), path.string()));
  o->source = path.string();
  return o;
}

Status writeOverrides(const std::filesystem::path& path, const LandmarkOverrides& overrides,
                      const std::string& scanSha256) {
  return writeFileAtomically(path, overridesToJson(overrides, scanSha256));
}

}  // namespace exofit::io
