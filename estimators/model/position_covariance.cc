// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/model/position_covariance.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "estimators/base/number_text.h"

namespace mpcal::estimators {
namespace {

[[noreturn]] void Reject(const std::string& why) {
  throw std::invalid_argument("PositionCovariance: " + why);
}

}  // namespace

PositionCovariance::PositionCovariance(Eigen::MatrixXd C) : C_(std::move(C)) {
  if (C_.rows() < 1 || C_.rows() != C_.cols()) {
    Reject("the matrix is " + std::to_string(C_.rows()) + " x " +
           std::to_string(C_.cols()) + ", must be square with at least one position");
  }
  for (Eigen::Index i = 0; i < C_.rows(); ++i) {
    for (Eigen::Index j = 0; j < C_.cols(); ++j) {
      if (!std::isfinite(C_(i, j))) {
        Reject("entry (" + std::to_string(i) + ", " + std::to_string(j) +
               ") = " + NumberText(C_(i, j)) + " must be finite");
      }
      if (C_(i, j) != C_(j, i)) {
        Reject("entries (" + std::to_string(i) + ", " + std::to_string(j) + ") and (" +
               std::to_string(j) + ", " + std::to_string(i) +
               ") differ: the matrix must be symmetric");
      }
    }
  }
  llt_.compute(C_);
  if (llt_.info() != Eigen::Success) Reject("the matrix is not positive definite");
}

PositionCovariance PositionCovariance::Restricted(
    const std::vector<Eigen::Index>& positions) const {
  const auto n = static_cast<Eigen::Index>(positions.size());
  Eigen::MatrixXd sub(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      sub(i, j) = C_(positions[static_cast<std::size_t>(i)],
                     positions[static_cast<std::size_t>(j)]);
    }
  }
  return PositionCovariance(std::move(sub));
}

}  // namespace mpcal::estimators
