// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Diagnostics of a converged calibration fit against its observations: the
// a-posteriori variance factor, each position's residual, its standardised residual,
// outlier flags, and the covariance scaled by the variance factor.
//
// At its solution xi^ every method is a linear least-squares problem in whitened
// rows: position i gives k rows r_i and a k x p Jacobian J_i (p = the parameters the
// method estimates), a change Delta of those parameters moving the rows to
// r_i + J_i Delta, with unit variance when the sigma_i are right:
//
//   norm (MPM, MMPM) [Paper, Eqs. (5), (7)], k = 1:
//     r_i = w_i / sqrt(M_i),  J_i = A_i / sqrt(M_i),  M_i = v_i |B_i|^2,
//     w_i = F(l_i, xi^) = |T^-1 (l_i - b)|^2 - K^2  the misclosure at the observed mean,
//     A_i, B_i of Eq. (7) at (l_i, xi^),  v_i = sigma_i^2 / N_i;
//   MSPM, k = 3:  r_i = e_i / sqrt(v_i),  e_i = l_i - (T K d_i + b),
//     J_i = -H(K d_i) / sqrt(v_i),  H = CalibrationModel::ForwardJacobian;
//   MSPM with the mounting rotation phi (mounting_rotation.h), k = 3, p = 12:
//     e_i = l_i - (T R^T K d_i + b) (M1),  J_i = -MountedForwardJacobian / sqrt(v_i);
//   SPM, k = 1 for an observation at a face d_i = s e_j (s = +-1), 0 elsewhere:
//     r_i = e_i / sqrt(v_i),  e_i = l_ij - (b_j + s K (1 + SF_j)),
//     J_i = -(s K, 1) / sqrt(v_i) in the columns (SF_j, b_j).
//
// The norm rows are first order in the noise: F is quadratic in l, so w_i differs
// from the linear term B_i (l_i - L_i) of Eq. (7) at the adjusted observation L_i by
// |T^-1 (l_i - L_i)|^2, and A_i, B_i are taken at l_i instead of L_i; both are
// relative errors of order sqrt(v_i) / K, the noise-to-reference ratio of one
// position's mean (~5e-4 for 4.7 mg noise and 100 samples). MSPM and SPM are linear
// in xi: their rows are exact. MSPM with the mounting rotation is linear in (A, b)
// (mounting_rotation.h), of which (xi, phi) is a reparameterisation: the same
// residuals, and the same hat matrix from the Jacobian at the solution.
//
// With the normal matrix N = sum_i J_i^T J_i and the hat blocks H_ii = J_i N^-1 J_i^T:
//
//   Omega = sum_i |r_i|^2,  redundancy r = (number of rows) - p,
//   sigma0^2 = Omega / r                                                     (D1)
//
// (norm: r = n - 9; MSPM: r = 3n - 9, with the mounting rotation 3n - 12; SPM: r = the
// face observations - 6, 0 for the six-position set, where sigma0^2 is not defined).
// Omega ~ chi2(r) and E[sigma0^2] = 1 when the model and the sigma_i are right. The
// leverage of a position is h_i = tr H_ii, with sum_i h_i = p. For a linear Gaussian
// model the fitted rows are (I - H) epsilon [Cook1982, Ch. 2], so Cov(r_i) = I - H_ii and
//
//   t_i = r_i^T (I - H_ii)^-1 r_i ~ chi2(k);  k = 1:  s_i = r_i / sqrt(1 - h_i) ~ N(0, 1)
//                                                                            (D2)
//
// s_i is the standardised residual (Baarda's w-test statistic with a known variance
// [Baarda1968]). A position with an eigenvalue of I - H_ii below
// kMinUnexplainedShare is not testable: it alone determines a combination of the
// parameters, and its residual is zero by construction (an SPM face visited once).
//
// Outliers, by data snooping [Baarda1968] with a Bonferroni bound: with n_t testable
// positions and a family-wise false-alarm rate alpha, each test is at alpha / n_t,
//
//   flag when t_i > c = Q_chi2(k)(1 - alpha / n_t),
//   for k = 1:  |s_i| > z = Q_N(0,1)(1 - alpha / (2 n_t)),  z^2 = c          (D3)
//
// (Q the quantile). An outlier leaks into the other rows through H (in the
// 26-position cube a 20-sigma error moves a neighbour's s by up to ~5.4), so only the
// largest t_i above c is flagged; that position is then removed from the linear
// problem (Delta re-solved without its rows, exact for the linear model) and the
// test repeated until no t_i exceeds c or no redundancy is left. When the model
// holds, P(any flag) <= alpha (Bonferroni).
//
//   scaled covariance = sigma0^2 * estimate.covariance                      (D4)
//
// the covariance when the sigma_i are right only up to a common factor.

#include <optional>
#include <span>
#include <vector>

#include "estimators/model/estimate.h"
#include "estimators/model/observation.h"
#include "estimators/solvers/method.h"

namespace mpcal::estimators {

// A position is testable when every eigenvalue of I - H_ii is >= this: the share of
// its rows that the other positions do not explain. Rounding leaves ~1e-16 where the
// share is zero; at 1e-6 the standardised residual divides the rows' rounding
// (~eps K / sqrt(v) ~ 1e-11) by 1e-3, far below any threshold.
inline constexpr double kMinUnexplainedShare = 1e-6;

struct FitDiagnosticsOptions {
  // alpha of (D3): the probability of flagging any position of a correct fit; in (0, 1).
  double false_alarm_rate = 0.01;
};

struct PositionDiagnostic {
  bool used = false;  // the fit uses the position (SPM: only those at a face)
  // The residual at xi^ in sensor units: norm, `misclosure` = w_i [units^2];
  // MSPM, `residual` = e_i [units]; SPM, `residual` = e_i on the face's axis only.
  double misclosure = 0.0;
  Eigen::Vector3d residual = Eigen::Vector3d::Zero();
  double chi_square = 0.0;  // |r_i|^2, the position's share of Omega (D1)
  // The statistics of (D2), from the last pass of the snooping in which the position
  // took part (a flagged position: the pass that flagged it).
  double leverage = 0.0;  // h_i = tr H_ii
  bool testable = false;
  double statistic = 0.0;     // t_i; 0 when not testable
  double standardized = 0.0;  // s_i when k = 1, signed; 0 when k = 3 or not testable
  double p_value = 1.0;       // P(chi2(k) > t_i); 1 when not testable
  bool outlier = false;
};

struct FitDiagnostics {
  int rows_per_position = 0;                     // k
  int redundancy = 0;                            // r of (D1)
  double weighted_sum_of_squares = 0.0;          // Omega of (D1), all used positions
  std::optional<double> variance_factor;         // sigma0^2 of (D1); empty when r = 0
  double global_p_value = 1.0;                   // P(chi2(r) > Omega); 1 when r = 0
  std::optional<ParamMatrix> scaled_covariance;  // (D4); empty when r = 0
  double false_alarm_rate = 0.0;                 // alpha
  int tested_positions = 0;                      // n_t
  std::optional<double> critical_value;          // c of (D3); empty when n_t = 0
  std::optional<double> critical_standardized;   // z of (D3); only when k = 1, n_t > 0
  std::vector<PositionDiagnostic> positions;     // one per observation, in order
  std::vector<int> outliers;                     // flagged positions, in flag order
};

// Diagnostics of `estimate`, the converged fit of `method` to `observations` with
// reference K. Throws std::invalid_argument naming the field and value for invalid
// options, an estimate that did not converge or whose `estimated` is not the
// method's (all nine; SPM: SF and b), a mounting rotation with a method other than
// MSPM, or observations the method would reject (the
// message of CheckObservations). O(n) time and memory.
FitDiagnostics DiagnoseFit(Method method, std::span<const StaticObservation> observations,
                           double K, const Estimate& estimate,
                           const FitDiagnosticsOptions& options = {});

}  // namespace mpcal::estimators
