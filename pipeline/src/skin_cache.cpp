// SPDX-License-Identifier: GPL-3.0-or-later
#include "skin_cache.h"

#include <fmt/format.h>

#include <bit>
#include <cstring>
#include <nlohmann/json.hpp>

#include "exofit/core/atomic_file.h"
#include "exofit/io/file_hash.h"
#include "file_text.h"

namespace exofit::pipeline::detail {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::string_view kMagic = "exofit-skin-cache 1\n";

static_assert(std::endian::native == std::endian::little,
              "the skin cache stores little-endian numbers as the machine has them");

json reportJson(const cadgen::SkinReport& r) {
  return {{"method", r.method},
          {"holes_filled", r.holesFilled},
          {"crossings_repaired", r.crossingsRepaired},
          {"filled_rim_mm", r.filledRimMm},
          {"pieces_dropped", r.piecesDropped},
          {"faces", r.faces},
          {"deviation_p95_mm", r.deviationP95Mm},
          {"deviation_max_mm", r.deviationMaxMm}};
}

cadgen::SkinReport reportFrom(const json& j) {
  cadgen::SkinReport r;
  r.method = j.at("method").get<std::string>();
  r.holesFilled = j.at("holes_filled").get<int>();
  r.crossingsRepaired = j.at("crossings_repaired").get<int>();
  r.filledRimMm = j.at("filled_rim_mm").get<double>();
  r.piecesDropped = j.at("pieces_dropped").get<int>();
  r.faces = j.at("faces").get<long long>();
  r.deviationP95Mm = j.at("deviation_p95_mm").get<double>();
  r.deviationMaxMm = j.at("deviation_max_mm").get<double>();
  return r;
}

}  // namespace

std::optional<cadgen::SkinSurface> readSkinCache(const fs::path& path, const std::string& key) {
  const std::optional<std::string> bytes = readFileText(path);
  if (!bytes || !bytes->starts_with(kMagic)) return std::nullopt;
  const std::size_t headerEnd = bytes->find('\n', kMagic.size());
  if (headerEnd == std::string::npos) return std::nullopt;
  const json header = json::parse(bytes->begin() + std::ptrdiff_t(kMagic.size()),
                                  bytes->begin() + std::ptrdiff_t(headerEnd), nullptr,
                                  /*allow_exceptions=*/false);
  if (header.is_discarded() || !header.is_object()) return std::nullopt;
  try {
    if (header.at("key").get<std::string>() != key) return std::nullopt;
    const long long nv = header.at("vertices").get<long long>();
    const long long nf = header.at("faces").get<long long>();
    const std::string_view payload = std::string_view(*bytes).substr(headerEnd + 1);
    const std::size_t vertexBytes = std::size_t(nv) * 3 * sizeof(double);
    const std::size_t faceBytes = std::size_t(nf) * 3 * sizeof(int);
    if (nv <= 0 || nf <= 0 || payload.size() != vertexBytes + faceBytes ||
        io::sha256Hex(payload) != header.at("payload_sha256").get<std::string>())
      return std::nullopt;
    Mesh mesh;
    mesh.vertices.resize(nv, 3);
    mesh.faces.resize(nf, 3);
    std::memcpy(mesh.vertices.data(), payload.data(), vertexBytes);
    std::memcpy(mesh.faces.data(), payload.data() + vertexBytes, faceBytes);
    Result<cadgen::SkinSurface> skin =
        cadgen::skinSurfaceFromClosedMesh(std::move(mesh), reportFrom(header.at("report")));
    if (!skin) return std::nullopt;
    return std::move(*skin);
  } catch (const json::exception&) {
    return std::nullopt;  // a header without the fields this version writes
  }
}

Status writeSkinCache(const fs::path& path, const std::string& key,
                      const cadgen::SkinSurface& skin) {
  const Mesh& mesh = skin.mesh();
  const std::size_t vertexBytes = std::size_t(mesh.vertexCount()) * 3 * sizeof(double);
  const std::size_t faceBytes = std::size_t(mesh.faceCount()) * 3 * sizeof(int);
  std::string payload(vertexBytes + faceBytes, '\0');
  std::memcpy(payload.data(), mesh.vertices.data(), vertexBytes);
  std::memcpy(payload.data() + vertexBytes, mesh.faces.data(), faceBytes);
  const json header = {{"key", key},
                       {"vertices", mesh.vertexCount()},
                       {"faces", mesh.faceCount()},
                       {"report", reportJson(skin.report())},
                       {"payload_sha256", io::sha256Hex(payload)}};
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec)
    return fail(ErrorCode::OutputWriteFailed,
                fmt::format("{}: cannot create the cache folder ({})", path.parent_path().string(),
                            ec.message()));
  return writeFileAtomically(path, std::string(kMagic) + header.dump() + "\n" + payload);
}

}  // namespace exofit::pipeline::detail
