// SPDX-License-Identifier: GPL-3.0-or-later
#include "json_support.h"

#include <fmt/format.h>

#include <cmath>

namespace exofit::io::detail {

nlohmann::json vec3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json rigidJson(const Rigid3& t) {
  nlohmann::json rows = nlohmann::json::array();
  const Eigen::Matrix4d m = t.matrix();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

Result<const nlohmann::json*> requireField(const nlohmann::json& object, std::string_view key,
                                           std::string_view where) {
  if (!object.is_object())
    return fail(ErrorCode::SchemaMismatch, fmt::format("{} must be a JSON object", where));
  const auto it = object.find(key);
  if (it == object.end())
    return fail(ErrorCode::SchemaMismatch, fmt::format("missing field {}.{}", where, key));
  return &*it;
}

Result<double> requireNumber(const nlohmann::json& object, std::string_view key,
                             std::string_view where) {
  auto field = requireField(object, key, where);
  if (!field) return std::unexpected(field.error());
  if (!(*field)->is_number())
    return fail(ErrorCode::SchemaMismatch, fmt::format("{}.{} must be a number", where, key));
  const double v = (*field)->get<double>();
  if (!std::isfinite(v))
    return fail(ErrorCode::NonFiniteValue, fmt::format("{}.{} is not finite", where, key));
  return v;
}

Result<std::string> requireString(const nlohmann::json& object, std::string_view key,
                                  std::string_view where) {
  auto field = requireField(object, key, where);
  if (!field) return std::unexpected(field.error());
  if (!(*field)->is_string())
    return fail(ErrorCode::SchemaMismatch, fmt::format("{}.{} must be a string", where, key));
  return (*field)->get<std::string>();
}

Result<Eigen::Vector3d> requireVec3(const nlohmann::json& object, std::string_view key,
                                    std::string_view where) {
  auto field = requireField(object, key, where);
  if (!field) return std::unexpected(field.error());
  const nlohmann::json& a = **field;
  if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number())
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("{}.{} must be an array of 3 numbers", where, key));
  const Eigen::Vector3d v(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
  if (!v.allFinite())
    return fail(ErrorCode::NonFiniteValue, fmt::format("{}.{} is not finite", where, key));
  return v;
}

Result<Rigid3> requireRigid(const nlohmann::json& object, std::string_view key,
                            std::string_view where) {
  auto field = requireField(object, key, where);
  if (!field) return std::unexpected(field.error());
  const nlohmann::json& rows = **field;
  Eigen::Matrix4d m;
  const auto bad = [&] {
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("{}.{} must be a 4×4 array of numbers (rows)", where, key));
  };
  if (!rows.is_array() || rows.size() != 4) return bad();
  for (int r = 0; r < 4; ++r) {
    if (!rows[r].is_array() || rows[r].size() != 4) return bad();
    for (int c = 0; c < 4; ++c) {
      if (!rows[r][c].is_number()) return bad();
      m(r, c) = rows[r][c].get<double>();
    }
  }
  if (!m.allFinite())
    return fail(ErrorCode::NonFiniteValue, fmt::format("{}.{} is not finite", where, key));
  const Eigen::Matrix3d rot = m.topLeftCorner<3, 3>();
  if (!isProperRotation(rot, 1e-6) || (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    return fail(
        ErrorCode::SchemaMismatch,
        fmt::format("{}.{} is not a rigid transform (rotation not orthonormal)", where, key));
  return makeRigid(rot, m.topRightCorner<3, 1>());
}

Result<nlohmann::json> parseJson(std::string_view text, std::string_view what) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    return fail(ErrorCode::MalformedFile, fmt::format("{}: not valid JSON ({})", what, e.what()));
  }
}

}  // namespace exofit::io::detail
