// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The covariance of the positions' mean readings when the noise correlates them
// (drift: bias instability, random walk, turn-on bias), for the full-weight
// Gauss-Helmert fit (gauss_helmert.h) and the bound (crlb.h).
//
// Each axis has its own realisation of the noise with the same law, so the means
// l_i of n positions have
//   Cov(l_i[a], l_j[b]) = delta_ab C_ij,     C (n x n) symmetric positive definite,
// i.e. I_3 (x) C for the stacked means, axis by axis. The paper's diagonal G is the
// special case C = diag(sigma^2 / N_i). sim::PositionMeanCovariance gives C for the
// generator's noise model.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

namespace mpcal::estimators {

class PositionCovariance {
 public:
  // Throws std::invalid_argument unless C is square, at least 1 x 1, finite,
  // exactly symmetric and positive definite (its Cholesky factor exists).
  explicit PositionCovariance(Eigen::MatrixXd C);

  Eigen::Index positions() const { return C_.rows(); }
  const Eigen::MatrixXd& matrix() const { return C_; }
  // C = L L^T.
  const Eigen::LLT<Eigen::MatrixXd>& factor() const { return llt_; }
  // The covariance of a subset of the positions (indices into 0 .. n-1, distinct).
  PositionCovariance Restricted(const std::vector<Eigen::Index>& positions) const;

 private:
  Eigen::MatrixXd C_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace mpcal::estimators
