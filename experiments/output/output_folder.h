// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The folder a command writes its results into, shared by every command that has one
// (run, merge, crlb, order, fit-table, allan, calibrate): nothing there that mpcal did
// not write is replaced or removed, no output is one of the command's inputs, and
// one process at a time writes there.
//
// - The record: manifest.json's "outputs" names each file mpcal wrote into the
//   folder with its SHA-256 (null for run.json, which differs from run to run and is
//   never committed). A file may be replaced or removed only when the record names it
//   with the digest it has now; any other file of an output's name is refused.
// - The lock: .mpcal.lock, held with flock(2) while the command runs and holding its
//   pid; the kernel releases it when the process ends, so a lock a killed process left
//   is taken over; the file is removed on exit.

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace mpcal::experiments {

inline constexpr char kManifestFileName[] = "manifest.json";
inline constexpr char kFolderLockFileName[] = ".mpcal.lock";
inline constexpr char kRunRecordFileName[] = "run.json";

// Refuses (ConfigError, naming both) an output that is one of `inputs`, however
// either is spelled (SameFile). `output` need not exist.
void RefuseInputAsOutput(const std::filesystem::path& output,
                         std::span<const std::filesystem::path> inputs);

// Refuses (ConfigError) an output file that exists and is not a regular file when the
// command writes other files beside it (they would go into /dev, say).
void RefuseSpecialFileWithSiblings(const std::filesystem::path& output,
                                   std::string_view siblings);

class OutputFolder {
 public:
  // Creates `dir` and takes its lock: ConfigError naming the process that holds it.
  // A folder it creates and that stays empty is removed again on destruction.
  // `inputs` are the command's input files, which no claimed name may be.
  OutputFolder(std::filesystem::path dir, std::vector<std::filesystem::path> inputs);
  // Records the claimed files when Commit was not reached (an error, an
  // interruption), then releases the lock.
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // How Claim treats a name that exists: it must be mpcal's by the record, or (a
  // resume, whose checkpoint proves the folder a run's) it is the run's own.
  enum class Check { kRecorded, kInputsOnly };
  // Names the command may write: refuses one that is an input, and (kRecorded) one
  // that exists and the record does not name with its digest. Throws ConfigError
  // naming the file.
  void Claim(std::span<const std::string> names, Check check = Check::kRecorded);
  // Removes the claimed files that exist (an earlier run's, as Claim checked); returns
  // their names.
  std::vector<std::string> RemoveClaimed();
  // Writes the record: the claimed files that exist, with their digests, and the
  // record's other entries whose files are still as recorded.
  void Commit();

  const std::filesystem::path& path() const { return dir_; }

 private:
  void WriteRecord() const;
  // Removes the lock file and, when this object made the folder and it is still
  // empty, the folder.
  void ReleaseLock() const;

  std::filesystem::path dir_;
  std::vector<std::filesystem::path> inputs_;
  int lock_fd_ = -1;
  // name -> digest (nullopt: not checked, run.json), as manifest.json had it.
  std::map<std::string, std::optional<std::string>> earlier_;
  std::set<std::string> claimed_;
  bool committed_ = false;
  bool created_ = false;  // the folder did not exist before
};

}  // namespace mpcal::experiments
