// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The full weight of a log's Gauss-Helmert fit (weighting: full): the sensor's rate
// random walk measured in the log's initial static stretch, and the covariance of
// the used intervals' means it implies with their own sample times.
//
// Noise model of each axis: y_k = mu + c + e_k + r(t_k), e white with the per-sample
// sigma of (P) (log_calibration.h), r a random walk, Cov(r(t), r(s)) = K^2 min(t, s)
// from the log's first sample. The covariance of the means of intervals i, j (N_i,
// N_j samples at times t_ik) is
//
//   C_ij = delta_ij sigma^2 / N_i + K^2 S_ij,
//   S_ij = (1 / (N_i N_j)) sum_k sum_l min(t_ik, t_jl)
//        = mean_k(t_ik)                        (i entirely before j)
//   S_ii = (1 / N_i^2) sum_k (2 (N_i - k) - 1) t_i(k)   (times ascending, k from 0)
//
// The random walk's value at the log's start, and any constant offset, are the same
// in every interval and go into the bias. Bias instability (a Gauss-Markov process)
// is not modelled: its correlation time is rarely resolved in a stretch of 30-60 s.
//
// K from the Allan variance of the stretch [IEEE952]: the octave points of the three
// axes (logs/allan.h, at the stretch's mean rate) fitted by weighted least squares
//
//   avar(tau) = Q / tau + R tau / 3,   Q = N^2 (white), R = K^2                 (F)
//
// with weights edf_j / v_j^2 (the relative error of each point): v_j the measured
// variance at the start, then the fitted model's, with the edf of the noise that
// dominates the point (white or random walk), a few times over (weighting by the
// measured variances alone biases K low); Q, R >= 0 (a negative one is set to 0 and
// the other fitted alone).

#include <Eigen/Core>
#include <span>
#include <vector>

#include "experiments/logs/static_intervals.h"

namespace mpcal::experiments {

struct RandomWalkFit {
  double white_density = 0.0;  // N [units / sqrt(Hz)]: sqrt(Q) of (F)
  double random_walk = 0.0;    // K [units / sqrt(s)]: sqrt(R) of (F)
  int points = 0;              // Allan points fitted (three axes)
};

// (F) on the samples [0, end) of the log (t [s], samples in SI). Throws
// std::invalid_argument unless 4 <= end <= size and the times increase.
RandomWalkFit FitRandomWalk(std::span<const double> t,
                            std::span<const Eigen::Vector3d> samples, std::size_t end);

// C above for intervals[used[0]], intervals[used[1]], ... (each of samples [begin,
// end) of t, in time order, not overlapping). Exactly symmetric. Throws
// std::invalid_argument for intervals out of order or beyond t, sigma or K not
// finite and >= 0.
Eigen::MatrixXd IntervalMeanCovariance(std::span<const double> t,
                                       const std::vector<LogInterval>& intervals,
                                       const std::vector<std::size_t>& used,
                                       double white_sigma, double random_walk);

}  // namespace mpcal::experiments
