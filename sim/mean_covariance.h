// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The covariance of one axis' position means under every noise process of a
// NoiseModel: the law aggregate mode draws them from (sim/noise_process.h), whole.
//
// The positions are visited in order, N_i samples each, with the gap h = dt +
// transition_s from the last sample of one to the first of the next. Each axis has
// its own realisation of every process, with the same parameters, so the means of
// two axes are independent and every axis has the same n x n covariance C of the
// means m_i of its positions (the stacked 3n means have I_3 (x) C):
//
//   C = diag(sigma_d^2 / N_i)                          white (W)
//     + sigma_on^2 1 1^T                               turn-on, one c per trial
//     + C_GM + C_RW                                    (GM), (RW)
//
// For a LinearStep process x (GM or RW), position i with window law
// (g_i, h_i, V_i, X_i, U_i) = (mean_gain, last_gain, var_mean, cov, var_last) of
// MakeWindowLaw at N_i, its mean and last state given its entry state e_i are
//   M_i = g_i e_i + u_i,   L_i = h_i e_i + v_i   (u_i, v_i independent of e_i),
//   e_0 ~ N(0, initial_sd^2),   e_{i+1} = phi_gap L_i + gap noise,
// so, with P_i = Var e_i and R_ji = Cov(M_j, e_i) for j < i:
//   Var M_i       = g_i^2 P_i + V_i,          Cov(M_j, M_i) = g_i R_ji
//   Var L_i       = h_i^2 P_i + U_i,          Cov(M_i, L_i) = g_i h_i P_i + X_i
//   P_{i+1}       = phi_gap^2 Var L_i + gap.variance
//   R_j,i+1       = phi_gap Cov(M_j, L_i),    Cov(M_j, L_i) = h_i R_ji  (j < i)
// O(n^2) time. Quantization (raw mode) is not Gaussian and not in C: it is the
// law of the means without it.

#include <Eigen/Core>
#include <span>

#include "sim/sensor_truth.h"

namespace mpcal::sim {

struct MeanCovarianceOptions {
  NoiseModel noise;             // as ValidateNoiseModel accepts it (raw or not)
  double sample_rate_hz = 0.0;  // fs, as ValidateNoiseModel needs it
  double transition_s = 0.0;    // >= 0
};

// C above for positions with `samples` = N_i (each >= 1, at least one). Throws
// std::invalid_argument naming the bad field otherwise. C is exactly symmetric.
Eigen::MatrixXd PositionMeanCovariance(const MeanCovarianceOptions& options,
                                       std::span<const int> samples);

// Whether the noise correlates the positions' means: bias instability, random
// walk or turn-on bias on. Without, C is diag(sigma_d^2 / N_i).
bool CorrelatesPositions(const NoiseModel& noise);

}  // namespace mpcal::sim
