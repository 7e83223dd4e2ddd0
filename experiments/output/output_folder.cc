// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/output/output_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "estimators/base/digest.h"

namespace mpcal::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

[[noreturn]] void FailSystem(const std::string& what, int error) {
  throw std::runtime_error(what + ": " + std::strerror(error));
}

// The pid written in a lock file, or "unknown".
std::string HolderPid(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  return n > 0 ? std::string(text, static_cast<std::size_t>(n)) : "unknown";
}

// Whether `fd` is still the file at `path` (not one a releasing process unlinked).
bool StillThere(int fd, const fs::path& path) {
  struct stat held {
  }, now{};
  return ::fstat(fd, &held) == 0 && ::stat(path.c_str(), &now) == 0 &&
         held.st_dev == now.st_dev && held.st_ino == now.st_ino;
}

// Takes the lock of `dir`: the descriptor of its lock file, the pid written in it.
int TakeLock(const fs::path& dir) {
  const fs::path path = dir / kFolderLockFileName;
  for (;;) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) FailSystem("cannot write '" + path.string() + "'", errno);
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string pid = HolderPid(fd);
      ::close(fd);
      if (error != EWOULDBLOCK) FailSystem("cannot lock '" + path.string() + "'", error);
      throw ConfigError("output folder '" + dir.string() +
                        "' is in use by another mpcal process (pid " + pid +
                        "): wait for it to end, or give another output folder");
    }
    if (!StillThere(fd, path)) {  // released and removed meanwhile: take the new one
      ::close(fd);
      continue;
    }
    const std::string pid = std::to_string(static_cast<long>(::getpid()));
    if (::ftruncate(fd, 0) != 0 ||
        ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
      const int error = errno;
      ::close(fd);
      FailSystem("cannot write '" + path.string() + "'", error);
    }
    return fd;
  }
}

// manifest.json of `dir` as a JSON object; {} when there is none. ConfigError when
// it is there and is not one mpcal wrote.
json ReadManifest(const fs::path& dir) {
  const fs::path path = dir / kManifestFileName;
  if (!fs::exists(path)) return json::object();
  std::ifstream in(path, std::ios::binary);
  json manifest = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!manifest.is_object() ||
      !(manifest.contains("outputs") || manifest.contains("mpcal_version"))) {
    throw ConfigError("'" + path.string() +
                      "' is not a manifest mpcal wrote, and every command rewrites it: "
                      "move it away, or give another output folder");
  }
  return manifest;
}

std::map<std::string, std::optional<std::string>> RecordOf(const json& manifest) {
  std::map<std::string, std::optional<std::string>> record;
  const auto outputs = manifest.find("outputs");
  if (outputs == manifest.end() || !outputs->is_object()) return record;
  for (const auto& [name, digest] : outputs->items()) {
    if (digest.is_string()) {
      record[name] = digest.get<std::string>();
    } else if (digest.is_null()) {
      record[name] = std::nullopt;
    }
  }
  return record;
}

bool IsRegularFile(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(fs::symlink_status(path, ec));
}

// Whether the file at `path` is as the record has it.
bool AsRecorded(const fs::path& path, const std::optional<std::string>& digest) {
  if (!IsRegularFile(path)) return false;
  return !digest || FileSha256Hex(path) == *digest;
}

std::optional<std::string> DigestOf(const std::string& name, const fs::path& path) {
  if (name == kRunRecordFileName) return std::nullopt;
  return FileSha256Hex(path);
}

}  // namespace

void RefuseInputAsOutput(const fs::path& output, std::span<const fs::path> inputs) {
  for (const fs::path& input : inputs) {
    if (SameFile(output, input)) {
      throw ConfigError("the output '" + output.string() + "' is the input '" +
                        input.string() +
                        "' (the same file): writing it would destroy the input; give "
                        "another output");
    }
  }
}

void RefuseSpecialFileWithSiblings(const fs::path& output, std::string_view siblings) {
  if (!IsSpecialFile(output)) return;
  throw ConfigError("the output '" + output.string() +
                    "' is not a regular file (a device, FIFO or socket), and " +
                    std::string(siblings) +
                    " would go beside it: give the path of a regular file");
}

OutputFolder::OutputFolder(fs::path dir, std::vector<fs::path> inputs)
    : dir_(std::move(dir)), inputs_(std::move(inputs)) {
  created_ = !fs::exists(fs::symlink_status(dir_));
  EnsureDirectory(dir_);
  lock_fd_ = TakeLock(dir_);
  try {
    earlier_ = RecordOf(ReadManifest(dir_));
  } catch (...) {
    ReleaseLock();
    throw;
  }
}

OutputFolder::~OutputFolder() {
  if (!committed_) {
    try {
      WriteRecord();
    } catch (...) {  // NOLINT(bugprone-empty-catch): the command's own error is reported
    }
  }
  ReleaseLock();
}

// A command refused before it wrote anything leaves no folder it made itself.
void OutputFolder::ReleaseLock() const {
  ::unlink((dir_ / kFolderLockFileName).c_str());
  ::close(lock_fd_);
  std::error_code ec;
  if (created_ && fs::is_empty(dir_, ec) && !ec) fs::remove(dir_, ec);
}

void OutputFolder::Claim(std::span<const std::string> names, Check check) {
  for (const std::string& name : names) RefuseInputAsOutput(dir_ / name, inputs_);
  for (const std::string& name : names) {
    const fs::path path = dir_ / name;
    std::error_code ec;
    if (check == Check::kRecorded && fs::exists(fs::symlink_status(path, ec))) {
      const auto recorded = earlier_.find(name);
      if (recorded == earlier_.end() || !AsRecorded(path, recorded->second)) {
        throw ConfigError(
            "'" + path.string() + "' would be overwritten, and " +
            (recorded == earlier_.end()
                 ? std::string("no manifest.json of an earlier mpcal command there "
                               "names it")
                 : std::string("it changed since mpcal wrote it")) +
            ": it is not replaced; move it away, or give another output folder");
      }
    }
    claimed_.insert(name);
  }
}

std::vector<std::string> OutputFolder::RemoveClaimed() {
  std::vector<std::string> removed;
  for (const std::string& name : claimed_) {
    std::error_code ec;
    if (fs::remove(dir_ / name, ec)) removed.push_back(name);
    if (ec) {
      throw std::runtime_error("cannot remove '" + (dir_ / name).string() +
                               "': " + ec.message());
    }
  }
  return removed;
}

void OutputFolder::Commit() {
  WriteRecord();
  committed_ = true;
}

void OutputFolder::WriteRecord() const {
  json outputs = json::object();
  for (const auto& [name, digest] : earlier_) {
    if (!claimed_.contains(name) && AsRecorded(dir_ / name, digest)) {
      outputs[name] = digest ? json(*digest) : json(nullptr);
    }
  }
  for (const std::string& name : claimed_) {
    if (!IsRegularFile(dir_ / name)) continue;
    const std::optional<std::string> digest = DigestOf(name, dir_ / name);
    outputs[name] = digest ? json(*digest) : json(nullptr);
  }
  json manifest = ReadManifest(dir_);
  if (outputs.empty() && manifest.empty()) return;
  manifest["outputs"] = std::move(outputs);
  WriteFileAtomically(dir_ / kManifestFileName, manifest.dump(2) + "\n");
}

}  // namespace mpcal::experiments
