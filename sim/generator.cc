// SPDX-License-Identifier: BSD-3-Clause
#include "sim/generator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "estimators/base/number_text.h"
#include "sim/internal/position_checks.h"
#include "sim/normal.h"

namespace mpcal::sim {
namespace {

[[noreturn]] void Reject(const std::string& field, const std::string& value,
                         const std::string& constraint) {
  throw std::invalid_argument("GeneratorOptions." + field + " = " + value + ": " +
                              constraint);
}

// The positions' own counts, one >= 1 per direction; or, without them,
// samples_per_position >= 1.
void ValidateSampleCounts(const GeneratorOptions& options) {
  const std::vector<int>& samples = options.positions.samples;
  if (samples.empty()) {
    if (options.samples_per_position < 1) {
      Reject("samples_per_position", std::to_string(options.samples_per_position),
             "must be >= 1");
    }
    return;
  }
  const std::size_t n = options.positions.directions.size();
  if (samples.size() != n) {
    Reject("positions.samples", std::to_string(samples.size()) + " counts",
           "needs one per direction (" + std::to_string(n) + ")");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (samples[i] < 1) {
      Reject("positions.samples[" + std::to_string(i) + "]", std::to_string(samples[i]),
             "must be >= 1");
    }
  }
}

void Validate(const GeneratorOptions& options) {
  ValidatePositionSet(options.positions, "GeneratorOptions");
  if (!std::isfinite(options.reference) || options.reference == 0.0) {
    Reject("reference", NumberText(options.reference), "must be finite and non-zero");
  }
  ValidateSampleCounts(options);
  if (!std::isfinite(options.transition_s) || options.transition_s < 0.0) {
    Reject("transition_s", NumberText(options.transition_s), "must be finite and >= 0");
  }
  if (options.mode != NoiseGeneration::kAggregate &&
      options.mode != NoiseGeneration::kRaw) {
    Reject("mode", std::to_string(static_cast<int>(options.mode)),
           "must be kAggregate or kRaw");
  }
  ValidateNoiseModel(options.truth.noise, options.sample_rate_hz,
                     options.mode == NoiseGeneration::kRaw,
                     "GeneratorOptions.truth.noise", "GeneratorOptions.sample_rate_hz");
}

// One process' window mean of `axis` at position i, whose window law is w, from
// the aggregate variates (9 per position: entry, z1, z2 for each axis); advances
// x_last to the state at the position's last sample.
double AggregateWindowMean(const CorrelatedProcess& p, const WindowLaw& w, int position,
                           int axis, std::span<const float> variates, double& x_last) {
  const float* v = variates.data() + 9 * static_cast<std::size_t>(position);
  const double x0 = EnterPosition(p, position == 0, x_last, v[axis]);
  const double z1 = v[3 + axis], z2 = v[6 + axis];
  x_last = w.last_gain * x0 + w.l21 * z1 + w.l22 * z2;  // L
  return w.mean_gain * x0 + w.l11 * z1;                 // M
}

// The sum of x_0 .. x_{n-1} in double with 8 interleaved partial sums, combined
// pairwise at the end: a fixed order (the same bits on every machine) whose adds
// can overlap. Element k goes to partial k % 8, except the last n % 8, which go
// to partial 0. The elements arrive in pieces (RawSampler's chunks, so that no
// buffer holds a whole axis); the partials carry from piece to piece, and every
// piece but the last has a multiple of 8 elements (kChunk is one), so each piece
// starts at an element k = 0 mod 8 and every partial receives the same elements in
// the same order as in one pass over the whole axis: the bits do not depend on
// the chunk size. A piece after one of another length throws (logic_error).
class PartialSums {
 public:
  template <typename T>
  void Add(std::span<const T> x) {
    if (ragged_) throw std::logic_error("PartialSums: a piece after a ragged one");
    double partial[kPartials];
    std::copy_n(partial_, kPartials, partial);
    std::size_t i = 0;
    for (; i + kPartials <= x.size(); i += kPartials) {
      for (std::size_t j = 0; j < kPartials; ++j) partial[j] += x[i + j];
    }
    for (; i < x.size(); ++i) partial[0] += x[i];
    std::copy_n(partial, kPartials, partial_);
    ragged_ = x.size() % kPartials != 0;
  }
  double Total() const {
    const double* p = partial_;
    return ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
  }

 private:
  static constexpr std::size_t kPartials = 8;
  double partial_[kPartials] = {};
  bool ragged_ = false;  // a piece of a size not a multiple of 8 came: the last
};
static_assert(RawSampler::kChunk % 8 == 0, "PartialSums: chunks of a multiple of 8");

// The reads of one axis: min(kChunk, N - done) samples, done = 0, kChunk, ...;
// GenerationCancelled before a chunk once `cancel` is set.
template <typename Read>
void ForEachChunk(std::size_t samples, const std::atomic<bool>* cancel, Read read) {
  for (std::size_t done = 0; done < samples; done += RawSampler::kChunk) {
    if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) {
      throw GenerationCancelled();
    }
    read(std::min(RawSampler::kChunk, samples - done));
  }
}

// The options checked, then their rig.
Rig MakeRig(const GeneratorOptions& options) {
  Validate(options);
  return Rig(options.positions, options.sensor, options.reference, options.rig,
             options.samples_per_position, options.sample_rate_hz);
}

// The distinct sample counts of the visits, ascending: one window law each.
std::vector<int> DistinctCounts(std::vector<int> counts) {
  std::sort(counts.begin(), counts.end());
  counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
  return counts;
}

}  // namespace

Generator::Generator(GeneratorOptions options)
    : options_(std::move(options)), rig_(MakeRig(options_)) {
  if (!rig_.random()) {
    GeneratorWorkspace workspace;
    ComputeTrueMeans(RandomKey{}, options_.truth.model, workspace);  // draws nothing
    true_means_ = std::move(workspace.true_means);
  }
  const NoiseModel& noise = options_.truth.noise;
  const std::vector<int> window_counts = DistinctCounts(rig_.visit_samples());
  noise_ = MakeSampleNoise(noise, options_.sample_rate_hz, options_.transition_s,
                           window_counts);
  for (const int n : rig_.visit_samples()) {
    const auto at = std::lower_bound(window_counts.begin(), window_counts.end(), n);
    window_of_.push_back(static_cast<int>(at - window_counts.begin()));
    white_mean_sd_.push_back(noise_.white_sigma / std::sqrt(static_cast<double>(n)));
  }
  white_only_ = !noise_.bias.on && !noise_.walk.on && !(noise.turn_on_sigma > 0.0) &&
                !(noise.quantization_step > 0.0);
}

void Generator::DrawAggregateVariates(const RandomKey& key,
                                      GeneratorWorkspace& workspace) const {
  workspace.normals.resize(3 * static_cast<std::size_t>(num_visits()));
  const StreamId stream{0, static_cast<std::uint32_t>(options_.sensor),
                        StreamTag::kWhiteAggregate};
  FastNormals(key, stream, 0, workspace.normals);
  if (white_only_) return;
  const auto sensor = static_cast<std::uint32_t>(options_.sensor);
  const std::size_t n = 9 * static_cast<std::size_t>(num_visits());
  if (noise_.bias.on) {
    workspace.bias_normals.resize(n);
    FastNormals(key, StreamId{0, sensor, StreamTag::kBiasInstabilityAggregate}, 0,
                workspace.bias_normals);
  }
  if (noise_.walk.on) {
    workspace.walk_normals.resize(n);
    FastNormals(key, StreamId{0, sensor, StreamTag::kRandomWalkAggregate}, 0,
                workspace.walk_normals);
  }
}

Eigen::Vector3d Generator::AggregateWhiteNoise(
    int position, const GeneratorWorkspace& workspace) const {
  const float* z = workspace.normals.data() + 3 * position;
  return white_mean_sd_[static_cast<std::size_t>(position)] *
         Eigen::Vector3d(z[0], z[1], z[2]);  // sigma / sqrt(N_i) z
}

// sigma (1/N) sum z_k per axis: the float variates summed first, sigma applied
// once (the Table 1 hot loop; not bitwise the mean of RawSampler's sigma z_k).
Eigen::Vector3d Generator::RawWhiteNoise(const RandomKey& key, int position,
                                         const std::atomic<bool>* cancel) const {
  const int samples = SamplesAt(position);
  const auto n = static_cast<std::size_t>(samples);
  RawSampler sampler(noise_, key, RawWindow{options_.sensor, position, samples});
  Eigen::Vector3d noise;
  for (int axis = 0; axis < 3; ++axis) {
    PartialSums sum;
    ForEachChunk(n, cancel,
                 [&](std::size_t chunk) { sum.Add(sampler.NextWhite(chunk)); });
    const double mean_z = sum.Total() / static_cast<double>(n);
    noise[axis] = noise_.white_sigma * mean_z;
  }
  return noise;
}

Eigen::Vector3d Generator::AggregateMean(int position, const Eigen::Vector3d& base,
                                         const GeneratorWorkspace& workspace,
                                         States& states) const {
  Eigen::Vector3d mean = base + AggregateWhiteNoise(position, workspace);
  const auto law =
      static_cast<std::size_t>(window_of_[static_cast<std::size_t>(position)]);
  for (int axis = 0; axis < 3; ++axis) {
    if (noise_.bias.on) {
      mean[axis] += AggregateWindowMean(noise_.bias, noise_.bias.windows[law], position,
                                        axis, workspace.bias_normals, states[axis].bias);
    }
    if (noise_.walk.on) {
      mean[axis] += AggregateWindowMean(noise_.walk, noise_.walk.windows[law], position,
                                        axis, workspace.walk_normals, states[axis].walk);
    }
  }
  return mean;
}

// Every sample of RawSampler, in chunks of workspace.samples, summed. With
// quantization the mean of the readings Q(base + y_k); without, base + the mean
// of y_k (base added once).
Eigen::Vector3d Generator::RawMean(const RandomKey& key, int position,
                                   const Eigen::Vector3d& base,
                                   GeneratorWorkspace& workspace, States& states) const {
  const bool quantized = noise_.quantization_step > 0.0;
  if (!noise_.bias.on && !noise_.walk.on && !quantized) {
    return base + RawWhiteNoise(key, position, workspace.cancel);
  }
  const int samples = SamplesAt(position);
  const auto n = static_cast<std::size_t>(samples);
  // Within the capacity once the workspace has held the largest window's chunk.
  workspace.samples.resize(std::min(n, RawSampler::kChunk));
  RawSampler sampler(noise_, key, RawWindow{options_.sensor, position, samples});
  Eigen::Vector3d mean;
  for (int axis = 0; axis < 3; ++axis) {
    PartialSums sum;
    ForEachChunk(n, workspace.cancel, [&](std::size_t chunk) {
      const std::span<double> y = std::span(workspace.samples).first(chunk);
      if (quantized) {
        sampler.NextReadings(y, base[axis], states[axis]);  // (Q)
      } else {
        sampler.NextNoise(y, states[axis]);
      }
      sum.Add(std::span<const double>(y));
    });
    const double mean_y = sum.Total() / static_cast<double>(n);
    mean[axis] = quantized ? mean_y : base[axis] + mean_y;
  }
  return mean;
}

void Generator::Fill(int position, const Eigen::Vector3d& mean,
                     estimators::StaticObservation& o) const {
  o.mean = mean;
  o.sample_count = SamplesAt(position);
  o.sigma = noise_.white_sigma;
  o.direction = rig_.nominal_directions()[static_cast<std::size_t>(position)];
}

void Generator::ComputeTrueMeans(const RandomKey& key,
                                 const estimators::CalibrationModel& model,
                                 GeneratorWorkspace& workspace) const {
  const auto n = static_cast<std::size_t>(num_visits());
  workspace.true_means.resize(n);  // no allocation once the workspace is warm
  const std::span<Eigen::Vector3d> means(workspace.true_means);
  rig_.TrueInputs(key, means, workspace.rig);
  for (Eigen::Vector3d& m : means) m = model.Forward(m);  // (4)
}

std::span<const Eigen::Vector3d> Generator::TrueMeans(
    const RandomKey& key, GeneratorWorkspace& workspace) const {
  if (!rig_.random()) return true_means_;
  ComputeTrueMeans(key, options_.truth.model, workspace);
  return workspace.true_means;
}

// White noise only (the Table 1 studies): the loop as it was before the other
// processes existed, so that their branches cost this path nothing.
void Generator::GenerateWhiteOnly(const RandomKey& key,
                                  std::span<const Eigen::Vector3d> true_means,
                                  std::span<estimators::StaticObservation> out,
                                  GeneratorWorkspace& workspace) const {
  const bool aggregate = options_.mode == NoiseGeneration::kAggregate;
  if (aggregate) DrawAggregateVariates(key, workspace);
  for (int i = 0; i < num_visits(); ++i) {
    const Eigen::Vector3d white = aggregate ? AggregateWhiteNoise(i, workspace)
                                            : RawWhiteNoise(key, i, workspace.cancel);
    Fill(i, true_means[static_cast<std::size_t>(i)] + white,
         out[static_cast<std::size_t>(i)]);
  }
}

void Generator::CheckOut(std::span<const estimators::StaticObservation> out) const {
  if (out.size() != static_cast<std::size_t>(num_visits())) {
    throw std::invalid_argument("Generator::Generate: out has " +
                                std::to_string(out.size()) + " elements, expected " +
                                std::to_string(num_visits()) + " (one per position)");
  }
}

void Generator::Generate(std::uint64_t seed, std::uint64_t trial,
                         std::span<estimators::StaticObservation> out,
                         GeneratorWorkspace& workspace) const {
  CheckOut(out);
  const RandomKey key = MakeRandomKey(seed, trial);
  GenerateAbout(key, TrueMeans(key, workspace), out, workspace);
}

void Generator::Generate(std::uint64_t seed, std::uint64_t trial,
                         const estimators::CalibrationModel& model,
                         std::span<estimators::StaticObservation> out,
                         GeneratorWorkspace& workspace) const {
  CheckOut(out);
  const RandomKey key = MakeRandomKey(seed, trial);
  ComputeTrueMeans(key, model, workspace);
  GenerateAbout(key, workspace.true_means, out, workspace);
}

void Generator::GenerateAbout(const RandomKey& key,
                              std::span<const Eigen::Vector3d> true_means,
                              std::span<estimators::StaticObservation> out,
                              GeneratorWorkspace& workspace) const {
  if (white_only_ && !rig_.random()) {
    GenerateWhiteOnly(key, true_means, out, workspace);
    return;
  }
  const bool aggregate = options_.mode == NoiseGeneration::kAggregate;
  if (aggregate) DrawAggregateVariates(key, workspace);
  const std::array<double, 3> c = TurnOnBias(options_.truth.noise, key, options_.sensor);
  const Eigen::Vector3d turn_on(c[0], c[1], c[2]);
  States states{};
  // Positions in the order they are visited, N_i samples each; the states carry
  // from position i - 1 to position i across the gap.
  for (int i = 0; i < num_visits(); ++i) {
    const Eigen::Vector3d base = true_means[static_cast<std::size_t>(i)] + turn_on;
    Fill(i,
         aggregate ? AggregateMean(i, base, workspace, states)
                   : RawMean(key, i, base, workspace, states),
         out[static_cast<std::size_t>(i)]);
  }
}

}  // namespace mpcal::sim
