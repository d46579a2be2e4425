// SPDX-License-Identifier: GPL-3.0-or-later
#include "skin_cache.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <tuple>
#include <vector>

#include "exofit/core/atomic_file.h"
#include "exofit/io/file_hash.h"
#include "file_text.h"

namespace exofit::pipeline::detail {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::string_view kMagic = "exofit-skin-cache 1\n";
constexpr std::string_view kNodesMagic = "exofit-skin-nodes 1\n";
constexpr std::string_view kPartMagic = "exofit-part-cache 1\n";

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

// A cache file: the magic line, a JSON header line, the payload. The file's bytes and header
// when it can be read, starts with `magic`, its header is a JSON object holding `key`, and the
// payload's SHA-256 is the header's; nullopt otherwise.
struct Framed {
  std::string bytes;
  json header;
  std::size_t payloadAt = 0;
  std::string_view payload() const { return std::string_view(bytes).substr(payloadAt); }
};

std::optional<Framed> readFramed(const fs::path& path, std::string_view magic,
                                 const std::string& key) {
  std::optional<std::string> read = readFileText(path);
  if (!read) return std::nullopt;
  std::string& bytes = *read;
  if (!bytes.starts_with(magic)) return std::nullopt;
  const std::size_t headerEnd = bytes.find('\n', magic.size());
  if (headerEnd == std::string::npos) return std::nullopt;
  json header = json::parse(bytes.begin() + std::ptrdiff_t(magic.size()),
                            bytes.begin() + std::ptrdiff_t(headerEnd), nullptr,
                            /*allow_exceptions=*/false);
  if (header.is_discarded() || !header.is_object()) return std::nullopt;
  const auto k = header.find("key");
  const auto sha = header.find("payload_sha256");
  if (k == header.end() || !k->is_string() || k->get<std::string>() != key || sha == header.end() ||
      !sha->is_string())
    return std::nullopt;
  if (io::sha256Hex(std::string_view(bytes).substr(headerEnd + 1)) != sha->get<std::string>())
    return std::nullopt;
  return Framed{std::move(bytes), std::move(header), headerEnd + 1};
}

Status writeFramed(const fs::path& path, std::string_view magic, json header,
                   const std::string& payload) {
  header["payload_sha256"] = io::sha256Hex(payload);
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec)
    return fail(ErrorCode::OutputWriteFailed,
                fmt::format("{}: cannot create the cache folder ({})", path.parent_path().string(),
                            ec.message()));
  return writeFileAtomically(path, std::string(magic) + header.dump() + "\n" + payload);
}

// A stored block is the node store's packed form (cadgen::SkinNodeStore): spacing (float64),
// index (3 × int32), which of its 512 nodes hold a value (8 × uint64, bit s of word s / 64),
// then those values (float32) in slot order. Nodes sit sparsely in a block (a part's narrow
// band, its mesher's corner samples 8 voxels apart): on subject_a 4.3 M values fill 7 % of
// their blocks' slots.

// A mesh's vertices (float64) and faces (int32), as the machine holds them.
std::string meshBytes(const Mesh& mesh) {
  const std::size_t vertexBytes = std::size_t(mesh.vertexCount()) * 3 * sizeof(double);
  const std::size_t faceBytes = std::size_t(mesh.faceCount()) * 3 * sizeof(int);
  std::string payload(vertexBytes + faceBytes, '\0');
  std::memcpy(payload.data(), mesh.vertices.data(), vertexBytes);
  std::memcpy(payload.data() + vertexBytes, mesh.faces.data(), faceBytes);
  return payload;
}

// The mesh of `nv` vertices and `nf` faces in `payload`; nullopt when the sizes disagree or a
// face names a vertex that is not there.
std::optional<Mesh> meshFrom(std::string_view payload, long long nv, long long nf) {
  const std::size_t vertexBytes = std::size_t(nv) * 3 * sizeof(double);
  const std::size_t faceBytes = std::size_t(nf) * 3 * sizeof(int);
  if (nv <= 0 || nf <= 0 || payload.size() != vertexBytes + faceBytes) return std::nullopt;
  Mesh mesh;
  mesh.vertices.resize(nv, 3);
  mesh.faces.resize(nf, 3);
  std::memcpy(mesh.vertices.data(), payload.data(), vertexBytes);
  std::memcpy(mesh.faces.data(), payload.data() + vertexBytes, faceBytes);
  if (mesh.faces.minCoeff() < 0 || mesh.faces.maxCoeff() >= nv) return std::nullopt;
  return mesh;
}

// The mesh a file's payload holds, of the header's `vertices` and `faces` counts. Throws
// json::exception when the header lacks them.
std::optional<Mesh> meshFrom(const Framed& framed) {
  return meshFrom(framed.payload(), framed.header.at("vertices").get<long long>(),
                  framed.header.at("faces").get<long long>());
}

// Numbers are written with 17 significant digits (nlohmann), so they read back bit for bit; a
// value that is not finite is written as null, does not read back, and the part is built again.
json optionalJson(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
std::optional<double> optionalFrom(const json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<double>();
}

// A field added to these structs must be added to their JSON below (and kPartMagic's version
// raised), or a part read back would lack it: the sizes (x86-64, libstdc++) tell.
static_assert(sizeof(GateReport) == 200 && sizeof(GateCheck) == 72 && sizeof(FitStatistics) == 88,
              "GateReport, GateCheck or FitStatistics changed: update the part cache's JSON");

json gateJson(const GateReport& g) {
  json checks = json::array();
  for (const GateCheck& c : g.checks)
    checks.push_back({static_cast<int>(c.criterion), static_cast<int>(c.outcome), c.detail,
                      optionalJson(c.measured), optionalJson(c.required)});
  return {{"checks", checks},
          {"counts",
           {g.vertexCount, g.faceCount, g.boundaryEdges, g.nonManifoldEdges, g.nonManifoldVertices,
            g.inconsistentEdges, g.selfIntersectingPairs, g.components, g.thinFaces}},
          {"area", g.areaMm2},
          {"volume", optionalJson(g.volumeMm3)},
          {"min_wall", optionalJson(g.minWallMm)},
          {"thinnest", optionalJson(g.thinnestMm)},
          {"bounds",
           {g.boundsMm.min().x(), g.boundsMm.min().y(), g.boundsMm.min().z(), g.boundsMm.max().x(),
            g.boundsMm.max().y(), g.boundsMm.max().z()}}};
}

GateReport gateFrom(const json& j) {
  GateReport g;
  for (const json& c : j.at("checks")) {
    const int criterion = c.at(0).get<int>(), outcome = c.at(1).get<int>();
    if (criterion < 0 || criterion >= int(std::size(kAllGateCriteria)) || outcome < 0 ||
        outcome > static_cast<int>(CheckOutcome::Skipped))
      throw std::out_of_range("gate check");
    g.checks.push_back({static_cast<GateCriterion>(criterion), static_cast<CheckOutcome>(outcome),
                        c.at(2).get<std::string>(), optionalFrom(c.at(3)), optionalFrom(c.at(4))});
  }
  const json& n = j.at("counts");
  g.vertexCount = n.at(0).get<long long>();
  g.faceCount = n.at(1).get<long long>();
  g.boundaryEdges = n.at(2).get<long long>();
  g.nonManifoldEdges = n.at(3).get<long long>();
  g.nonManifoldVertices = n.at(4).get<long long>();
  g.inconsistentEdges = n.at(5).get<long long>();
  g.selfIntersectingPairs = n.at(6).get<long long>();
  g.components = n.at(7).get<int>();
  g.thinFaces = n.at(8).get<long long>();
  g.areaMm2 = j.at("area").get<double>();
  g.volumeMm3 = optionalFrom(j.at("volume"));
  g.minWallMm = optionalFrom(j.at("min_wall"));
  g.thinnestMm = optionalFrom(j.at("thinnest"));
  const json& b = j.at("bounds");
  g.boundsMm.min() =
      Eigen::Vector3d(b.at(0).get<double>(), b.at(1).get<double>(), b.at(2).get<double>());
  g.boundsMm.max() =
      Eigen::Vector3d(b.at(3).get<double>(), b.at(4).get<double>(), b.at(5).get<double>());
  return g;
}

json fitJson(const FitStatistics& f) {
  return {f.targetGapMm,
          f.toleranceMm,
          f.requiredFraction,
          f.innerAreaMm2,
          f.meanMm,
          f.p5Mm,
          f.p95Mm,
          f.minMm,
          f.maxMm,
          f.fractionWithinTolerance,
          f.passed};
}

FitStatistics fitFrom(const json& j) {
  FitStatistics f;
  double* fields[] = {&f.targetGapMm,
                      &f.toleranceMm,
                      &f.requiredFraction,
                      &f.innerAreaMm2,
                      &f.meanMm,
                      &f.p5Mm,
                      &f.p95Mm,
                      &f.minMm,
                      &f.maxMm,
                      &f.fractionWithinTolerance};
  for (std::size_t k = 0; k < std::size(fields); ++k) *fields[k] = j.at(k).get<double>();
  f.passed = j.at(std::size(fields)).get<bool>();
  return f;
}

}  // namespace

std::optional<cadgen::SkinSurface> readSkinCache(const fs::path& path, const std::string& key) {
  const std::optional<Framed> framed = readFramed(path, kMagic, key);
  if (!framed) return std::nullopt;
  const json& header = framed->header;
  try {
    std::optional<Mesh> mesh = meshFrom(*framed);
    if (!mesh) return std::nullopt;
    Result<cadgen::SkinSurface> skin =
        cadgen::skinSurfaceFromClosedMesh(std::move(*mesh), reportFrom(header.at("report")));
    if (!skin) return std::nullopt;
    return std::move(*skin);
  } catch (const json::exception&) {
    return std::nullopt;  // a header without the fields this version writes
  }
}

Status writeSkinCache(const fs::path& path, const std::string& key,
                      const cadgen::SkinSurface& skin) {
  const Mesh& mesh = skin.mesh();
  const std::string payload = meshBytes(mesh);
  return writeFramed(path, kMagic,
                     {{"key", key},
                      {"vertices", mesh.vertexCount()},
                      {"faces", mesh.faceCount()},
                      {"report", reportJson(skin.report())}},
                     payload);
}

long long readNodeCache(const fs::path& path, const std::string& key,
                        cadgen::SkinNodeStore& store) {
  std::optional<Framed> framed = readFramed(path, kNodesMagic, key);
  if (!framed) return 0;
  const auto count = framed->header.find("blocks");
  if (count == framed->header.end() || !count->is_number_integer()) return 0;
  // The payload is the store's packed form; the store keeps the bytes and reads them in place.
  const std::size_t at = framed->payloadAt;
  return store.adoptPacked(std::move(framed->bytes), at, count->get<long long>()).value_or(0);
}

Status writeNodeCache(const fs::path& path, const std::string& key,
                      const cadgen::SkinNodeStore& store) {
  auto [payload, count] = store.pack();
  return writeFramed(path, kNodesMagic, {{"key", key}, {"blocks", count}}, payload);
}

std::optional<std::string> readKeptBytes(const fs::path& path, std::string_view magic,
                                         const std::string& key) {
  const std::optional<Framed> framed = readFramed(path, magic, key);
  if (!framed) return std::nullopt;
  return std::string(framed->payload());
}

Status writeKeptBytes(const fs::path& path, std::string_view magic, const std::string& key,
                      const std::string& bytes) {
  return writeFramed(path, magic, {{"key", key}}, bytes);
}

std::optional<cadgen::KeptPart> readPartCache(const fs::path& path, const std::string& key) {
  const std::optional<Framed> framed = readFramed(path, kPartMagic, key);
  if (!framed) return std::nullopt;
  const json& header = framed->header;
  try {
    std::optional<Mesh> mesh = meshFrom(*framed);
    if (!mesh) return std::nullopt;
    cadgen::KeptPart part;
    part.mesh = std::move(*mesh);
    part.gate = gateFrom(header.at("gate"));
    if (const json& fit = header.at("fit"); !fit.is_null()) part.fit = fitFrom(fit);
    return part;
  } catch (const std::exception&) {
    return std::nullopt;  // a header without the fields this version writes
  }
}

Status writePartCache(const fs::path& path, const std::string& key, const cadgen::KeptPart& part) {
  return writeFramed(path, kPartMagic,
                     {{"key", key},
                      {"vertices", part.mesh.vertexCount()},
                      {"faces", part.mesh.faceCount()},
                      {"gate", gateJson(part.gate)},
                      {"fit", part.fit ? fitJson(*part.fit) : json(nullptr)}},
                     meshBytes(part.mesh));
}

PartCacheFolder::PartCacheFolder(fs::path dir, std::string skinKey)
    : dir_(std::move(dir)), skinKey_(std::move(skinKey)) {}

std::string PartCacheFolder::key(const std::string& recipe) const {
  return io::sha256Hex(skinKey_ + "\n" + recipe);
}

fs::path PartCacheFolder::file(const std::string& name, const std::string& recipe) const {
  return fileOf(name, key(recipe));
}

fs::path PartCacheFolder::fileOf(const std::string& name, const std::string& key) const {
  return dir_ / (name + "-" + key.substr(0, 16) + ".bin");
}

std::optional<cadgen::KeptPart> PartCacheFolder::find(const std::string& name,
                                                      const std::string& recipe) {
  const std::string k = key(recipe);
  const fs::path path = fileOf(name, k);
  std::optional<cadgen::KeptPart> kept = readPartCache(path, k);
  if (kept) {
    std::error_code ec;  // used now: the last to go (a failure only ages it)
    fs::last_write_time(path, fs::file_time_type::clock::now(), ec);
  }
  const std::lock_guard lock(mutex_);
  (kept ? reused_ : built_).push_back(name);
  return kept;
}

Status PartCacheFolder::keep(const std::string& name, const std::string& recipe,
                             const cadgen::KeptPart& part) {
  const std::string k = key(recipe);
  const fs::path path = fileOf(name, k);
  if (Status s = writePartCache(path, k, part); !s) return s;
  std::error_code ec;  // to the clock's resolution, not the file system's tick
  fs::last_write_time(path, fs::file_time_type::clock::now(), ec);
  prune(name);
  return {};
}

void PartCacheFolder::prune(const std::string& name) const {
  std::error_code ec;
  fs::remove(dir_ / (name + ".bin"), ec);  // the one-version file of builds before 2026-12-24
  std::vector<std::pair<fs::file_time_type, fs::path>> versions;
  const std::string prefix = name + "-";
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string f = it->path().filename().string();
    const bool version =
        f.size() == prefix.size() + 16 + 4 && f.starts_with(prefix) && f.ends_with(".bin") &&
        f.find_first_not_of("0123456789abcdef", prefix.size()) == prefix.size() + 16;
    if (!version) continue;
    std::error_code timeError;
    const fs::file_time_type t = fs::last_write_time(it->path(), timeError);
    if (!timeError) versions.emplace_back(t, it->path());
  }
  std::sort(versions.begin(), versions.end(), std::greater<>());
  for (std::size_t k = kVersions; k < versions.size(); ++k) fs::remove(versions[k].second, ec);
}

}  // namespace exofit::pipeline::detail
