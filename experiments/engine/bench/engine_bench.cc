// SPDX-License-Identifier: BSD-3-Clause
// The Table 1 workload through the Monte Carlo engine: both sensors, cube26, 4100
// samples per position; trials per second (items/s) for aggregate and raw noise at
// 1 and 2 threads. Real time, since the work runs on OpenMP threads. And what rank 0
// of an MPI job spends on a block besides receiving it.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "estimators/gyro/integration_data.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/engine/block_batch.h"
#include "experiments/engine/block_codec.h"
#include "experiments/engine/integration_trial.h"
#include "experiments/engine/monte_carlo.h"
#include "experiments/engine/quantile_sketch.h"
#include "experiments/studies/sensor_setup.h"

namespace mpcal::experiments {
namespace {

const std::string kTable1 =
    std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/table1.yaml";

void RunTable1(benchmark::State& state, const std::string& mode, std::int64_t trials,
               int threads, const std::vector<std::string>& more = {}) {
  std::vector<std::string> overrides = {"noise_generation=" + mode};
  overrides.insert(overrides.end(), more.begin(), more.end());
  const StudyConfig config = LoadStudyConfig(kTable1, overrides);
  const PlanPoint point{MakeSensorSetups(config), 1, trials, false, nullptr};
  EngineOptions options;
  options.threads = threads;
  for (auto _ : state) {
    const EngineResult result = RunPlan({&point, 1}, options);
    benchmark::DoNotOptimize(result.state.points.front().trials);
  }
  state.SetItemsProcessed(state.iterations() * trials);
  state.counters["threads"] = static_cast<double>(options.threads);
}

void BM_Table1Aggregate(benchmark::State& state) {
  RunTable1(state, "aggregate", 200000, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_Table1Aggregate)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_Table1Raw(benchmark::State& state) {
  RunTable1(state, "raw", 8192, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_Table1Raw)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// The quantile sketches of a block of Table 1 trials, as the engine keeps them: 18
// binned sketches (two sensors' nine |e|), 256 trials' values added in the worker,
// then merged into the run's in block order. Items: trials, so that its time per
// item beside BM_Table1Aggregate/1's is the sketches' share of a trial. The values
// are |N(0, s_k)| with the scales s_k of 1e-5 to 1e1 the parameters' errors span,
// drawn once (16 blocks of them, cycled).
void BM_SketchesOfABlock(benchmark::State& state) {
  constexpr int kSketches = 2 * estimators::kNumParams, kTrials = 256, kBlocks = 16;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  std::vector<double> values(std::size_t{kSketches} * kTrials * kBlocks);
  for (std::size_t i = 0; i < values.size(); ++i) {
    values[i] =
        std::abs(normal(rng)) *
        std::pow(10.0, -5.0 + 6.0 * static_cast<double>(i % kSketches) / kSketches);
  }
  std::array<QuantileSketch, kSketches> run;
  std::size_t next = 0;
  for (auto _ : state) {
    std::array<QuantileSketch, kSketches> block;
    for (QuantileSketch& q : block) q.StartBinned();
    for (int t = 0; t < kTrials; ++t) {
      for (QuantileSketch& q : block) q.Add(values[next++]);
    }
    next %= values.size();
    for (int k = 0; k < kSketches; ++k) run[k].Merge(block[k]);
  }
  benchmark::DoNotOptimize(run[0].count());
  state.SetItemsProcessed(state.iterations() * kTrials);
}
BENCHMARK(BM_SketchesOfABlock);

// log_imu.yaml's design for the integration benchmarks: 36 poses by hand, 3 s each,
// 2 s moves, 45 s static, 100 Hz; 22,300 samples of both sensors.
IntegrationDesign LogImuIntegrationDesign(const StudyConfig& config) {
  IntegrationDesign design;
  sim::LogOptions& o = design.log;
  o.accelerometer = {config.sensors[0].truth, config.sensors[0].noise};
  o.gyroscope = {config.sensors[1].truth, config.sensors[1].noise};
  o.gyroscope_rotation_rad = config.sensors[1].frame_rotation_rad;
  o.positions = config.positions;
  o.samples_per_position = config.samples_per_position;
  o.sample_rate_hz = config.sample_rate_hz;
  o.motion = {config.log.initial_static_s, config.log.motion_s, config.log.handheld_rad,
              config.log.twist_rad, config.log.timestamp_jitter};
  return design;
}

const std::string kLogImu =
    std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/log_imu.yaml";

// One trial of the gyroscope by integration on log_imu.yaml's design: the log, the
// accelerometer's MPM and the gyroscope's fit. Items: trials.
void BM_IntegrationTrialLogImu(benchmark::State& state) {
  const StudyConfig config = LoadStudyConfig(kLogImu);
  const IntegrationDesign design = LogImuIntegrationDesign(config);
  std::uint64_t trial = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(RunIntegrationTrial(design, config.seed, trial++));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_IntegrationTrialLogImu)->Unit(benchmark::kMillisecond);

// The gyroscope's fit of that trial alone (trial 0's log, 35 motions of 201 steps,
// the accelerometer at its truth): the share of the trial that
// scripts/bench_arithmetic.py counts. Items: fits.
void BM_IntegrationFitLogImu(benchmark::State& state) {
  const StudyConfig config = LoadStudyConfig(kLogImu);
  const IntegrationDesign design = LogImuIntegrationDesign(config);
  const sim::SyntheticLog log = sim::GenerateLog(design.log, config.seed, 0);
  const estimators::IntegrationData data = estimators::IntegrationDataFromIntervals(
      log.t, log.accelerometer, log.gyroscope, sim::RestRanges(log),
      design.log.accelerometer.noise.white_sigma, design.log.gyroscope.noise.white_sigma);
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimators::CalibrateGyroByIntegration(
        data, design.log.accelerometer.model, design.log.gravity_mps2, design.options));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_IntegrationFitLogImu)->Unit(benchmark::kMillisecond);

// One point of a white-noise sample-size sweep in aggregate mode, one thread: its
// cost must not depend on N (the position means are drawn from their law, not from
// N samples). The argument is N.
void BM_SweepPointAggregate(benchmark::State& state) {
  RunTable1(state, "aggregate", 100000, 1,
            {"samples_per_position=" + std::to_string(state.range(0))});
}
BENCHMARK(BM_SweepPointAggregate)
    ->Arg(100)
    ->Arg(1000000)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// A block of Table 1 (256 aggregate trials, both sensors) of a run of 10^6 trials, so
// its sketches are histograms as in the runs that go to a cluster, on its way from a
// rank to rank 0's accumulator. BM_BlockToRankZero: what rank 0 does with every
// message besides receiving it: decode (and check) and merge in block order. Its
// bytes are the counter "bytes". BM_BlockEncode: the rank's share, the encoding.
BlockResult BlockOfALargeRun() {
  const StudyConfig config = LoadStudyConfig(kTable1, {"noise_generation=aggregate"});
  const PlanPoint point{MakeSensorSetups(config), 1, 1000000, false, nullptr};
  return RunBlock(point, 0, 256);
}

void BM_BlockToRankZero(benchmark::State& state) {
  std::string bytes;
  AppendBlockResult(BlockOfALargeRun(), 2, bytes);
  StudyAccumulator merged;
  for (auto _ : state) {
    merged.Merge(DecodeBlockResult(bytes).accumulator);
    benchmark::DoNotOptimize(merged.trials);
  }
  state.counters["bytes"] = static_cast<double>(bytes.size());
}
BENCHMARK(BM_BlockToRankZero);

void BM_BlockEncode(benchmark::State& state) {
  const BlockResult block = BlockOfALargeRun();
  std::string bytes;
  for (auto _ : state) {
    bytes.clear();
    AppendBlockResult(block, 2, bytes);
    benchmark::DoNotOptimize(bytes.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes.size());
}
BENCHMARK(BM_BlockEncode);

// A batch of such blocks, as a rank sends it (engine/block_batch.h): blocks 0 to
// n - 1 of the run, n = 1, 19 and 157 (the fewest and the most a batch of Table 1
// aggregate takes: BatchBlocksFor's and an eighth of it).
// BM_BatchToRankZero: rank 0's decoding, checking and merging of it; items: blocks,
// so its time per item is rank 0's per block. BM_BatchOnARank: the rank's share, the
// batch made of its blocks and encoded. The counter "bytes" is per block.
std::string BatchOfALargeRun(std::int64_t blocks) {
  const StudyConfig config = LoadStudyConfig(kTable1, {"noise_generation=aggregate"});
  const PlanPoint point{MakeSensorSetups(config), 1, 1000000, false, nullptr};
  BatchBuilder batch;
  for (std::int64_t b = 0; b < blocks; ++b)
    batch.Add(RunBlock(point, 256 * b, 256 * (b + 1)));
  std::string bytes;
  AppendBatchResult(std::move(batch).Take(), 2, bytes);
  return bytes;
}

void BM_BatchToRankZero(benchmark::State& state) {
  const std::int64_t blocks = state.range(0);
  const std::string bytes = BatchOfALargeRun(blocks);
  StudyAccumulator merged;
  for (auto _ : state) {
    MergeBlockResult(merged, DecodeBatchResult(bytes));
    benchmark::DoNotOptimize(merged.trials);
  }
  state.SetItemsProcessed(state.iterations() * blocks);
  state.counters["bytes"] =
      static_cast<double>(bytes.size()) / static_cast<double>(blocks);
}
BENCHMARK(BM_BatchToRankZero)->Arg(1)->Arg(19)->Arg(157);

void BM_BatchOnARank(benchmark::State& state) {
  const std::int64_t blocks = state.range(0);
  const StudyConfig config = LoadStudyConfig(kTable1, {"noise_generation=aggregate"});
  const PlanPoint point{MakeSensorSetups(config), 1, 1000000, false, nullptr};
  std::vector<BlockResult> results;
  for (std::int64_t b = 0; b < blocks; ++b) {
    results.push_back(RunBlock(point, 256 * b, 256 * (b + 1)));
  }
  std::string bytes;
  for (auto _ : state) {
    BatchBuilder batch;
    for (const BlockResult& r : results) batch.Add(r);
    bytes.clear();
    AppendBatchResult(std::move(batch).Take(), 2, bytes);
    benchmark::DoNotOptimize(bytes.data());
  }
  state.SetItemsProcessed(state.iterations() * blocks);
}
BENCHMARK(BM_BatchOnARank)->Arg(157);

}  // namespace
}  // namespace mpcal::experiments
