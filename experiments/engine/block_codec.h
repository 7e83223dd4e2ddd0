#pragma once
// A block's result as bytes: what an MPI rank sends rank 0 (cluster/) and what a
// shard file stores per block (output/shard_file.h). Doubles travel as their bits,
// so rank 0 merges exactly what the rank computed: the merge in block order is then
// the same bits as in one process.
//
//   u32 sensors (1 or 2; | kFrameRotationFlag)   i64 trials
//   per sensor:  9 x (error: i64 count, f64 mean, f64 m2; squared error: the same)
//                5 x i64 status counts, 32 x i64 iteration counts
//                with the flag: 3 x the frame rotation's two moments (accumulator.h)
//                with kSketchFlag: 9 x sketch of |e| (3 more with the frame rotation),
//                9 x i64 within spec, i64 all within spec
//   with kNavigationFlag: u64 cells; per cell: moments of x, of x^2, sketch
//   sketch:      i64 n, n x f64 exact values; i64 zeros; i64 bins, per bin i32
//                index, i64 count (quantile_sketch.h)
//   u64 records; per record: i64 trial, i32 sensor, i32 status, i32 iterations,
//                9 x f64 xi
//
// Little-endian, as every host the build supports (checked at compile time).

#include <cstdint>
#include <string>
#include <string_view>

#include "experiments/engine/monte_carlo.h"

namespace mpcal::experiments {

// Set in the sensor word when a sensor holds the frame rotation's moments (the
// gyroscope by integration); every other block is encoded as before it existed.
inline constexpr std::uint32_t kFrameRotationFlag = 0x100;
// Set when the sensors carry their sketches and within-spec counts (every block
// since they exist; a block without them decodes with empty sketches).
inline constexpr std::uint32_t kSketchFlag = 0x200;
// Set when the block holds navigation cells (navigation_trial.h).
inline constexpr std::uint32_t kNavigationFlag = 0x400;

// Appends the encoding of `result` (its first `sensors` sensors) to `out`.
void AppendBlockResult(const BlockResult& result, int sensors, std::string& out);

// The result encoded in `bytes`, which must hold exactly one. Checked as a
// checkpoint is: finite moments, counts that agree (AccumulatorInconsistency),
// records of known statuses and of sensors the block has, no more records than
// fits. Throws std::invalid_argument saying what is wrong.
BlockResult DecodeBlockResult(std::string_view bytes);

}  // namespace mpcal::experiments
