// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/base/atomic_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace mpcal {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void FailWrite(const fs::path& path, int error) {
  throw std::runtime_error("cannot write '" + path.string() +
                           "': " + std::strerror(error));
}

// Writes all of `content` to `fd`; the errno of the first failure, or 0.
int WriteAll(int fd, std::string_view content) {
  while (!content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    content.remove_prefix(static_cast<std::size_t>(n));
  }
  return 0;
}

// The file opened for writing, its content written and closed; the errno of the
// first failure, or 0. (close reports what a network file system defers.)
int WriteFile(const fs::path& path, int flags, const std::string& content) {
  const int fd = ::open(path.c_str(), flags | O_WRONLY | O_CLOEXEC, 0644);
  if (fd < 0) return errno;
  int error = 0;
  // Opened without blocking (a FIFO nobody reads is refused, not waited for), then
  // written blocking, as a pipe needs.
  if ((flags & O_NONBLOCK) != 0 &&
      ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK) != 0) {
    error = errno;
  }
  if (error == 0) error = WriteAll(fd, content);
  if (::close(fd) != 0 && error == 0) error = errno;
  return error;
}

void WriteThrough(const fs::path& path, const std::string& content) {
  if (fs::is_directory(path)) {
    throw std::runtime_error("cannot write '" + path.string() + "': it is a folder");
  }
  if (const int error = WriteFile(path, O_NONBLOCK, content); error != 0) {
    FailWrite(path, error);
  }
}

}  // namespace

void EnsureDirectory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    throw std::runtime_error("cannot create output folder '" + dir.string() +
                             "': " + ec.message());
  }
}

bool IsSpecialFile(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  return fs::exists(status) && !fs::is_regular_file(status);
}

bool SameFile(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec) && !ec;
}

void WriteFileAtomically(const fs::path& path, const std::string& content) {
  if (IsSpecialFile(path)) return WriteThrough(path, content);
  const fs::path temporary =
      path.string() + ".tmp." + std::to_string(static_cast<long>(::getpid()));
  if (const int error = WriteFile(temporary, O_CREAT | O_TRUNC, content); error != 0) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    FailWrite(path, error);
  }
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw std::runtime_error("cannot rename '" + temporary.string() + "' to '" +
                             path.string() + "': " + ec.message());
  }
}

}  // namespace mpcal
