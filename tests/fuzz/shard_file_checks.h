// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What shard_file_fuzz does with one input, shared with the test that replays its
// corpus and regressions (tests/experiments/output/shard_file_fuzz_inputs_test.cc), so
// both run the same code on the same bytes.
//
// A mutated file almost never ends in the checksum of its bytes, and the reader stops
// there; so each input is read as it is and once more with its trailer repaired
// (WithShardChecksum), which takes the mutations on to the header and the blocks. A
// shard the reader returns must keep the promises of shard_file.h and
// engine/block_codec.h, and read back as itself once written (ShardProblem).
//
// The names differ from checkpoint_file_checks.h's: both headers are inline in the
// same test program, where one name with two bodies would be one function.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "estimators/base/config_error.h"
#include "estimators/base/digest.h"
#include "experiments/engine/accumulator.h"
#include "experiments/engine/block_codec.h"
#include "experiments/output/shard_file.h"

namespace mpcal::experiments::fuzzing {

// "sha256 " + 64 hex digits + "\n", the last bytes of a shard file.
inline constexpr std::size_t kShardTrailerBytes = 7 + 64 + 1;

// `bytes` without its last kShardTrailerBytes (all of it when shorter), followed by
// the trailer of what is left: the file with the checksum its content has.
inline std::string WithShardChecksum(const std::string& bytes) {
  const std::string body = bytes.size() >= kShardTrailerBytes
                               ? bytes.substr(0, bytes.size() - kShardTrailerBytes)
                               : bytes;
  return body + "sha256 " + Sha256Hex(body) + "\n";
}

// Doubles compared as their bits: the codec promises the bits, and NaN != NaN.
inline bool SameBits(double a, double b) {
  std::uint64_t a_bits = 0, b_bits = 0;
  std::memcpy(&a_bits, &a, sizeof a);
  std::memcpy(&b_bits, &b, sizeof b);
  return a_bits == b_bits;
}

inline bool SameRecord(const TrialRecord& a, const TrialRecord& b) {
  if (a.trial != b.trial || a.sensor != b.sensor || a.status != b.status ||
      a.iterations != b.iterations) {
    return false;
  }
  for (int j = 0; j < estimators::kNumParams; ++j) {
    if (!SameBits(a.xi[j], b.xi[j])) return false;
  }
  return true;
}

// The same accumulator (every field; its == compares the doubles' bits) and records.
inline bool SameBlock(const BlockResult& a, const BlockResult& b) {
  return a.accumulator == b.accumulator &&
         std::equal(a.records.begin(), a.records.end(), b.records.begin(),
                    b.records.end(), SameRecord);
}

inline bool SameHeader(const ShardHeader& a, const ShardHeader& b) {
  return a.fingerprint == b.fingerprint && a.config_path == b.config_path &&
         a.overrides == b.overrides && a.study_command == b.study_command &&
         a.shard == b.shard && a.study_blocks == b.study_blocks &&
         a.invocations == b.invocations && SameBits(a.wall_seconds, b.wall_seconds);
}

// The sensors to encode `block` with so that it decodes as itself. The decoded block
// does not say how many its bytes had; with one, the decoder leaves sensor 1 a
// default SensorAccumulator and allows only records of sensor 0, at most one per
// trial. So 1 gives the block back when it is such a block: sensor 1 a default one
// bit for bit (not only without counts: a zero count may have any finite mean), no
// record of sensor 1 and no more records than trials. 2 always does, as every field
// is written as its bits and 2 sensors allow every record a block can have.
inline int SensorsToEncode(const BlockResult& block) {
  const bool sensor_1_default = block.accumulator.sensors[1] == SensorAccumulator{};
  const bool records_of_sensor_0 =
      std::none_of(block.records.begin(), block.records.end(),
                   [](const TrialRecord& t) { return t.sensor == 1; });
  const bool records_fit =
      static_cast<std::int64_t>(block.records.size()) <= block.accumulator.trials;
  return sensor_1_default && records_of_sensor_0 && records_fit ? 1 : 2;
}

// "" when a block keeps the promises of DecodeBlockResult: counts >= 0 that agree
// (AccumulatorInconsistency), finite moments with m2 >= 0, records of sensor 0 or 1
// and of a known status.
inline std::string BlockProblem(const BlockResult& block) {
  const StudyAccumulator& a = block.accumulator;
  if (a.trials < 0) return "a negative trial count";
  if (const auto why = AccumulatorInconsistency(a))
    return "counts that disagree: " + *why;
  for (const SensorAccumulator& s : a.sensors) {
    for (std::size_t k = 0; k < s.error.size(); ++k) {
      for (const RunningMoments& m : {s.error[k], s.squared_error[k]}) {
        if (m.count < 0) return "a negative moment count";
        if (!std::isfinite(m.mean) || !std::isfinite(m.m2)) return "a moment not finite";
        if (m.m2 < 0) return "a negative sum of squares";
      }
    }
    if (std::any_of(s.status_count.begin(), s.status_count.end(),
                    [](std::int64_t n) { return n < 0; })) {
      return "a negative status count";
    }
    if (std::any_of(s.iteration_count.begin(), s.iteration_count.end(),
                    [](std::int64_t n) { return n < 0; })) {
      return "a negative iteration count";
    }
  }
  for (const TrialRecord& t : block.records) {
    if (t.sensor != 0 && t.sensor != 1) return "a record of an unknown sensor";
    const int status = static_cast<int>(t.status);
    if (status < 0 || status >= estimators::kNumStatuses) {
      return "a record of an unknown status";
    }
  }
  return "";
}

// "" when `shard`, written with ShardBytes and AppendShardBlock, reads back as the
// same header and the same blocks, bit for bit.
inline std::string RoundTripProblem(const Shard& shard) {
  std::string encoded;
  for (const BlockResult& block : shard.blocks) {
    AppendShardBlock(block, SensorsToEncode(block), encoded);
  }
  const std::string written =
      ShardBytes(shard.header, static_cast<std::int64_t>(shard.blocks.size()), encoded);
  Shard again;
  try {
    again = ParseShard(written, "<rewritten>");
  } catch (const ConfigError& e) {
    return std::string("a shard whose own file is refused: ") + e.what();
  }
  if (!SameHeader(shard.header, again.header))
    return "a header that reads back as another";
  if (again.blocks.size() != shard.blocks.size()) {
    return "a shard that reads back with another number of blocks";
  }
  for (std::size_t k = 0; k < shard.blocks.size(); ++k) {
    if (!SameBlock(shard.blocks[k], again.blocks[k])) {
      return "block " + std::to_string(k) + " that reads back as another";
    }
  }
  return "";
}

// "" when `shard`, as ParseShard returned it, keeps the promises; else the broken one.
inline std::string ShardProblem(const Shard& shard) {
  const ShardHeader& h = shard.header;
  if (h.shard.index < 1 || h.shard.index > h.shard.count) {
    return "a shard index outside 1 .. its count";
  }
  if (static_cast<std::int64_t>(shard.blocks.size()) > h.shard.BlocksOf(h.study_blocks)) {
    return "more blocks than its shard has";
  }
  for (std::size_t k = 0; k < shard.blocks.size(); ++k) {
    if (const std::string problem = BlockProblem(shard.blocks[k]); !problem.empty()) {
      return "block " + std::to_string(k) + ": " + problem;
    }
  }
  return RoundTripProblem(shard);
}

}  // namespace mpcal::experiments::fuzzing
