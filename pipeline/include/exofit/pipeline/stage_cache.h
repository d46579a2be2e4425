// SPDX-License-Identifier: GPL-3.0-or-later
// The design pipeline's cache: a stage is skipped when what it read and how it was asked are
// unchanged and every file it wrote is still there, byte for byte. One record per stage in
// DIR/.cache/<stage>.json: the key and the SHA-256 of each output.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "exofit/core/error.h"

namespace exofit::pipeline {

// What a stage's result depends on, as named parts (file digests, option values, the exofit
// version). The key is the SHA-256 of the parts in the order given.
class StageKey {
 public:
  explicit StageKey(std::string stage);
  // Adds a named text part (an option value, a version).
  StageKey& add(std::string_view name, std::string_view value);
  // Adds the SHA-256 of a file's bytes under `name`. Errors: as io::sha256File.
  Status addFile(std::string_view name, const std::filesystem::path& path);
  // The stage name.
  const std::string& stage() const { return stage_; }
  // 64 hex digits.
  std::string digest() const;

 private:
  std::string stage_;
  std::vector<std::pair<std::string, std::string>> parts_;
};

// The cache records of one output folder.
class StageCache {
 public:
  // Records live in `outDir`/.cache; output paths are stored relative to `outDir`.
  explicit StageCache(std::filesystem::path outDir);

  // True when `key`'s stage has a record with the same digest and every output it lists exists
  // with the recorded SHA-256.
  bool isFresh(const StageKey& key) const;

  // The outputs recorded for a fresh stage (relative to the output folder); empty otherwise.
  std::vector<std::filesystem::path> recordedOutputs(const StageKey& key) const;

  // Records that `key`'s stage wrote `outputs` (paths inside the output folder). Errors:
  // OutputWriteFailed, FileNotFound (an output is missing).
  Status record(const StageKey& key, const std::vector<std::filesystem::path>& outputs) const;

  // Forgets a stage (before it runs, so a crash midway cannot leave a stale record).
  void invalidate(std::string_view stage) const;

 private:
  std::filesystem::path outDir_;
};

}  // namespace exofit::pipeline
