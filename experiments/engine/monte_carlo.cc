// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/engine/monte_carlo.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "experiments/engine/block_batch.h"
#include "experiments/engine/block_engine.h"
#include "experiments/engine/population.h"

namespace mpcal::experiments {
namespace {

// Scratch of one thread, grown once, reused by every trial it runs.
struct TrialWorkspace {
  std::vector<estimators::StaticObservation> observations;
  sim::GeneratorWorkspace generator;
};
TrialWorkspace& ThreadWorkspace() {
  thread_local TrialWorkspace workspace;
  return workspace;
}

std::vector<std::int64_t> TrialsOf(std::span<const PlanPoint> points) {
  std::vector<std::int64_t> trials;
  for (const PlanPoint& p : points) trials.push_back(p.trials);
  return trials;
}

void CheckPlan(std::span<const PlanPoint> points, const EngineOptions& options,
               const EngineState& start, const BlockSchedule& schedule) {
  for (std::size_t p = 0; p < points.size(); ++p) {
    const std::size_t n = points[p].sensors.size();
    if (n == 0 || n > static_cast<std::size_t>(kMaxSensors)) {
      throw std::invalid_argument("RunPlan: point " + std::to_string(p) + " has " +
                                  std::to_string(n) + " sensors; expected 1 or 2");
    }
  }
  if (options.threads < (options.remote != nullptr ? 0 : 1)) {
    throw std::invalid_argument("RunPlan: too few threads");
  }
  if (start.next_block < 0 || start.next_block > schedule.num_blocks() ||
      (!start.points.empty() && start.points.size() != points.size())) {
    throw std::invalid_argument(
        "RunPlan: the start state (next block " + std::to_string(start.next_block) +
        ", " + std::to_string(start.points.size()) + " points) does not fit the plan (" +
        std::to_string(schedule.num_blocks()) + " blocks, " +
        std::to_string(points.size()) + " points)");
  }
}

// The paper's nine of a fit of the twelve as an Estimate (its covariance block).
estimators::Estimate NineParameterEstimate(const estimators::GyroEstimate& g) {
  estimators::Estimate e;
  e.xi = g.xi.head<estimators::kNumParams>();
  e.covariance =
      g.covariance.topLeftCorner<estimators::kNumParams, estimators::kNumParams>();
  e.estimated.set();
  e.iterations = g.iterations;
  e.status = g.status;
  e.message = g.message;
  return e;
}

// One trial of a gyroscope from its own log (integration or known angles) into its
// accumulator.
estimators::Estimate RunGyroscopeLog(const SensorSetup& setup, std::uint64_t seed,
                                     std::uint64_t trial,
                                     SensorAccumulator& accumulator) {
  const estimators::GyroEstimate g =
      setup.integration ? RunIntegrationTrial(*setup.integration, seed, trial).gyroscope
                        : RunKnownAngleTrial(*setup.known_angle, seed, trial);
  const estimators::Estimate estimate = NineParameterEstimate(g);
  accumulator.Add(estimate, setup.generator.options().truth.model.xi(), setup.spec);
  if (estimate.ok())
    accumulator.AddFrameRotation(g.xi.tail<3>() - setup.frame_rotation_rad);
  return estimate;
}

}  // namespace

BlockSchedule::BlockSchedule(std::span<const std::int64_t> trials_per_point,
                             std::int64_t block_size)
    : trials_(trials_per_point.begin(), trials_per_point.end()),
      first_{0},
      block_size_(block_size) {
  if (trials_.empty() || block_size < 1) {
    throw std::invalid_argument("BlockSchedule: needs >= 1 point and block_size >= 1");
  }
  for (const std::int64_t t : trials_) {
    if (t < 1) throw std::invalid_argument("BlockSchedule: every point needs >= 1 trial");
    first_.push_back(first_.back() + (t + block_size - 1) / block_size);
  }
}

BlockSchedule::Block BlockSchedule::at(std::int64_t index) const {
  if (index < 0 || index >= num_blocks()) {
    throw std::out_of_range("BlockSchedule: block " + std::to_string(index) +
                            " is outside [0, " + std::to_string(num_blocks()) + ")");
  }
  const auto after = std::upper_bound(first_.begin(), first_.end(), index);
  const auto point = static_cast<std::size_t>(after - first_.begin() - 1);
  const std::int64_t local = index - first_[point];
  return {index, point, local * block_size_,
          std::min(trials_[point], (local + 1) * block_size_)};
}

namespace {

// The truth of one sensor in one trial: the generator's, or drawn (population.h).
estimators::ParamVector TrialTruth(const SensorSetup& setup, std::uint64_t seed,
                                   std::uint64_t trial) {
  const sim::GeneratorOptions& g = setup.generator.options();
  if (!setup.drawn()) return g.truth.model.xi();
  return DrawTruth(g.truth.model.xi(), setup.population_sd, g.sensor, seed, trial);
}

// The norm fits of the trials: the engine reads an estimate's parameters, status
// and iterations, never its covariance, so the fit forms only the variances its
// own test of the solution needs.
constexpr estimators::GaussHelmertOptions kTrialNormFit{
    .covariance = estimators::CovarianceOutput::kVariances};

// One trial of a generator sensor: its positions, its fit.
estimators::Estimate RunPositions(const SensorSetup& setup, std::uint64_t seed,
                                  std::uint64_t trial,
                                  const estimators::ParamVector& truth,
                                  TrialWorkspace& ws) {
  ws.observations.resize(static_cast<std::size_t>(setup.generator.num_visits()));
  try {
    if (setup.drawn()) {
      setup.generator.Generate(seed, trial, estimators::CalibrationModel(truth),
                               ws.observations, ws.generator);
    } else {
      setup.generator.Generate(seed, trial, ws.observations, ws.generator);
    }
  } catch (const sim::GenerationCancelled&) {
    throw BlockAbandoned{};
  }
  return setup.full_weight
             ? estimators::SolveGaussHelmertNorm(ws.observations, setup.K,
                                                 *setup.full_weight, kTrialNormFit)
             : estimators::Calibrate(setup.method, ws.observations, setup.K,
                                     kTrialNormFit);
}

// A point of more than QuantileSketch::kExactCapacity trials ends in histograms
// whatever its blocks are: its blocks bin their own values (in the worker threads),
// so that the merge in block order only adds counts. The same bits either way.
void BinSketchesIfLarge(const PlanPoint& point, StudyAccumulator& a) {
  if (point.trials <= QuantileSketch::kExactCapacity) return;
  for (SensorAccumulator& s : a.sensors) {
    for (QuantileSketch& q : s.abs_error) q.StartBinned();
    for (QuantileSketch& q : s.frame_rotation_abs_error) q.StartBinned();
  }
  for (MagnitudeStatistics& c : a.navigation) c.sketch.StartBinned();
}

}  // namespace

BlockResult RunBlock(const PlanPoint& point, std::int64_t begin, std::int64_t end,
                     const std::atomic<bool>* stop) {
  BlockResult result;
  if (point.keep_trials) {
    result.records.reserve(static_cast<std::size_t>(end - begin) * point.sensors.size());
  }
  if (point.navigation) {
    result.accumulator.navigation.resize(NumNavigationCells(*point.navigation));
  }
  BinSketchesIfLarge(point, result.accumulator);
  TrialWorkspace& ws = ThreadWorkspace();
  ws.generator.cancel = stop;
  std::array<estimators::ParamVector, kMaxSensors> truths;
  std::array<estimators::Estimate, kMaxSensors> estimates;
  for (std::int64_t trial = begin; trial < end; ++trial) {
    // A trial takes microseconds to a fraction of a second (a raw trial's sampling
    // checks the flag itself): a stop gives up the block within one, however large
    // the block. One relaxed load a trial; no allocation, no I/O.
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) throw BlockAbandoned{};
    for (std::size_t s = 0; s < point.sensors.size(); ++s) {
      const SensorSetup& setup = point.sensors[s];
      const auto t = static_cast<std::uint64_t>(trial);
      SensorAccumulator& accumulator = result.accumulator.sensors[s];
      if (setup.integration || setup.known_angle) {
        truths[s] = setup.generator.options().truth.model.xi();
        estimates[s] = RunGyroscopeLog(setup, point.seed, t, accumulator);
      } else {
        truths[s] = TrialTruth(setup, point.seed, t);
        estimates[s] = RunPositions(setup, point.seed, t, truths[s], ws);
        accumulator.Add(estimates[s], truths[s], setup.spec);
      }
      if (point.keep_trials) {
        result.records.push_back({trial, static_cast<int>(s), estimates[s].status,
                                  estimates[s].iterations, estimates[s].xi});
      }
    }
    if (point.navigation) {
      AddNavigationTrial(*point.navigation, truths, estimates,
                         result.accumulator.navigation);
    }
    ++result.accumulator.trials;
  }
  return result;
}

EngineResult RunPlan(std::span<const PlanPoint> points, const EngineOptions& options,
                     EngineState start, const BlockObserver& observer,
                     const FailureObserver& on_failure) {
  if (points.empty()) throw std::invalid_argument("RunPlan: the plan has no points");
  const BlockSchedule schedule(TrialsOf(points), options.block_size);
  CheckPlan(points, options, start, schedule);
  EngineResult out;
  out.state = std::move(start);
  out.state.points.resize(points.size());
  // False while a block is merged and observed, so a failure there leaves a state
  // that may hold part of a block. Read after the consumer thread has ended.
  bool whole_blocks = true;
  try {
    out.state.next_block = RunBlocksInOrder(
        schedule.num_blocks(), out.state.next_block, options.threads, options.stop,
        [&](std::int64_t index, int /*thread*/) {
          const BlockSchedule::Block b = schedule.at(index);
          return RunBlock(points[b.point], b.begin, b.end, options.stop);
        },
        [&](std::int64_t index, BlockResult&& result) {
          const BlockSchedule::Block b = schedule.at(index);
          whole_blocks = false;
          MergeBlockResult(out.state.points[b.point], result);
          out.state.next_block = index + result.blocks;
          if (observer) observer(b, result, out.state);
          whole_blocks = true;
        },
        options.remote,
        BatchRule{.max_blocks = options.max_batch,
                  .segment_end =
                      [&](std::int64_t first) {
                        return schedule.first_block(schedule.at(first).point + 1);
                      }},
        [&](std::int64_t first, std::int64_t end, int /*thread*/) {
          return RunBatch(points, schedule, first, end, options.stop);
        });
  } catch (...) {
    if (on_failure && whole_blocks) on_failure(out.state);
    throw;
  }
  out.complete = out.state.next_block == schedule.num_blocks();
  out.stop_requested = (options.stop != nullptr && options.stop->load()) ||
                       (options.remote != nullptr && options.remote->interrupted());
  return out;
}

}  // namespace mpcal::experiments
