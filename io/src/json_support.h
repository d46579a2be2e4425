// SPDX-License-Identifier: GPL-3.0-or-later
// Helpers shared by the JSON document readers and writers of io (internal).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "exofit/core/error.h"
#include "exofit/core/transform.h"

namespace exofit::io::detail {

nlohmann::json vec3Json(const Eigen::Vector3d& v);
// 4×4 row-major homogeneous matrix.
nlohmann::json rigidJson(const Rigid3& t);

// Field access that turns a missing or mistyped field into SchemaMismatch naming the JSON path
// (`where` is the path of `object`, e.g. "truth.joint_centres_mm").
Result<const nlohmann::json*> requireField(const nlohmann::json& object, std::string_view key,
                                           std::string_view where);
Result<double> requireNumber(const nlohmann::json& object, std::string_view key,
                             std::string_view where);
Result<std::string> requireString(const nlohmann::json& object, std::string_view key,
                                  std::string_view where);
Result<Eigen::Vector3d> requireVec3(const nlohmann::json& object, std::string_view key,
                                    std::string_view where);
// A proper rigid 4×4 (orthonormal rotation, last row 0 0 0 1).
Result<Rigid3> requireRigid(const nlohmann::json& object, std::string_view key,
                            std::string_view where);

// Parses text as JSON; MalformedFile with the parser's position on failure.
Result<nlohmann::json> parseJson(std::string_view text, std::string_view what);

}  // namespace exofit::io::detail
