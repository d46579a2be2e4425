// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/pipeline/stage_cache.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "exofit/core/atomic_file.h"
#include "exofit/io/file_hash.h"
#include "file_text.h"

namespace exofit::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

StageKey::StageKey(std::string stage) : stage_(std::move(stage)) {}

StageKey& StageKey::add(std::string_view name, std::string_view value) {
  parts_.emplace_back(std::string(name), std::string(value));
  return *this;
}

Status StageKey::addFile(std::string_view name, const fs::path& path) {
  auto digest = io::sha256File(path);
  if (!digest) return std::unexpected(digest.error());
  parts_.emplace_back(std::string(name), "sha256:" + *digest);
  return {};
}

std::string StageKey::digest() const {
  // Length-prefixed so that no two part lists serialise alike.
  std::string text = fmt::format("{}:{}\n", stage_.size(), stage_);
  for (const auto& [name, value] : parts_)
    text += fmt::format("{}:{}={}:{}\n", name.size(), name, value.size(), value);
  return io::sha256Hex(text);
}

namespace {

fs::path recordPath(const fs::path& outDir, std::string_view stage) {
  return outDir / ".cache" / (std::string(stage) + ".json");
}

std::optional<json> readRecord(const fs::path& path) {
  const std::optional<std::string> text = detail::readFileText(path);
  if (!text) return std::nullopt;
  json doc = json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object() || !doc.contains("key") || !doc.contains("outputs") ||
      !doc["key"].is_string() || !doc["outputs"].is_object())
    return std::nullopt;
  return doc;
}

}  // namespace

StageCache::StageCache(fs::path outDir) : outDir_(std::move(outDir)) {}

bool StageCache::isFresh(const StageKey& key) const {
  const auto doc = readRecord(recordPath(outDir_, key.stage()));
  if (!doc || (*doc)["key"].get<std::string>() != key.digest()) return false;
  for (const auto& [relative, digest] : (*doc)["outputs"].items()) {
    if (!digest.is_string()) return false;
    const auto actual = io::sha256File(outDir_ / relative);
    if (!actual || *actual != digest.get<std::string>()) return false;
  }
  return true;
}

std::vector<fs::path> StageCache::recordedOutputs(const StageKey& key) const {
  std::vector<fs::path> outputs;
  if (!isFresh(key)) return outputs;
  const auto doc = readRecord(recordPath(outDir_, key.stage()));
  for (const auto& [relative, digest] : (*doc)["outputs"].items()) outputs.emplace_back(relative);
  return outputs;
}

Status StageCache::record(const StageKey& key, const std::vector<fs::path>& outputs) const {
  json files = json::object();
  for (const fs::path& output : outputs) {
    const fs::path relative = output.is_absolute() ? output.lexically_relative(outDir_) : output;
    auto digest = io::sha256File(outDir_ / relative);
    if (!digest) return std::unexpected(digest.error());
    files[relative.generic_string()] = *digest;
  }
  const json doc = {{"stage", key.stage()}, {"key", key.digest()}, {"outputs", files}};
  std::error_code ec;
  fs::create_directories(outDir_ / ".cache", ec);
  if (ec)
    return fail(ErrorCode::OutputWriteFailed,
                fmt::format("{}: cannot create the cache folder ({})",
                            (outDir_ / ".cache").string(), ec.message()));
  return writeFileAtomically(recordPath(outDir_, key.stage()), doc.dump(1) + "\n");
}

void StageCache::invalidate(std::string_view stage) const {
  std::error_code ec;
  fs::remove(recordPath(outDir_, stage), ec);
}

}  // namespace exofit::pipeline
