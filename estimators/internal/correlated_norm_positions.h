// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The positions of a Gauss-Helmert fit on the norm condition (5) whose means have a
// full covariance I_3 (x) C (position_covariance.h), for the iteration of
// gauss_helmert.cc in place of NormPositions' diagonal G^-1 = diag(v_i) I_3.
//
// With Q = I_3 (x) C the linearised conditions A Delta + B delta + w = 0 (7) give
// [Paper, Eqs. (9), (10)] in their general form (the Gauss-Helmert model of [Koch1999]):
//   M       = B Q B^T,            M_ij = C_ij B_i B_j^T      (n x n, dense)
//   Delta   = -(A^T M^-1 A)^-1 A^T M^-1 w                                   (9)
//   delta   = -Q B^T M^-1 (w + A Delta),  delta_i = -sum_j C_ij lambda_j B_j^T (10)
//   lambda  = M^-1 (w + A Delta)
// Rows A_i, B_i and w_i (8) as NormPositions makes them, from NormRowAtInput at
// x_i = T^-1 (L_i - b). M is factored by Cholesky, M = R R^T, and the normal
// matrix is X^T X with X = R^-1 A: O(n^3 / 3) per iteration.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <span>

#include "estimators/model/calibration_model.h"
#include "estimators/model/observation.h"
#include "estimators/model/position_covariance.h"

namespace mpcal::estimators {

class CorrelatedNormPositions {
 public:
  // Takes the readings l_i and C (one position per observation: std::
  // invalid_argument otherwise), and sets L_i = l_i. C is referenced, not copied:
  // it must outlive the fit. The matrices keep their size from fit to fit, so that
  // a thread's fits of one design do not allocate.
  void Load(std::span<const StaticObservation> observations,
            const PositionCovariance& covariance);

  // The lower triangle of N = A^T M^-1 A and rhs = A^T M^-1 w (9) at (model, L).
  // Returns false when M is not positive definite (some B_i = 0: an iterate with
  // x_i = 0), which the solver reports as a singular design.
  bool Linearize(const CalibrationModel& model, double K, ParamMatrix& normal,
                 ParamVector& rhs);

  // L = l + delta (10).
  void Adjust(const ParamVector& delta);

  // w^T M^-1 w of the last Linearize (true).
  double WeightedMisclosure() const { return misclosure_.squaredNorm(); }

 private:
  const PositionCovariance* covariance_ = nullptr;
  Eigen::MatrixX3d reading_, adjusted_, B_, step_;  // l, L, B, lambda_j B_j
  Eigen::MatrixXd A_, X_, M_;
  Eigen::VectorXd w_, lambda_, misclosure_;  // misclosure_: R^-1 w
  Eigen::LLT<Eigen::MatrixXd> factor_;
};

}  // namespace mpcal::estimators
