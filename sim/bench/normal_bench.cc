// SPDX-License-Identifier: BSD-3-Clause
// Cost of the normal variates and of one trial of synthetic data (one thread).
// items/s is variates per second for the transforms, trials per second for
// Generate; ns per item = 1e9 / items_per_second.

#include <benchmark/benchmark.h>

#include <vector>

#include "estimators/base/units.h"
#include "sim/generator.h"
#include "sim/normal.h"

namespace mpcal::sim {
namespace {

constexpr RandomKey kKey{1, 2};

// The fast batch transform at one SIMD level (0 baseline, 1 AVX2, 2 AVX-512),
// in batches of state.range(1) variates.
void BM_FastNormals(benchmark::State& state) {
  const auto level = static_cast<SimdLevel>(state.range(0));
  if (static_cast<int>(level) > static_cast<int>(BestSimdLevel())) {
    state.SkipWithError("SIMD level not supported by this CPU");
    return;
  }
  std::vector<float> batch(static_cast<std::size_t>(state.range(1)));
  std::uint32_t position = 0;
  for (auto _ : state) {
    FastNormals(level, kKey, StreamId{position++, 0, StreamTag::kWhiteRaw}, 0, batch);
    benchmark::DoNotOptimize(batch.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(1));
}
BENCHMARK(BM_FastNormals)->ArgNames({"simd", "batch"})->ArgsProduct({{0, 1, 2}, {4096}});

void BM_PreciseNormals(benchmark::State& state) {
  std::vector<double> batch(static_cast<std::size_t>(state.range(0)));
  std::uint32_t position = 0;
  for (auto _ : state) {
    PreciseNormals(kKey, StreamId{position++, 0, StreamTag::kWhiteAggregate}, 0, batch);
    benchmark::DoNotOptimize(batch.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_PreciseNormals)->ArgName("batch")->Arg(4096);

// Trials of `options`' generator, one per iteration.
void GenerateTrials(benchmark::State& state, const GeneratorOptions& options) {
  const Generator generator(options);
  GeneratorWorkspace workspace;
  std::vector<estimators::StaticObservation> out(
      static_cast<std::size_t>(generator.num_visits()));
  std::uint64_t trial = 0;
  for (auto _ : state) {
    generator.Generate(1, trial++, out, workspace);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}

// One trial: 26 positions (cube26) x 4100 samples, the paper's design.
void BM_Generate(benchmark::State& state) {
  GeneratorOptions options;
  options.truth.noise.white_sigma = 0.05;
  options.positions = MakePositionSet("cube26");
  options.reference = kStandardGravityMps2;
  options.samples_per_position = 4100;
  options.mode =
      state.range(0) == 0 ? NoiseGeneration::kAggregate : NoiseGeneration::kRaw;
  GenerateTrials(state, options);
  state.SetLabel(state.range(0) == 0 ? "aggregate" : "raw");
}
BENCHMARK(BM_Generate)->ArgName("raw")->Arg(0)->Arg(1);

// One aggregate trial of a gyroscope on a turntable with every rig error on (pose
// error, rate error and scatter, Earth rate; one way, 26 visits): the rig's cost
// against BM_Generate/raw:0, whose true means are fixed.
void BM_GenerateRig(benchmark::State& state) {
  GeneratorOptions options;
  options.sensor = SensorKind::kGyroscope;
  options.truth.noise.white_sigma = 0.01;
  options.positions = MakePositionSet("cube26");
  options.reference = 0.5236;
  options.samples_per_position = 4100;
  options.sample_rate_hz = 819.2;
  options.rig = {.pose_sigma_rad = 1e-3,
                 .rate_error = 1e-4,
                 .rate_jitter_sigma = 1e-4,
                 .latitude_rad = 0.986};
  GenerateTrials(state, options);
}
BENCHMARK(BM_GenerateRig);

}  // namespace
}  // namespace mpcal::sim
