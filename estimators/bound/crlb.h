// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Fisher information and the Cramer-Rao lower bound of xi for a calibration design.
//
// Observation model of one position i (white noise, N_i samples averaged):
//   l_i = T(xi) K u_i + b + e_i,   e_i ~ N(0, s_i^2 I),  s_i^2 = sigma^2 / N_i
// Known orientation (SPM, MSPM): u_i known, information J = sum H_i^T H_i / s_i^2
// with H_i = dl_i/dxi = ForwardJacobian(K u_i) [Kay1993, Sec. 3.9].
// Norm methods (MPM, MMPM): u_i unknown, two nuisance parameters per position in the
// tangent plane at u_i, u_i(a, c) = normalize(u_i + a e1 + c e2) (azimuth/elevation
// would be singular at +-z). Eliminating them (Schur complement [Kay1993, Sec. 3.7])
// leaves, position by position, the information of the norm condition [Paper, Eq. (5)]
//   J = sum_i H_i^T n_i n_i^T H_i / (s_i^2 |n_i|^2),   n_i = T^-T u_i.
// Everything is evaluated at the true parameters.
//
// Correlated noise (Design::covariance: drift makes the positions' errors
// correlated, Cov(e_i[a], e_j[b]) = delta_ab C_ij, position_covariance.h): the
// stacked means l = h(xi, u) + e, e ~ N(0, I_3 (x) C) give [Kay1993, Sec. 3.9]
//   known orientation   J = sum_a H_a^T C^-1 H_a,  H_a (n x 9): row i = row a of H_i
//   norm methods        J = A^T M^-1 A,  M = B (I_3 (x) C) B^T,  M_ij = C_ij B_i B_j^T
// with A_i = -B_i H_i and B_i = 2 K n_i^T, the rows of the Gauss-Helmert
// normal matrix at the truth (A_i, B_i 1 x 9 and 1 x 3). The second is the Schur
// complement of the nuisance directions: B_i G_i = 0 (the norm condition does not
// change along the sphere) and [B^T G] spans R^3n, so W - W G (G^T W G)^-1 G^T W =
// B^T (B W^-1 B^T)^-1 B for W = (I_3 (x) C)^-1 (the oblique projection onto the
// conditions); FisherExplicitNorm computes the left side, the tests compare.
// With C = diag(s_i^2) both reduce to the sums above.
//
// Preconditions (every function here; std::invalid_argument naming the field and
// value otherwise): at least one direction, each a unit vector (IsUnitVector of
// unit_vector.h); K, sigma finite and > 0; samples empty and samples_per_position
// >= 1, or samples one count >= 1 per direction (or, instead of sigma and the
// counts, a covariance of one position per direction). The truth is a CalibrationModel,
// valid by construction (calibration_model.h).

#include <Eigen/Core>
#include <bitset>
#include <optional>
#include <vector>

#include "estimators/model/calibration_model.h"
#include "estimators/model/position_covariance.h"
#include "estimators/solvers/method.h"

namespace mpcal::estimators {

struct Design {
  std::vector<Eigen::Vector3d> directions;  // unit directions of the reference
  double K = 0.0;                           // reference magnitude [sensor units]
  double sigma = 0.0;                       // per-sample noise std [sensor units]
  int samples_per_position = 0;             // N_i of every position; see samples
  // N_i of each position, aligned with directions; empty: samples_per_position for
  // every one (which is not read when samples is given).
  std::vector<int> samples = {};
  // The covariance C of one axis' position means, aligned with directions, when
  // the noise correlates the positions (drift); sigma and the counts are then not
  // read. Empty: white noise, C = diag(sigma^2 / N_i).
  std::optional<PositionCovariance> covariance = std::nullopt;
};

// Information of xi with known directions (MSPM; SPM uses it on its six faces).
// O(n) time, O(1) memory; with a covariance O(n^2) for its factor's solves.
ParamMatrix FisherKnownOrientation(const CalibrationModel& truth, const Design& design);
// Information of xi from the explicit model with 2 nuisance parameters per position
// (tangent-plane directions), the nuisances eliminated numerically on the dense
// (9 + 2n) matrix. O(n^3) time, O(n^2) memory: not used by the library; it is the
// independent route the tests check FisherGaussHelmertNorm against.
ParamMatrix FisherExplicitNorm(const CalibrationModel& truth, const Design& design);
// The Gauss-Helmert normal matrix A^T (B G^-1 B^T)^-1 A at the truth [Paper, Eq. (9)]
// with G_i^-1 = s_i^2 I, in closed form: at the truth x_i = K u_i, so
// A_i = -2 K n_i^T H_i and B_i = 2 K n_i^T with n_i = T^-T u_i, and the matrix is
// sum_i H_i^T n_i n_i^T H_i / (s_i^2 |n_i|^2), the information of the norm methods
// (equal to FisherExplicitNorm). Built by the solver's own position passes
// (NormPositions::Information) from x_i = K u_i itself, with no round trip through a
// reading, so a parameter the design cannot see keeps an exactly zero column (u_z = 0
// gives B_z = 0: T^-1 is lower triangular). O(n) time, O(1) memory; with a
// covariance A^T M^-1 A above from the same rows, O(n^3) time, O(n^2) memory.
ParamMatrix FisherGaussHelmertNorm(const CalibrationModel& truth, const Design& design);

struct Crlb {
  // Information at the truth of the data the method uses (SPM: its six faces), with
  // the rows/columns of the parameters it does not estimate set to 0.
  ParamMatrix fisher = ParamMatrix::Zero();
  // The bound on the estimable parameters, (J^+)_jk; rows/columns of the others 0.
  ParamMatrix covariance = ParamMatrix::Zero();
  ParamVector std = ParamVector::Zero();  // sqrt(diag(covariance))
  std::bitset<kNumParams> estimated;      // parameters the method estimates
  // Estimated and estimable at the truth: e_j in the range of J (below).
  std::bitset<kNumParams> observable;
  int rank = 0;  // rank of the information of the estimated parameters at the truth
};

// The bound of `method` for `design` at `truth`:
//   kSixPosition         SF, b from every position of the design at one of the six
//                        +-axis directions (within kUnitVectorTolerance), th not
//                        estimated (known, = 0, as SolveSixPosition takes them);
//                        without all six faces nothing is observable (rank 0; not an
//                        error);
//   kKnownOrientationLsq all 9, FisherKnownOrientation;
//   kNorm                all 9, FisherGaussHelmertNorm.
// Estimability is decided at the truth, on the information J of the estimated
// parameters there: parameter j is estimable (observable) when e_j lies in the range
// of J, and then its bound is e_j^T J^+ e_j [Stoica2001] (the same for every
// generalised inverse of J); no estimated parameter is held fixed to bound the
// others. The tolerance of "in the range" is that of rounding (crlb.cc). O(n) time,
// O(1) memory besides the design. Never NaN.
Crlb ComputeCrlb(Method method, const CalibrationModel& truth, const Design& design);

}  // namespace mpcal::estimators
