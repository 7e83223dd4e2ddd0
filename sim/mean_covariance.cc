// SPDX-License-Identifier: BSD-3-Clause
#include "sim/mean_covariance.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/noise_process.h"

namespace mpcal::sim {
namespace {

void ValidateSamples(std::span<const int> samples) {
  if (samples.empty()) {
    throw std::invalid_argument(
        "PositionMeanCovariance: no positions (samples is empty)");
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (samples[i] < 1) {
      throw std::invalid_argument("PositionMeanCovariance: samples[" + std::to_string(i) +
                                  "] = " + std::to_string(samples[i]) + " must be >= 1");
    }
  }
}

// Adds the covariance of one process' window means to C, by the recursion of the
// header: P = Var e_i, toward[j] = Cov(M_j, e_i) and then Cov(M_j, L_i).
void AddCorrelatedProcess(const CorrelatedProcess& p, std::span<const int> samples,
                          Eigen::MatrixXd& C) {
  if (!p.on) return;
  const auto n = static_cast<Eigen::Index>(samples.size());
  std::vector<double> toward(samples.size(), 0.0);
  double P = p.initial_sd * p.initial_sd;
  double var_last = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (i > 0) {
      P = p.gap.phi * p.gap.phi * var_last + p.gap.variance;        // P_{i+1}
      for (Eigen::Index j = 0; j < i; ++j) toward[j] *= p.gap.phi;  // R_j,i+1
    }
    const WindowLaw w = MakeWindowLaw(p.sample, samples[static_cast<std::size_t>(i)]);
    C(i, i) += w.mean_gain * w.mean_gain * P + w.var_mean;  // Var M_i
    for (Eigen::Index j = 0; j < i; ++j) {
      const double c = w.mean_gain * toward[j];  // Cov(M_j, M_i)
      C(i, j) += c;
      C(j, i) += c;
      toward[j] *= w.last_gain;  // Cov(M_j, L_i)
    }
    toward[i] = w.mean_gain * w.last_gain * P + w.cov;  // Cov(M_i, L_i)
    var_last = w.last_gain * w.last_gain * P + w.var_last;
  }
}

}  // namespace

bool CorrelatesPositions(const NoiseModel& noise) {
  return noise.bias_instability_sigma > 0.0 || noise.random_walk_per_sqrt_s > 0.0 ||
         noise.turn_on_sigma > 0.0;
}

Eigen::MatrixXd PositionMeanCovariance(const MeanCovarianceOptions& options,
                                       std::span<const int> samples) {
  const NoiseModel& noise = options.noise;
  ValidateNoiseModel(noise, options.sample_rate_hz, /*raw=*/true,
                     "MeanCovarianceOptions.noise",
                     "MeanCovarianceOptions.sample_rate_hz");
  if (!std::isfinite(options.transition_s) || options.transition_s < 0.0) {
    throw std::invalid_argument(
        "MeanCovarianceOptions.transition_s = " + std::to_string(options.transition_s) +
        " must be finite and >= 0");
  }
  ValidateSamples(samples);
  const auto n = static_cast<Eigen::Index>(samples.size());
  const double white = WhiteSigmaPerSample(noise, options.sample_rate_hz);
  const double on = noise.turn_on_sigma;
  Eigen::MatrixXd C = Eigen::MatrixXd::Constant(n, n, on * on);  // turn-on
  for (Eigen::Index i = 0; i < n; ++i) {
    C(i, i) += white * white / samples[static_cast<std::size_t>(i)];  // (W)
  }
  const std::vector<int> no_windows;
  AddCorrelatedProcess(MakeBiasInstability(noise, options.sample_rate_hz,
                                           options.transition_s, no_windows),
                       samples, C);  // (GM)
  AddCorrelatedProcess(
      MakeRandomWalk(noise, options.sample_rate_hz, options.transition_s, no_windows),
      samples, C);  // (RW)
  return C;
}

}  // namespace mpcal::sim
