// SPDX-License-Identifier: GPL-3.0-or-later
// Outputs are written to a temporary file beside the target and renamed into place, so a reader
// never sees a half-written file and a failed run leaves no partial output.
#pragma once

#include <filesystem>
#include <string_view>

#include "exofit/core/error.h"

namespace exofit {

// Writes `bytes` to `path` atomically. Errors: OutputWriteFailed (folder missing, no
// permission, disk full), naming the path and the system's reason.
Status writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

// For writers that need a path of their own (lib3mf, OpenCV): hands out a temporary path in
// the target's folder; commit() renames it onto the target, and the destructor removes it when
// commit() was never called or failed.
class AtomicOutputPath {
 public:
  explicit AtomicOutputPath(std::filesystem::path target);
  ~AtomicOutputPath();
  AtomicOutputPath(const AtomicOutputPath&) = delete;
  AtomicOutputPath& operator=(const AtomicOutputPath&) = delete;

  // The temporary path to write to.
  const std::filesystem::path& temporary() const { return temporary_; }
  // Renames the temporary onto the target. Errors: OutputWriteFailed.
  Status commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  bool committed_ = false;
};

// True when `a` and `b` name the same existing file (so an output would overwrite an input).
bool sameFile(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace exofit
