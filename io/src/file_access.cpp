// SPDX-License-Identifier: GPL-3.0-or-later
#include "file_access.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace exofit::io::detail {

namespace fs = std::filesystem;

Result<std::uintmax_t> checkInputFile(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status))
    return fail(ErrorCode::FileNotFound, fmt::format("{}: no such file", path.string()));
  if (!fs::is_regular_file(status))
    return fail(ErrorCode::NotARegularFile,
                fmt::format("{}: is a {}, not a file", path.string(),
                            fs::is_directory(status) ? "directory" : "special file"));
  if (::access(path.c_str(), R_OK) != 0)
    return fail(ErrorCode::FileUnreadable,
                fmt::format("{}: cannot be read ({})", path.string(), std::strerror(errno)));
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec)
    return fail(ErrorCode::FileUnreadable,
                fmt::format("{}: cannot read its size ({})", path.string(), ec.message()));
  if (size == 0)
    return fail(ErrorCode::EmptyFile, fmt::format("{}: file is empty (0 bytes)", path.string()));
  return size;
}

Result<std::string> readWholeFile(const fs::path& path) {
  const Result<std::uintmax_t> size = checkInputFile(path);
  if (!size) return std::unexpected(size.error());
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    return fail(ErrorCode::FileUnreadable,
                fmt::format("{}: cannot be opened ({})", path.string(), std::strerror(errno)));
  std::string bytes(static_cast<size_t>(*size), '\0');
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<size_t>(n);
  }
  ::close(fd);
  if (done != bytes.size())
    return fail(ErrorCode::FileUnreadable,
                fmt::format("{}: read {} of {} bytes", path.string(), done, bytes.size()));
  return bytes;
}

}  // namespace exofit::io::detail
