// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Output files are written whole or not at all: to a temporary file in the same
// folder, then renamed over the target (rename is atomic on POSIX file systems),
// so a reader or an interruption never sees a truncated summary.csv. A target that
// exists and is not a regular file (a device such as /dev/null, a FIFO, a pipe of
// the shell's) is written through instead: opened and written, never renamed over.

#include <filesystem>
#include <string>
#include <string_view>

namespace mpcal {

// Creates `dir` (and parents) if needed. Throws std::runtime_error naming it.
void EnsureDirectory(const std::filesystem::path& dir);

// Writes `content` to `path` atomically, or through it when it exists and is not a
// regular file. Throws std::runtime_error naming the path and the system's reason
// ("No space left on device", "Permission denied", ...); a temporary is never left.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& content);

// A file written in pieces as WriteFileAtomically writes one: to a temporary that
// is renamed over `path` by Commit (or through `path` when it exists and is not a
// regular file). A writer destroyed before Commit (an exception) removes its
// temporary. Every failure throws std::runtime_error naming `path` and the system's
// reason.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::filesystem::path path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void Write(std::string_view text);
  void Commit();

 private:
  [[noreturn]] void Fail(int error);
  void Discard() noexcept;

  std::filesystem::path path_;
  std::filesystem::path temporary_;  // empty when written through
  int fd_ = -1;
};

// Whether `path` exists and is not a regular file (after following symbolic links).
bool IsSpecialFile(const std::filesystem::path& path);

// Whether `a` and `b` name one existing file however they are spelled (relative,
// with `..`, through a symbolic or a hard link): the same device and inode.
bool SameFile(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace mpcal
