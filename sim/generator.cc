#include "sim/generator.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "sim/normal.h"

namespace mpcal::sim {
namespace {

constexpr double kUnitTolerance = 1e-6;

[[noreturn]] void Reject(const std::string& field, const std::string& value,
                         const char* constraint) {
  throw std::invalid_argument("GeneratorOptions." + field + " = " + value + ": " +
                              constraint);
}

void ValidatePositions(const PositionSet& positions) {
  if (positions.directions.empty()) {
    Reject("positions", "'" + positions.name + "' (empty)",
           "needs at least one position");
  }
  for (std::size_t i = 0; i < positions.directions.size(); ++i) {
    const Eigen::Vector3d& u = positions.directions[i];
    if (!u.allFinite() || std::abs(u.norm() - 1.0) > kUnitTolerance) {
      Reject("positions.directions[" + std::to_string(i) + "]",
             "norm " + std::to_string(u.norm()), "must be a finite unit vector");
    }
  }
}

void Validate(const GeneratorOptions& options) {
  ValidatePositions(options.positions);
  if (!std::isfinite(options.reference) || options.reference == 0.0) {
    Reject("reference", std::to_string(options.reference), "must be finite and non-zero");
  }
  if (options.samples_per_position < 1) {
    Reject("samples_per_position", std::to_string(options.samples_per_position),
           "must be >= 1");
  }
  const double sigma = options.truth.noise.white_sigma;
  if (!std::isfinite(sigma) || sigma < 0.0) {
    Reject("truth.noise.white_sigma", std::to_string(sigma), "must be finite and >= 0");
  }
  const estimators::ParamVector& xi = options.truth.model.xi();
  for (int p = 0; p < estimators::kNumParams; ++p) {
    if (!std::isfinite(xi[p])) {
      Reject("truth.model.xi[" + std::string(estimators::ParamName(p)) + "]",
             std::to_string(xi[p]), "must be finite");
    }
  }
  if (options.mode != NoiseGeneration::kAggregate &&
      options.mode != NoiseGeneration::kRaw) {
    Reject("mode", std::to_string(static_cast<int>(options.mode)),
           "must be kAggregate or kRaw");
  }
}

// sum x[0..n) in double, with 8 interleaved partial sums combined pairwise: a
// fixed order (the same bits on every machine) whose adds can overlap.
double Sum(std::span<const float> x) {
  constexpr std::size_t kPartials = 8;
  double partial[kPartials] = {};
  std::size_t i = 0;
  for (; i + kPartials <= x.size(); i += kPartials) {
    for (std::size_t j = 0; j < kPartials; ++j) partial[j] += x[i + j];
  }
  for (; i < x.size(); ++i) partial[0] += x[i];
  return ((partial[0] + partial[1]) + (partial[2] + partial[3])) +
         ((partial[4] + partial[5]) + (partial[6] + partial[7]));
}

}  // namespace

Generator::Generator(GeneratorOptions options) : options_(std::move(options)) {
  Validate(options_);
  true_means_.reserve(options_.positions.directions.size());
  for (const Eigen::Vector3d& u : options_.positions.directions) {
    true_means_.push_back(options_.truth.model.Forward(options_.reference * u));  // (4)
  }
}

void Generator::DrawAggregateVariates(const RandomKey& key,
                                      GeneratorWorkspace& workspace) const {
  workspace.normals.resize(3 * static_cast<std::size_t>(num_positions()));
  const StreamId stream{0, static_cast<std::uint32_t>(options_.sensor),
                        StreamTag::kWhiteAggregate};
  FastNormals(key, stream, 0, workspace.normals);
}

Eigen::Vector3d Generator::AggregateWhiteNoise(int position,
                                               const GeneratorWorkspace& workspace) const {
  const float* z = workspace.normals.data() + 3 * position;
  const double n = options_.samples_per_position;
  return (options_.truth.noise.white_sigma / std::sqrt(n)) * Eigen::Vector3d(z[0], z[1], z[2]);
}

Eigen::Vector3d Generator::RawWhiteNoise(const RandomKey& key, int position,
                                         GeneratorWorkspace& workspace) const {
  const auto n = static_cast<std::size_t>(options_.samples_per_position);
  workspace.normals.resize(3 * n);  // no allocation once the workspace is warm
  const StreamId stream{static_cast<std::uint32_t>(position),
                        static_cast<std::uint32_t>(options_.sensor),
                        StreamTag::kWhiteRaw};
  FastNormals(key, stream, 0, workspace.normals);
  const std::span<const float> normals(workspace.normals);
  Eigen::Vector3d noise;
  for (int axis = 0; axis < 3; ++axis) {
    const double mean_z = Sum(normals.subspan(axis * n, n)) / static_cast<double>(n);
    noise[axis] = options_.truth.noise.white_sigma * mean_z;
  }
  return noise;
}

void Generator::Generate(std::uint64_t seed, std::uint64_t trial,
                         std::span<estimators::StaticObservation> out,
                         GeneratorWorkspace& workspace) const {
  if (out.size() != static_cast<std::size_t>(num_positions())) {
    throw std::invalid_argument("Generator::Generate: out has " +
                                std::to_string(out.size()) + " elements, expected " +
                                std::to_string(num_positions()) + " (one per position)");
  }
  const RandomKey key = MakeRandomKey(seed, trial);
  const bool aggregate = options_.mode == NoiseGeneration::kAggregate;
  if (aggregate) DrawAggregateVariates(key, workspace);
  // Positions in the order they are visited, samples_per_position samples each.
  for (int i = 0; i < num_positions(); ++i) {
    const Eigen::Vector3d white =
        aggregate ? AggregateWhiteNoise(i, workspace) : RawWhiteNoise(key, i, workspace);
    // Time-correlated noise joins here: bias instability (Gauss-Markov) and rate
    // random walk are per-axis states carried from position i-1 to position i in
    // this loop, each drawn from its own StreamTag; aggregate mode adds the exact
    // law of their window means, raw mode their per-sample paths. Quantization
    // acts on each raw sample before the average (raw mode only).
    estimators::StaticObservation& o = out[static_cast<std::size_t>(i)];
    o.mean = true_means_[static_cast<std::size_t>(i)] + white;
    o.sample_count = options_.samples_per_position;
    o.sigma = options_.truth.noise.white_sigma;
    o.direction = options_.positions.directions[static_cast<std::size_t>(i)];
  }
}

}  // namespace mpcal::sim
