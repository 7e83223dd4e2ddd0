// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A batch: consecutive blocks of one point, computed by another process (an MPI rank,
// cluster/) and handed to rank 0 as one result, so that rank 0 handles one message
// per batch instead of one per block (BlockResult, monte_carlo.h).
//
// Why its merge gives the bits of one process. One process merges block after block
// into the point's state S: S_k = S_(k-1) (+) b_k, field by field (accumulator.h).
//   - Counts (int64 sums), maxima (max, then a count) and quantile sketches (integer
//     bin counts or a sorted multiset, canonical: quantile_sketch.h) merge exactly:
//     their merge is associative, so S (+) (b_1 (+) ... (+) b_m) is the same bits as
//     (...(S (+) b_1) ... ) (+) b_m. The rank pre-merges them over its batch, and rank
//     0 merges the sum once.
//   - Moments merge by Chan's update, which rounds: it is not associative, so a
//     pre-merged batch would give other bits. They travel block by block, and rank 0
//     merges each block's into S in block order: the same operations on the same
//     operands, in the same order, as one process. (No grouping-invariant form of the
//     moments gives today's bits; an exact one, e.g. sums in a wide fixed-point
//     accumulator, would change every reported number.)
// The fields are independent of each other, so merging the exact ones first and the
// moments after gives the same state as merging them block by block.
//
// Every moment of a block, in memory: the moments of both sensors (kMaxSensors; a
// study of one sensor has the second's empty) and of every navigation cell, in the
// order of the accumulator's field list: MomentsPerBlock of them.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

#include "experiments/engine/accumulator.h"
#include "experiments/engine/monte_carlo.h"

namespace mpcal::experiments {

// The moments a block of a point with `cells` navigation cells has, of a sensor, and
// of a cell.
std::size_t MomentsPerBlock(std::size_t cells);
std::size_t MomentsPerSensor();
std::size_t MomentsPerCell();

// The batch of the blocks added, in block order (each a BlockResult of RunBlock).
class BatchBuilder {
 public:
  BatchBuilder() { batch_.blocks = 0; }
  // The next block of the batch. Throws std::invalid_argument when its navigation
  // cells differ from the blocks' before.
  void Add(BlockResult block);
  bool empty() const { return batch_.blocks == 0; }
  BlockResult Take() && { return std::move(batch_); }

 private:
  BlockResult batch_;
};

// The blocks [first, end) of `schedule` (all of one point of `plan`) computed in
// order (RunBlock) into one batch; before_block(block), when given, is called before
// each. Throws what a block throws.
BlockResult RunBatch(std::span<const PlanPoint> plan, const BlockSchedule& schedule,
                     std::int64_t first, std::int64_t end, const std::atomic<bool>* stop,
                     const std::function<void(std::int64_t)>& before_block = {});

// Adds the moment counts of one block (MomentsPerBlock moments) to those of a batch's
// accumulator, which holds only counts. Throws std::invalid_argument when a sum
// would exceed `most`.
void AddMomentCounts(std::span<const RunningMoments> block, std::int64_t most,
                     StudyAccumulator& batch);

// Merges a block's or a batch's result into `into`, as one process merges the block
// or the batch's blocks in order: the same bits. Throws std::invalid_argument when
// the navigation cells differ or a batch's moments do not fit its blocks.
void MergeBlockResult(StudyAccumulator& into, const BlockResult& result);

}  // namespace mpcal::experiments
