// SPDX-License-Identifier: GPL-3.0-or-later
// The closed skins of a design run, kept between runs (internal to pipeline). Closing a scan
// can cost most of the parts stage (the alpha wrap: 49 s on subject_a) and depends only on the
// scan and the closure options, not on the landmarks; a re-run after a landmark override reads
// it back instead. Files `DIR/.cache/skin-CLOSURE.bin` (docs/formats.md): a text header with
// the key, the counts, the SkinReport and the payload's SHA-256, then the vertices as
// little-endian float64 and the faces as int32, so the skin read back is bit-identical.
#pragma once

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "exofit/cadgen/exoskeleton_parts.h"
#include "exofit/cadgen/skin_surface.h"
#include "exofit/core/error.h"

namespace exofit::pipeline::detail {

// The skin stored at `path` under `key`; nullopt when the file is missing, holds another key,
// or does not read back whole (truncated, payload hash differs): the caller then closes the
// scan again and overwrites it.
std::optional<cadgen::SkinSurface> readSkinCache(const std::filesystem::path& path,
                                                 const std::string& key);

// Stores `skin` at `path` under `key`, atomically. Errors: OutputWriteFailed.
Status writeSkinCache(const std::filesystem::path& path, const std::string& key,
                      const cadgen::SkinSurface& skin);

// The skin distances at lattice nodes that earlier runs' parts needed
// (cadgen::SkinNodeStore), stored beside the skin as `DIR/.cache/skin-CLOSURE.nodes.bin`: a
// re-run after an override rebuilds its parts from them, asking the skin only for nodes no
// earlier run reached (those queries were two thirds of the parts stage). The file holds a text
// header (key, block count, payload SHA-256), then per block its spacing (float64), index
// (3 × int32), a mask of the nodes that hold a value (8 × uint64) and those values (float32);
// docs/formats.md.
// Adds the stored blocks to `store` when the file holds `key` and reads back whole; returns the
// number of nodes added (0 on a miss).
long long readNodeCache(const std::filesystem::path& path, const std::string& key,
                        cadgen::SkinNodeStore& store);

// Stores every block of `store` at `path` under `key`, atomically. Errors: OutputWriteFailed.
Status writeNodeCache(const std::filesystem::path& path, const std::string& key,
                      const cadgen::SkinNodeStore& store);

// Opaque bytes kept between runs under `key` (the landmark stage's body frame,
// `DIR/.cache/body-frame.bin`): the magic line, a header with the key and the payload's SHA-256,
// the bytes. Nothing when the file is missing, holds another key or does not read back whole.
std::optional<std::string> readKeptBytes(const std::filesystem::path& path, std::string_view magic,
                                         const std::string& key);

// Stores `bytes` at `path` under `key`, atomically. Errors: OutputWriteFailed.
Status writeKeptBytes(const std::filesystem::path& path, std::string_view magic,
                      const std::string& key, const std::string& bytes);

// A part built on a kept skin (cadgen::PartMemo), stored as `DIR/.cache/parts-CLOSURE/NAME.bin`
// under the SHA-256 of the skin's key and the part's recipe: a text header (key, counts, the
// gate report and fit statistics, the payload's SHA-256), then the mesh's vertices as float64
// and faces as int32, as the skin's file. A re-run after an override takes every part whose
// recipe the override left alone from here (moving P8: seven of nine).
// The part stored at `path` under `key`; nullopt when missing, of another key, or not whole.
std::optional<cadgen::KeptPart> readPartCache(const std::filesystem::path& path,
                                              const std::string& key);

// Stores `part` at `path` under `key`, atomically. Errors: OutputWriteFailed.
Status writePartCache(const std::filesystem::path& path, const std::string& key,
                      const cadgen::KeptPart& part);

// The parts built on one kept skin, as a cadgen::PartMemo: `DIR/.cache/parts-CLOSURE/`, one
// file per part and version, `NAME-K.bin` with K the first 16 hex digits of the key (the
// SHA-256 of the skin's key and the part's recipe). The last kVersions versions of each part
// used (found or built) are kept, so a re-run that returns to an earlier landmark, or
// alternates two corrections, finds the parts built then instead of the last run's alone.
class PartCacheFolder final : public cadgen::PartMemo {
 public:
  static constexpr int kVersions = 4;
  PartCacheFolder(std::filesystem::path dir, std::string skinKey);
  std::optional<cadgen::KeptPart> find(const std::string& name, const std::string& recipe) override;
  Status keep(const std::string& name, const std::string& recipe,
              const cadgen::KeptPart& part) override;
  // The parts found, and those not found (so built), in the order the threads asked.
  const std::vector<std::string>& reused() const { return reused_; }
  const std::vector<std::string>& built() const { return built_; }
  std::filesystem::path file(const std::string& name, const std::string& recipe) const;

 private:
  std::string key(const std::string& recipe) const;  // the SHA-256, asked once per find or keep
  std::filesystem::path fileOf(const std::string& name, const std::string& key) const;
  void prune(const std::string& name) const;  // all but the kVersions last used
  std::filesystem::path dir_;
  std::string skinKey_;
  std::mutex mutex_;
  std::vector<std::string> reused_, built_;
};

}  // namespace exofit::pipeline::detail
