// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// trials.csv: one row per fit, the estimate in display units (empty when it failed),
// streamed in trial order to trials.csv.partial and renamed to trials.csv when the
// study completes. An interrupted run keeps the partial file; its checkpoint records
// the partial file's length and the SHA-256 of those bytes, and a resume checks
// them, cuts the file back to that length and appends.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <span>
#include <string>
#include <string_view>

#include "estimators/base/config_error.h"
#include "estimators/base/digest.h"
#include "experiments/engine/monte_carlo.h"
#include "sim/sensor_truth.h"

namespace mpcal::experiments {

// The header, with leading columns first (e.g. "samples_per_position"; "value",
// "method"), and a row with its leading cells.
void WriteTrialsCsvHeader(std::ostream& out,
                          std::span<const std::string> leading_names = {});
void WriteTrialsCsvRow(std::ostream& out, const TrialRecord& record,
                       sim::SensorKind sensor,
                       std::span<const std::string> leading_cells = {});

class TrialsCsvFile {
 public:
  // A new partial file with its header: `path` + ".partial".
  TrialsCsvFile(const std::filesystem::path& path,
                std::span<const std::string> leading_names);
  // The partial file of an interrupted run, checked against its checkpoint's length
  // and digest, cut back to that length. Throws ConfigError naming the file when it
  // is missing, shorter or differs.
  TrialsCsvFile(const std::filesystem::path& path, std::int64_t resume_bytes,
                const std::string& resume_sha256);

  // Throws std::runtime_error with the system's reason when the text cannot be
  // written (as do Flush and Commit).
  void Write(std::string_view text);
  // Flushes; the length and digest of everything written so far (for a checkpoint).
  std::int64_t Flush();
  std::string Sha256Hex() const { return digest_.Hex(); }
  // Renames the partial file to `path`.
  void Commit();
  // After a failed write: closes the partial file and cuts it back to `keep_bytes`
  // (the length the checkpoint on disk records, so --resume continues it), or
  // removes it when `keep_bytes` < 0 (no checkpoint to continue). Never throws.
  void Abandon(std::int64_t keep_bytes) noexcept;

 private:
  std::filesystem::path path_, partial_;
  std::ofstream out_;
  Sha256 digest_;
  std::int64_t bytes_ = 0;

  [[noreturn]] void FailWrite() const;
};

}  // namespace mpcal::experiments
