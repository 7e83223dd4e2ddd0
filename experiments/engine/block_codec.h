// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A block's result as bytes: what an MPI rank sends rank 0 (cluster/) and what a
// shard file stores per block (output/shard_file.h). Doubles travel as their bits,
// so rank 0 merges exactly what the rank computed: the merge in block order is then
// the same bits as in one process.
//
//   u32 format version (kBlockFormatVersion)
//   the accumulator's field list (accumulator.h, state_fields.h) in its order:
//     count          varint
//     moments        varint count, f64 mean, f64 m2
//     maximum        varint count, f64 value
//     sketch         its exact values, zeros and bins (internal/sketch_codec.h: the
//                    bins as a bitmap and runs of bits, or as varint gaps and counts)
//     array          its elements; an array of states (the sensors): varint n (1 or
//                    2, the block's sensors), then its first n
//     list of cells  varint n, then n states (the navigation cells; 0 without)
//   varint records; per record: i64 trial, i32 sensor, i32 status, i32 iterations,
//                9 x f64 xi
// (a varint: LEB128, 7 bits a byte, least significant first). A block of Table 1,
// 256 trials with histograms of ~180 bins each, takes ~3.5 KB (41 KB in format 3).
//
// Format 3, still read: the same fields with fixed-width integers (i64 counts; u32
// sensors; u64 cells and records) and each sketch as i64 n, n x f64 exact values;
// i64 zeros; i64 bins, per bin i32 index, i64 count.
//
// Release 0.1 wrote no version word: its encodings begin with the sensor word, 1 or 2
// with a bit for each part that came later (0x100 the frame rotation's moments,
// 0x200 the sketches and within-spec counts, 0x400 the navigation cells), never 3;
// they decode as before, into today's state (a field they lack stays empty).
//
// Little-endian, as every host the build supports (checked at compile time).

#include <cstdint>
#include <string>
#include <string_view>

#include "experiments/engine/monte_carlo.h"

namespace mpcal::experiments {

// The version of the encoding AppendBlockResult writes. A field added to, removed
// from or moved in the accumulator's list makes a new one.
inline constexpr std::uint32_t kBlockFormatVersion = 4;

// Appends the encoding of `result` (its first `sensors` sensors) to `out`.
void AppendBlockResult(const BlockResult& result, int sensors, std::string& out);

// A batch's result (block_batch.h) as bytes: what a rank sends rank 0 for a batch
// of blocks. Never a shard's (DecodeBlockResult refuses it).
//
//   u32 kBatchFormat
//   varint blocks (>= 1)
//   the batch's accumulator as in format 4, without its moments
//   per block, in block order: its moments (block_batch.h, of the first n sensors
//     and every cell), each varint count, f64 mean, f64 m2
//   the records as in format 4
//
// Of Table 1 aggregate, ~820 bytes a block for its 48 moments and ~6 KB a batch for
// the rest, against ~3.5 KB a block sent alone.
inline constexpr std::uint32_t kBatchFormat = 0x1004;
void AppendBatchResult(const BlockResult& batch, int sensors, std::string& out);
// The batch encoded in `bytes`, checked as DecodeBlockResult checks a block, its
// moment counts (the blocks' summed) as a block's. Throws std::invalid_argument.
BlockResult DecodeBatchResult(std::string_view bytes);

// The result encoded in `bytes` (format 4 or 3, or release 0.1's encoding), which
// must hold exactly one. Checked as a checkpoint is: finite moments, counts that
// agree (AccumulatorInconsistency), no list longer than its bytes could hold,
// records of known statuses and of sensors the block has, no more records than
// fits. Throws std::invalid_argument saying what is wrong.
BlockResult DecodeBlockResult(std::string_view bytes);

}  // namespace mpcal::experiments
