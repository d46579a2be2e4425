// SPDX-License-Identifier: GPL-3.0-or-later
// File helpers for tests that write, damage and read files: private temporary folders, raw
// bytes, and running a check as an unprivileged user (for permission tests under root).
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace exofit::test {

// A fresh folder under the system temp dir (mode 0755), removed with its content on destruction.
class TempDir {
 public:
  explicit TempDir(std::string_view prefix = "exofit_test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(std::string_view name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// ../shared/data beside the checkout (EXOFIT_SHARED_DATA_DIR): real third-party data that tests
// use when it is there and skip without.
inline const std::filesystem::path kSharedData{EXOFIT_SHARED_DATA_DIR};

// `s` with the first occurrence of `from` replaced by `to`; a test failure when there is none.
std::string replacedOnce(std::string s, const std::string& from, const std::string& to);

// The whole file as bytes (empty when it cannot be read).
std::string readBytes(const std::filesystem::path& path);

// Writes `bytes` to `path`, replacing it.
void writeBytes(const std::filesystem::path& path, std::string_view bytes);

// The path of a fixture in tests/fixtures.
std::filesystem::path fixture(std::string_view name);

// True when the process runs as root (permission bits do not stop it from reading).
bool runningAsRoot();

// Runs `check` in a child process as user and group 65534 (nobody) and returns its exit status
// (0–255), or nullopt when the child could not drop its privileges. Use only async-signal-safe
// work and plain return values inside `check`; no test assertions.
std::optional<int> runAsNobody(const std::function<int()>& check);

}  // namespace exofit::test
