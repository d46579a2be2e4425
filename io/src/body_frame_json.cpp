// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/body_frame_json.h"

#include <fmt/format.h>

#include "file_access.h"
#include "json_support.h"

namespace exofit::io {

namespace {
using nlohmann::json;
using namespace detail;
}  // namespace

std::string frameToJson(const GivenFrame& frame) {
  json doc = {{"schema", "exofit.frame"},
              {"schema_version", kFrameSchemaVersion},
              {"units", "mm"},
              {"body_from_scan", rigidJson(frame.bodyFromScan)}};
  if (frame.side) doc["side"] = std::string(sideName(*frame.side));
  return doc.dump(1) + "\n";
}

Result<GivenFrame> frameFromJson(std::string_view text) {
  auto parsed = parseJson(text, "frame");
  if (!parsed) return std::unexpected(parsed.error());
  const json& j = *parsed;
  auto schema = requireString(j, "schema", "frame");
  if (!schema) return std::unexpected(schema.error());
  GivenFrame out;
  const json* holder = &j;
  std::string where = "frame";
  if (*schema == "exofit.landmarks") {
    auto bf = requireField(j, "body_frame", "landmarks");
    if (!bf) return std::unexpected(bf.error());
    holder = *bf;
    where = "landmarks.body_frame";
  } else if (*schema != "exofit.frame") {
    return fail(ErrorCode::SchemaMismatch,
                fmt::format("frame.schema is '{}', expected 'exofit.frame' (or a landmarks file)",
                            *schema));
  } else {
    auto units = requireString(j, "units", "frame");
    if (!units) return std::unexpected(units.error());
    if (*units != "mm")
      return fail(ErrorCode::SchemaMismatch,
                  fmt::format("frame.units is '{}', expected 'mm'", *units));
  }
  auto t = requireRigid(*holder, "body_from_scan", where);
  if (!t) return std::unexpected(t.error());
  out.bodyFromScan = *t;
  if (holder->contains("side")) {
    const auto s = (*holder)["side"].is_string() ? parseSide((*holder)["side"].get<std::string>())
                                                 : std::nullopt;
    if (!s) return fail(ErrorCode::SchemaMismatch, where + ".side must be 'left' or 'right'");
    out.side = *s;
  }
  return out;
}

Result<GivenFrame> readFrame(const std::filesystem::path& path) {
  auto text = readWholeFile(path);
  if (!text) return std::unexpected(text.error());
  auto f = frameFromJson(*text);
  if (!f) return std::unexpected(withContext(f.error(), path.string()));
  return f;
}

}  // namespace exofit::io
