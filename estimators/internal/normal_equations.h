// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Solving the 9 x 9 normal equations of the least-squares methods, with a rank test
// that does not depend on the units of the parameters.

#include <Eigen/Cholesky>
#include <array>
#include <optional>

#include "estimators/model/calibration_model.h"

namespace mpcal::estimators {

struct NormalSolution {
  bool singular = true;
  ParamVector solution = ParamVector::Zero();  // N^-1 rhs
  double min_pivot = 0.0;                      // smallest scaled pivot
  // N^-1 (the covariance) from the factorisation below, n^3/3 products; zero when
  // singular. An iteration needs it at its last step only.
  ParamMatrix Inverse() const;
  // The diagonal of N^-1 (the variances), the same bits as Inverse().diagonal(), in
  // n^3/6 + n^2/2 products; zero when singular.
  ParamVector Variances() const;

  // The factorisation D N D = L diag(1 / inv_pivot) L^T, with L unit lower
  // triangular in the strict lower triangle of `factor` and D = diag(scale).
  ParamMatrix factor;
  ParamVector scale;
  ParamVector inv_pivot;
};

// Solves N s = rhs for a symmetric positive semi-definite N. The matrix is scaled
// to unit diagonal, S = D N D with D = diag(N_jj)^-1/2, so that parameters of
// different units compare. The pivot D_j of S = L D L^T is 1 - R_j^2, the share
// of parameter j's information not explained by the parameters before it; N is
// singular when a diagonal entry is not positive or a pivot is below kMinPivot
// (1e-12: parameter j is then determined 10^6 times worse than if it were alone;
// exact rank loss leaves pivots of ~1e-16). Only the lower triangle of N is read.
inline constexpr double kMinPivot = 1e-12;
NormalSolution SolveNormalEquations(const ParamMatrix& N, const ParamVector& rhs);

// The inverse of a symmetric positive semi-definite N of fixed size n (the
// known-orientation fits with the mounting rotation: 4 x 4 and 12 x 12), by the rank
// test above on S = D N D: empty when a diagonal entry is not positive or a pivot of
// S's LDL^T (Eigen's, with symmetric pivoting) is below kMinPivot. No heap.
template <int n>
std::optional<Eigen::Matrix<double, n, n>> ScaledInverse(
    const Eigen::Matrix<double, n, n>& N) {
  using Vector = Eigen::Matrix<double, n, 1>;
  const Vector diagonal = N.diagonal();
  if (!(diagonal.array() > 0.0).all()) return std::nullopt;
  const Vector d = diagonal.cwiseSqrt().cwiseInverse();
  const Eigen::Matrix<double, n, n> S = d.asDiagonal() * N * d.asDiagonal();
  const Eigen::LDLT<Eigen::Matrix<double, n, n>> ldlt(S);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() >= kMinPivot)) {
    return std::nullopt;
  }
  const Eigen::Matrix<double, n, n> S_inverse =
      ldlt.solve(Eigen::Matrix<double, n, n>::Identity());
  return Eigen::Matrix<double, n, n>(d.asDiagonal() * S_inverse * d.asDiagonal());
}

// Adds one scalar observation a xi ~ y with weight w to the normal equations, for a
// row a whose only nonzero entries are `values` at the distinct parameters `index`
// (in any order): the lower triangle of N += w a^T a, rhs += w a^T y, in
// Count (Count + 1) / 2 products (MSPM's rows have 2, 3 and 4 of the 9 entries).
template <int Count>
void AccumulateSparseRow(const std::array<int, Count>& index,
                         const std::array<double, Count>& values, double y, double w,
                         ParamMatrix& N, ParamVector& rhs) {
  for (int p = 0; p < Count; ++p) {
    const double wa = w * values[p];
    for (int q = 0; q < Count; ++q) {
      const int i = index[q], j = index[p];
      if (i >= j) N(i, j) += wa * values[q];
    }
    rhs[index[p]] += wa * y;
  }
}

}  // namespace mpcal::estimators
