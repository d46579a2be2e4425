// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace exofit {

namespace fs = std::filesystem;

namespace {

fs::path temporaryBeside(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // A leading dot keeps the temporary out of globs; pid and counter keep parallel runs apart.
  return dir / fmt::format(".{}.tmp{}-{}", target.filename().string(), ::getpid(), counter++);
}

Error writeError(const fs::path& path, std::string_view what) {
  return Error{ErrorCode::OutputWriteFailed,
               fmt::format("{}: cannot {} ({})", path.string(), what, std::strerror(errno))};
}

}  // namespace

Status writeFileAtomically(const fs::path& path, std::string_view bytes) {
  AtomicOutputPath out(path);
  const int fd = ::open(out.temporary().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return std::unexpected(writeError(path, "create the output file"));
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const Error e = writeError(path, "write");
      ::close(fd);
      return std::unexpected(e);
    }
    done += static_cast<size_t>(n);
  }
  if (::close(fd) != 0) return std::unexpected(writeError(path, "close"));
  return out.commit();
}

AtomicOutputPath::AtomicOutputPath(fs::path target)
    : target_(std::move(target)), temporary_(temporaryBeside(target_)) {}

AtomicOutputPath::~AtomicOutputPath() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temporary_, ec);
  }
}

Status AtomicOutputPath::commit() {
  std::error_code ec;
  if (!fs::exists(temporary_, ec))
    return fail(ErrorCode::OutputWriteFailed,
                fmt::format("{}: the writer produced no file", target_.string()));
  if (std::rename(temporary_.c_str(), target_.c_str()) != 0)
    return std::unexpected(writeError(target_, "rename the temporary file into place"));
  committed_ = true;
  return {};
}

bool sameFile(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
}

}  // namespace exofit
