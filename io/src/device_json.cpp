// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/device_json.h"

#include <fmt/format.h>

#include <cmath>

#include "device_json_detail.h"
#include "exofit/core/atomic_file.h"
#include "file_access.h"
#include "json_support.h"

namespace exofit::io {

namespace detail {

namespace {

using nlohmann::json;

// Reads object[key] into `out` when present (or fails when `fields` requires it).
Status readNumber(const json& object, std::string_view key, std::string_view where,
                  DeviceFields fields, double& out) {
  if (!object.contains(key) && fields == DeviceFields::DefaultsAllowed) return {};
  auto v = requireNumber(object, key, where);
  if (!v) return std::unexpected(asParameterError(v.error()));
  out = *v;
  return {};
}

// Reads an optional sub-object, or fails when it is required / not an object.
Result<const json*> subObject(const json& object, std::string_view key, std::string_view where,
                              DeviceFields fields) {
  if (!object.contains(key)) {
    if (fields == DeviceFields::DefaultsAllowed) return nullptr;
    return fail(ErrorCode::InvalidParameters, fmt::format("missing field {}.{}", where, key));
  }
  const json& sub = object.at(std::string(key));
  if (!sub.is_object())
    return fail(ErrorCode::InvalidParameters,
                fmt::format("{}.{} must be a JSON object", where, key));
  return &sub;
}

json rangeJson(const JointRange& r) {
  return {{"min", degrees(r.minRad)}, {"max", degrees(r.maxRad)}};
}

}  // namespace

Error asParameterError(Error error) {
  if (error.code == ErrorCode::SchemaMismatch) error.code = ErrorCode::InvalidParameters;
  return error;
}

Status refuseUnknownKeys(const json& object, std::initializer_list<std::string_view> known,
                         std::string_view where) {
  for (const auto& [key, value] : object.items()) {
    bool found = false;
    for (std::string_view k : known) found |= k == key;
    if (!found)
      return fail(ErrorCode::InvalidParameters, fmt::format("unknown field {}.{} (known: {})",
                                                            where, key, fmt::join(known, ", ")));
  }
  return {};
}

Status requireMmDegUnits(const json& doc, std::string_view where) {
  auto units = requireField(doc, "units", where);
  if (!units) return std::unexpected(asParameterError(units.error()));
  const std::string unitsWhere = fmt::format("{}.units", where);
  if (auto s = refuseUnknownKeys(**units, {"length", "angle"}, unitsWhere); !s) return s;
  auto length = requireString(**units, "length", unitsWhere);
  auto angle = requireString(**units, "angle", unitsWhere);
  if (!length) return std::unexpected(asParameterError(length.error()));
  if (!angle) return std::unexpected(asParameterError(angle.error()));
  if (*length != "mm")
    return fail(ErrorCode::InvalidParameters,
                fmt::format("{}.length is '{}'; exofit files give lengths in 'mm' (convert the "
                            "values and set \"length\": \"mm\")",
                            unitsWhere, *length));
  if (*angle != "deg")
    return fail(ErrorCode::InvalidParameters,
                fmt::format("{}.angle is '{}'; exofit files give angles in 'deg' (convert the "
                            "values and set \"angle\": \"deg\")",
                            unitsWhere, *angle));
  return {};
}

json deviceObjectJson(const DeviceConfig& c) {
  json ranges = json::object();
  for (int i = 0; i < kJointCount; ++i)
    ranges[std::string(jointName(i))] = rangeJson(c.jointRanges[static_cast<size_t>(i)]);
  const DesignOffsets& o = c.offsets;
  return {
      {"offsets_mm",
       {{"y1", o.y1Mm},
        {"c2", o.c2Mm},
        {"h1", o.h1Mm},
        {"e1", o.e1Mm},
        {"a1", o.a1Mm},
        {"a2", o.a2Mm}}},
      {"ring",
       {{"position_fraction", c.ringPositionFraction}, {"clearance_mm", c.ringClearanceMm}}},
      {"joint_ranges_deg", ranges},
      {"no_clavicle_lock", std::string(clavicleLockName(c.noClavicleLock))},
      {"ssm",
       {{"alpha_deg", degrees(c.ssm.alphaRad)},
        {"beta_deg", degrees(c.ssm.betaRad)},
        {"rhombi", c.ssm.rhombi},
        {"sphere_radius_mm", c.ssm.sphereRadiusMm}}},
  };
}

Result<DeviceConfig> parseDeviceObject(const json& object, std::string_view where,
                                       DeviceFields fields) {
  DeviceConfig c;
  if (!object.is_object())
    return fail(ErrorCode::InvalidParameters, fmt::format("{} must be a JSON object", where));

  auto offsets = subObject(object, "offsets_mm", where, fields);
  if (!offsets) return std::unexpected(offsets.error());
  if (*offsets) {
    const std::string w = fmt::format("{}.offsets_mm", where);
    if (auto s = refuseUnknownKeys(**offsets, {"y1", "c2", "h1", "e1", "a1", "a2"}, w); !s)
      return std::unexpected(s.error());
    DesignOffsets& o = c.offsets;
    const std::pair<const char*, double*> slots[] = {{"y1", &o.y1Mm}, {"c2", &o.c2Mm},
                                                     {"h1", &o.h1Mm}, {"e1", &o.e1Mm},
                                                     {"a1", &o.a1Mm}, {"a2", &o.a2Mm}};
    for (const auto& [key, slot] : slots)
      if (auto s = readNumber(**offsets, key, w, fields, *slot); !s)
        return std::unexpected(s.error());
  }

  auto ring = subObject(object, "ring", where, fields);
  if (!ring) return std::unexpected(ring.error());
  if (*ring) {
    const std::string w = fmt::format("{}.ring", where);
    if (auto s = refuseUnknownKeys(**ring, {"position_fraction", "clearance_mm"}, w); !s)
      return std::unexpected(s.error());
    if (auto s = readNumber(**ring, "position_fraction", w, fields, c.ringPositionFraction); !s)
      return std::unexpected(s.error());
    if (auto s = readNumber(**ring, "clearance_mm", w, fields, c.ringClearanceMm); !s)
      return std::unexpected(s.error());
  }

  auto ranges = subObject(object, "joint_ranges_deg", where, fields);
  if (!ranges) return std::unexpected(ranges.error());
  if (*ranges) {
    const std::string w = fmt::format("{}.joint_ranges_deg", where);
    if (auto s = refuseUnknownKeys(**ranges,
                                   {"sc", "abduction", "flexion", "humeral_rotation", "elbow"}, w);
        !s)
      return std::unexpected(s.error());
    for (int i = 0; i < kJointCount; ++i) {
      const std::string name(jointName(i));
      auto joint = subObject(**ranges, name, w, fields);
      if (!joint) return std::unexpected(joint.error());
      if (!*joint) continue;
      const std::string jw = fmt::format("{}.{}", w, name);
      if (auto s = refuseUnknownKeys(**joint, {"min", "max"}, jw); !s)
        return std::unexpected(s.error());
      double minDeg = 0.0, maxDeg = 0.0;
      if (auto s = readNumber(**joint, "min", jw, DeviceFields::AllRequired, minDeg); !s)
        return std::unexpected(s.error());
      if (auto s = readNumber(**joint, "max", jw, DeviceFields::AllRequired, maxDeg); !s)
        return std::unexpected(s.error());
      c.jointRanges[static_cast<size_t>(i)] = JointRange{radians(minDeg), radians(maxDeg)};
    }
  }

  if (object.contains("no_clavicle_lock") || fields == DeviceFields::AllRequired) {
    auto lock = requireString(object, "no_clavicle_lock", where);
    if (!lock) return std::unexpected(asParameterError(lock.error()));
    const auto parsed = parseClavicleLock(*lock);
    if (!parsed)
      return fail(ErrorCode::InvalidParameters,
                  fmt::format("{}.no_clavicle_lock is '{}'; use 'rest' (clavicle link fixed at the "
                              "subject's rest angle) or 'zero' ([PM18] eq. 9 literally)",
                              where, *lock));
    c.noClavicleLock = *parsed;
  }

  auto ssm = subObject(object, "ssm", where, fields);
  if (!ssm) return std::unexpected(ssm.error());
  if (*ssm) {
    const std::string w = fmt::format("{}.ssm", where);
    if (auto s =
            refuseUnknownKeys(**ssm, {"alpha_deg", "beta_deg", "rhombi", "sphere_radius_mm"}, w);
        !s)
      return std::unexpected(s.error());
    double alphaDeg = degrees(c.ssm.alphaRad), betaDeg = degrees(c.ssm.betaRad);
    double rhombi = c.ssm.rhombi;
    if (auto s = readNumber(**ssm, "alpha_deg", w, fields, alphaDeg); !s)
      return std::unexpected(s.error());
    if (auto s = readNumber(**ssm, "beta_deg", w, fields, betaDeg); !s)
      return std::unexpected(s.error());
    if (auto s = readNumber(**ssm, "rhombi", w, fields, rhombi); !s)
      return std::unexpected(s.error());
    if (auto s = readNumber(**ssm, "sphere_radius_mm", w, fields, c.ssm.sphereRadiusMm); !s)
      return std::unexpected(s.error());
    if (rhombi != std::floor(rhombi) || std::abs(rhombi) > 1000.0)
      return fail(ErrorCode::InvalidParameters,
                  fmt::format("{}.rhombi = {} must be a whole number", w, rhombi));
    c.ssm.alphaRad = radians(alphaDeg);
    c.ssm.betaRad = radians(betaDeg);
    c.ssm.rhombi = static_cast<int>(rhombi);
  }
  // A DEVICE.json document also carries its header; the object inside params.json does not.
  const Status known =
      fields == DeviceFields::DefaultsAllowed
          ? refuseUnknownKeys(object,
                              {"offsets_mm", "ring", "joint_ranges_deg", "no_clavicle_lock", "ssm",
                               "schema", "schema_version", "units", "description"},
                              where)
          : refuseUnknownKeys(object,
                              {"offsets_mm", "ring", "joint_ranges_deg", "no_clavicle_lock", "ssm"},
                              where);
  if (!known) return std::unexpected(known.error());
  if (auto s = validateDeviceConfig(c); !s) return std::unexpected(withContext(s.error(), where));
  return c;
}

}  // namespace detail

namespace {
using nlohmann::json;
using namespace detail;
constexpr std::string_view kSchema = "exofit.device";
}  // namespace

std::string deviceConfigToJson(const DeviceConfig& config) {
  json doc = {{"schema", kSchema},
              {"schema_version", kDeviceSchemaVersion},
              {"units", {{"length", "mm"}, {"angle", "deg"}}}};
  doc.update(deviceObjectJson(config));
  return doc.dump(1) + "\n";
}

Result<DeviceConfig> deviceConfigFromJson(std::string_view text) {
  auto parsed = parseJson(text, "device");
  if (!parsed) return std::unexpected(parsed.error());
  const json& doc = *parsed;
  const std::string_view where = "device";
  if (!doc.is_object())
    return fail(ErrorCode::SchemaMismatch, "device: the document must be a JSON object");
  auto schema = requireString(doc, "schema", where);
  if (!schema) return std::unexpected(schema.error());
  if (*schema != kSchema)
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("device.schema is '{}', expected '{}'", *schema, kSchema));
  auto version = requireNumber(doc, "schema_version", where);
  if (!version) return std::unexpected(version.error());
  if (*version != kDeviceSchemaVersion)
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("device.schema_version is {}, this exofit reads {}", *version,
                            kDeviceSchemaVersion));
  if (auto s = requireMmDegUnits(doc, where); !s) return std::unexpected(s.error());
  if (doc.contains("description") && !doc["description"].is_string())
    return fail(ErrorCode::InvalidParameters, "device.description must be a string");
  return parseDeviceObject(doc, where, DeviceFields::DefaultsAllowed);
}

Result<DeviceConfig> readDeviceConfig(const std::filesystem::path& path) {
  auto text = readWholeFile(path);
  if (!text) return std::unexpected(text.error());
  auto config = deviceConfigFromJson(*text);
  if (!config) return std::unexpected(withContext(config.error(), path.string()));
  return config;
}

Status writeDeviceConfig(const std::filesystem::path& path, const DeviceConfig& config) {
  return writeFileAtomically(path, deviceConfigToJson(config));
}

}  // namespace exofit::io
