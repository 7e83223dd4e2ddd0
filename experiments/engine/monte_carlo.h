// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The Monte Carlo engine: a study is a list of points, each a Monte Carlo run of its
// own (sensors, seed, trials); per trial and sensor, generator -> estimator -> the
// error xi_hat - xi into the point's accumulator. The trials of every point are cut
// into blocks, numbered point after point (BlockSchedule), and run in one parallel
// loop (block_engine.h), so a point's blocks and the next point's overlap and no
// thread waits at a point's end. Each block is a pure function of its index and the
// blocks of a point merge in block order: the result is the same bits for any
// thread count, any split into runs (resume) and any order of computation.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "estimators/solvers/method.h"
#include "experiments/engine/accumulator.h"
#include "experiments/engine/block_engine.h"
#include "experiments/engine/integration_trial.h"
#include "experiments/engine/known_angle_trial.h"
#include "experiments/engine/navigation_trial.h"
#include "sim/generator.h"

namespace mpcal::experiments {

struct SensorSetup {
  sim::Generator generator;  // knows the truth and the noise
  estimators::Method method = estimators::Method::kNorm;
  double K = 0.0;  // reference magnitude the estimator is told [SI]
  // The norm method's full weight (estimators/solvers/gauss_helmert.h), shared by the
  // threads; null: the method's own (the paper's diagonal G).
  std::shared_ptr<const estimators::PositionCovariance> full_weight;
  // The gyroscope by integration (integration_trial.h): each trial is a whole log
  // and its fits, not the generator's positions (which are then not drawn); the
  // paper's nine go to the accumulator as any method's, the frame rotation to its
  // own moments. Null: the generator and `method`.
  std::shared_ptr<const IntegrationDesign> integration;
  // The gyroscope by known angles (known_angle_trial.h), as `integration` is run:
  // each trial a whole six-face session's log. Null: not this method.
  std::shared_ptr<const KnownAngleDesign> known_angle;
  // The truth of the frame rotation rho [rad] (integration and known angles only).
  Eigen::Vector3d frame_rotation_rad = Eigen::Vector3d::Zero();
  // A population (population.h): each trial's truth drawn about the generator's,
  // with these SDs [SI]; all zero: the generator's truth in every trial.
  estimators::ParamVector population_sd = estimators::ParamVector::Zero();
  // The yield's limits (accumulator.h).
  SpecLimits spec{};

  bool drawn() const { return (population_sd.array() > 0.0).any(); }
};

// One design point: its sensors, seed and trials (for the integration and
// known-angle methods the seed also draws the design's motion, trial-independent);
// keep_trials fills each block's records (what trials.csv records).
struct PlanPoint {
  std::vector<SensorSetup> sensors;  // 1 or 2
  std::uint64_t seed = 0;
  std::int64_t trials = 0;  // >= 1
  bool keep_trials = false;
  // The position error of the residuals (navigation_trial.h): both sensors, the
  // accelerometer first; null: not computed.
  std::shared_ptr<const NavigationPlan> navigation;
};

// One fit, as trials.csv records it.
struct TrialRecord {
  std::int64_t trial = 0;
  int sensor = 0;  // index into the point's sensors
  estimators::Status status = estimators::Status::kInvalidInput;
  int iterations = 0;
  estimators::ParamVector xi = estimators::ParamVector::Zero();
};

// The blocks of every point, numbered point after point: point p's trials
// [b * block_size, min(trials, (b + 1) * block_size)) are block first_block(p) + b.
class BlockSchedule {
 public:
  // Throws std::invalid_argument unless block_size >= 1 and every count >= 1.
  BlockSchedule(std::span<const std::int64_t> trials_per_point, std::int64_t block_size);

  struct Block {
    std::int64_t index = 0;  // in the whole schedule
    std::size_t point = 0;
    std::int64_t begin = 0, end = 0;  // trials of the point
  };
  std::int64_t num_blocks() const { return first_.back(); }
  std::int64_t block_size() const { return block_size_; }
  std::size_t num_points() const { return trials_.size(); }
  std::int64_t first_block(std::size_t point) const { return first_[point]; }
  // Throws std::out_of_range outside [0, num_blocks()).
  Block at(std::int64_t index) const;

 private:
  std::vector<std::int64_t> trials_;
  std::vector<std::int64_t> first_;  // num_points() + 1 entries
  std::int64_t block_size_;
};

// The result of a block, or of a batch: consecutive blocks of one point that another
// process computed and hands over as one (block_batch.h). A batch's accumulator holds
// its blocks' counts, sketches and maxima merged (they add exactly) and, of the
// moments, only the counts; block_moments every block's moments, in block order, for
// rank 0 to merge one block at a time, as one process does.
struct BlockResult {
  StudyAccumulator accumulator;
  std::vector<TrialRecord> records;  // only with keep_trials; a batch's in block order
  std::int64_t blocks = 1;
  std::vector<RunningMoments> block_moments = {};  // a batch's; empty for a block
};

// The largest block: 2^16 trials, about a quarter of a second of one core for the
// cheapest trials (Table 1, aggregate noise) and as much again for their 2^17
// trials.csv lines (two sensors), so that what a stop waits for (the trial in hand,
// the one block being consumed) stays well within a second.
inline constexpr std::int64_t kMaxBlockSize = std::int64_t{1} << 16;

struct EngineOptions {
  std::int64_t block_size = 256;
  int threads = 1;                          // >= 1, or >= 0 with remote
  const std::atomic<bool>* stop = nullptr;  // set asynchronously to stop early
  // Blocks computed by other processes or read back from shards (block_engine.h).
  RemoteWorkers<BlockResult>* remote = nullptr;
  // The most blocks `remote` may take as one batch (never past a point's last).
  std::int64_t max_batch = 1;
};

// The whole state of a run after a prefix of blocks: what a checkpoint holds.
struct EngineState {
  std::int64_t next_block = 0;           // blocks [0, next_block) are merged
  std::vector<StudyAccumulator> points;  // one per point
};

// Called in block order, on the engine's consumer thread, with each block (a batch's
// first), its result and the state up to and including it (to write trials, show
// progress, write checkpoints). May throw: the run stops and the exception reaches
// the caller.
using BlockObserver = std::function<void(const BlockSchedule::Block&, const BlockResult&,
                                         const EngineState&)>;

// Called when a run fails (a worker's error, another rank's), before the failure
// reaches the caller, with the state of the blocks merged before it (a prefix of
// whole blocks); not when merging a block or the observer failed.
using FailureObserver = std::function<void(const EngineState&)>;

struct EngineResult {
  EngineState state;
  bool complete = false;        // every block merged
  bool stop_requested = false;  // the stop flag was seen set
};

// The trials [begin, end) of one point, on one thread's workspace. With `stop` set
// before a trial, or during a raw trial's sampling, it throws BlockAbandoned
// (block_engine.h): the block is left out whole, so a stop never waits for the rest
// of a block and never leaves a part of one in the results.
BlockResult RunBlock(const PlanPoint& point, std::int64_t begin, std::int64_t end,
                     const std::atomic<bool>* stop = nullptr);

// Runs the blocks [start.next_block, end) of `points` and merges them, in block
// order, into `start` (empty, or a checkpoint's state): the same merges as one
// uninterrupted run, hence the same bits. Throws std::invalid_argument for an empty
// plan, a point without sensors or trials, or a start that does not fit the plan.
EngineResult RunPlan(std::span<const PlanPoint> points, const EngineOptions& options,
                     EngineState start = {}, const BlockObserver& observer = {},
                     const FailureObserver& on_failure = {});

}  // namespace mpcal::experiments
