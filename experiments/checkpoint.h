#pragma once
// checkpoint.json: the state of an unfinished study, written atomically every few
// seconds and on interruption. With the blocks run in order, the index of the next
// block and the accumulator of the blocks before it are all there is to resume;
// doubles are stored in JSON's round-trip form, so the resumed run merges the same
// bits an uninterrupted run would.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "experiments/accumulator.h"

namespace mpcal::experiments {

struct Checkpoint {
  std::string study_fingerprint;  // resolved study file + block size: must match
  std::int64_t next_block = 0;
  StudyAccumulator accumulator;
  std::int64_t trials_csv_bytes = -1;  // length of trials.csv.partial; -1 without it
};

// The fingerprint a checkpoint must carry to resume `resolved_yaml`.
std::string StudyFingerprint(const std::string& resolved_yaml, std::int64_t block_size);

void WriteCheckpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);
// Throws std::runtime_error naming the file when it is missing or unreadable.
Checkpoint ReadCheckpoint(const std::filesystem::path& path);

}  // namespace mpcal::experiments
