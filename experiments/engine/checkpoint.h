// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The state of an unfinished study and what it must match to be resumed. With the
// blocks run in order, the index of the next block and the accumulators of the
// points are all there is to resume (output/checkpoint_file.h writes and reads it
// as checkpoint.json).

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "experiments/engine/monte_carlo.h"

namespace mpcal::experiments {

// Everything a run's result depends on besides the blocks done: a checkpoint made
// under another fingerprint would mix data and is refused.
struct RunFingerprint {
  std::string study_yaml;  // the study as resolved, after --set
  std::int64_t block_size = 0;
  std::string version;   // of the binary
  std::string revision;  // git revision of the binary
  // Every file the study reads (positions CSVs, ...), with its content's SHA-256.
  std::vector<std::pair<std::string, std::string>> inputs;

  bool operator==(const RunFingerprint&) const = default;
};

// The first part in which `found` differs from `expected`, said in words that name it
// ("the file 'sets.csv' has changed"); empty when they are the same.
std::optional<std::string> FingerprintMismatch(const RunFingerprint& expected,
                                               const RunFingerprint& found);

struct Checkpoint {
  RunFingerprint fingerprint;
  EngineState state;
  // The length of trials.csv.partial at the checkpoint and the SHA-256 of those
  // bytes; -1 and "" without one.
  std::int64_t trials_csv_bytes = -1;
  std::string trials_csv_sha256;
  int invocations = 0;        // runs that contributed, the one writing it included
  double wall_seconds = 0.0;  // their time together
};

}  // namespace mpcal::experiments
