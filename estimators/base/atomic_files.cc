// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/base/atomic_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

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

AtomicFileWriter::AtomicFileWriter(fs::path path) : path_(std::move(path)) {
  int flags = O_WRONLY | O_CLOEXEC;
  fs::path target = path_;
  if (IsSpecialFile(path_)) {
    if (fs::is_directory(path_)) {
      throw std::runtime_error("cannot write '" + path_.string() + "': it is a folder");
    }
    // Opened without blocking (a FIFO nobody reads is refused, not waited for),
    // then written blocking, as a pipe needs.
    flags |= O_NONBLOCK;
  } else {
    temporary_ = path_.string() + ".tmp." + std::to_string(static_cast<long>(::getpid()));
    target = temporary_;
    flags |= O_CREAT | O_TRUNC;
  }
  fd_ = ::open(target.c_str(), flags, 0644);
  if (fd_ < 0) Fail(errno);
  if ((flags & O_NONBLOCK) != 0 &&
      ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK) != 0) {
    Fail(errno);
  }
}

AtomicFileWriter::~AtomicFileWriter() { Discard(); }

void AtomicFileWriter::Write(std::string_view text) {
  if (const int error = WriteAll(fd_, text); error != 0) Fail(error);
}

void AtomicFileWriter::Commit() {
  // close reports what a network file system defers.
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) Fail(errno);
  if (temporary_.empty()) return;
  std::error_code ec;
  fs::rename(temporary_, path_, ec);
  if (ec) {
    const std::string message = "cannot rename '" + temporary_.string() + "' to '" +
                                path_.string() + "': " + ec.message();
    Discard();
    throw std::runtime_error(message);
  }
  temporary_.clear();
}

void AtomicFileWriter::Fail(int error) {
  Discard();
  FailWrite(path_, error);
}

void AtomicFileWriter::Discard() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (temporary_.empty()) return;
  std::error_code ignored;
  fs::remove(temporary_, ignored);
  temporary_.clear();
}

void WriteFileAtomically(const fs::path& path, const std::string& content) {
  AtomicFileWriter writer(path);
  writer.Write(content);
  writer.Commit();
}

}  // namespace mpcal
