// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/internal/normal_equations.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mpcal::estimators {
namespace {

// The loops below run over the fixed 9 x 9 size and are unrolled completely
// (MPCAL_UNROLL): a factorisation is a chain of dependent divisions, and loop control
// on it cost as much as the arithmetic (estimators/bench/estimators_bench.cc).
#define MPCAL_UNROLL _Pragma("GCC unroll 9")

// In-place LDL^T of a symmetric matrix S given by its lower triangle: on return the
// strict lower triangle holds the unit lower triangular L, and inv_pivot[j] = 1 / D_j.
// Returns the smallest pivot D_j (<= 0, or NaN, if S is not positive definite). For
// S with unit diagonal, D_j = 1 - R_j^2 (the squared Cholesky diagonal, without the
// square roots, which would sit on the critical path). Right-looking: column j
// updates the trailing triangle at once, so that the next pivot waits for one
// division, not for a dot product of j terms.
double LdltInPlace(ParamMatrix& a, ParamVector& inv_pivot) {
  double min_pivot = std::numeric_limits<double>::infinity();
  MPCAL_UNROLL
  for (int j = 0; j < kNumParams; ++j) {
    const double pivot = a(j, j);
    min_pivot = std::min(min_pivot, pivot);
    if (!(pivot > 0.0)) return pivot;
    inv_pivot[j] = 1.0 / pivot;
    ParamVector c;  // column j below the pivot, L(i, j) D_j
    MPCAL_UNROLL
    for (int i = j + 1; i < kNumParams; ++i) {
      c[i] = a(i, j);
      a(i, j) = c[i] * inv_pivot[j];
    }
    MPCAL_UNROLL
    for (int k = j + 1; k < kNumParams; ++k) {
      MPCAL_UNROLL
      for (int i = k; i < kNumParams; ++i) a(i, k) -= c[i] * a(k, j);
    }
  }
  return min_pivot;
}

// Solves L D L^T x = b with the factor from LdltInPlace.
ParamVector LdltSolve(const ParamMatrix& l, const ParamVector& inv_pivot, ParamVector b) {
  MPCAL_UNROLL
  for (int i = 0; i < kNumParams; ++i) {
    MPCAL_UNROLL
    for (int k = 0; k < i; ++k) b[i] -= l(i, k) * b[k];
  }
  b = b.cwiseProduct(inv_pivot);
  MPCAL_UNROLL
  for (int i = kNumParams - 1; i >= 0; --i) {
    MPCAL_UNROLL
    for (int k = i + 1; k < kNumParams; ++k) b[i] -= l(k, i) * b[k];
  }
  return b;
}

// L^-1 of a unit lower triangular L (its strict lower triangle in `l`), by forward
// substitution: n^3/6 products.
ParamMatrix UnitLowerInverse(const ParamMatrix& l) {
  ParamMatrix l_inv = ParamMatrix::Identity();  // lower triangle of L^-1
  MPCAL_UNROLL
  for (int j = 0; j < kNumParams; ++j) {
    MPCAL_UNROLL
    for (int i = j + 1; i < kNumParams; ++i) {
      double s = -l(i, j);
      MPCAL_UNROLL
      for (int k = j + 1; k < i; ++k) s -= l(i, k) * l_inv(k, j);
      l_inv(i, j) = s;
    }
  }
  return l_inv;
}

// The inverse of S = L D L^T from L^-1: S^-1 = L^-T D^-1 L^-1 (solving for the n
// unit vectors instead costs n^3).
ParamMatrix InverseFromFactor(const ParamMatrix& l_inv, const ParamVector& inv_pivot) {
  // S^-1(i, j) = sum_{k >= i} (L^-1(k, i) / D_k) L^-1(k, j) for j <= i, k ascending:
  // for one i, the same sum for every j at once, over the rows of L^-1 (the columns
  // of its transpose). Each entry is the same products added in the same order as
  // one entry at a time; the entries j > i it also forms are not kept.
  const ParamMatrix l_inv_rows = l_inv.transpose();
  ParamMatrix inverse;
  MPCAL_UNROLL
  for (int i = 0; i < kNumParams; ++i) {
    ParamVector s = ParamVector::Zero();
    MPCAL_UNROLL
    for (int k = i; k < kNumParams; ++k)
      s += (l_inv(k, i) * inv_pivot[k]) * l_inv_rows.col(k);
    inverse.col(i) = s;  // the upper triangle, (j, i) for j <= i
  }
  inverse.triangularView<Eigen::StrictlyLower>() = inverse.transpose();
  return inverse;
}

// The diagonal of S^-1 from L^-1: InverseFromFactor's sums for j = i alone, the same
// products added in the same order, so the same bits as its diagonal.
ParamVector DiagonalFromFactor(const ParamMatrix& l_inv, const ParamVector& inv_pivot) {
  ParamVector diagonal;
  MPCAL_UNROLL
  for (int i = 0; i < kNumParams; ++i) {
    double s = 0.0;
    MPCAL_UNROLL
    for (int k = i; k < kNumParams; ++k) s += (l_inv(k, i) * inv_pivot[k]) * l_inv(k, i);
    diagonal[i] = s;
  }
  return diagonal;
}

// Whether every entry of the lower triangle of N and of rhs is finite, without a
// branch per entry: |x| <= DBL_MAX is false for an infinity and a NaN. The tests are
// independent (no chain of additions, no vector stored and reloaded), so they
// overlap with the scaling that follows.
bool LowerTriangleFinite(const ParamMatrix& N, const ParamVector& rhs) {
  constexpr double kMax = std::numeric_limits<double>::max();
  bool finite = true;
  MPCAL_UNROLL
  for (int j = 0; j < kNumParams; ++j) {
    finite &= std::abs(rhs[j]) <= kMax;
    MPCAL_UNROLL
    for (int i = j; i < kNumParams; ++i) finite &= std::abs(N(i, j)) <= kMax;
  }
  return finite;
}

}  // namespace

NormalSolution SolveNormalEquations(const ParamMatrix& N, const ParamVector& rhs) {
  NormalSolution out;
  if (!LowerTriangleFinite(N, rhs) || (N.diagonal().array() <= 0.0).any()) return out;
  // The diagonal copied first: contiguous, its roots and reciprocals are vector
  // operations (on the strided diagonal itself they were nine scalar pairs).
  const ParamVector diagonal = N.diagonal();
  out.scale = diagonal.cwiseSqrt().cwiseInverse();
  const ParamVector& d = out.scale;
  MPCAL_UNROLL
  for (int j = 0; j < kNumParams; ++j) {  // S = D N D, lower triangle
    MPCAL_UNROLL
    for (int i = j; i < kNumParams; ++i) out.factor(i, j) = N(i, j) * (d[i] * d[j]);
  }
  out.min_pivot = LdltInPlace(out.factor, out.inv_pivot);
  if (!(out.min_pivot >= kMinPivot)) return out;
  out.solution =
      d.cwiseProduct(LdltSolve(out.factor, out.inv_pivot, d.cwiseProduct(rhs)));
  out.singular = false;
  return out;
}

ParamMatrix NormalSolution::Inverse() const {
  if (singular) return ParamMatrix::Zero();
  return scale.asDiagonal() * InverseFromFactor(UnitLowerInverse(factor), inv_pivot) *
         scale.asDiagonal();  // N^-1 = D S^-1 D
}

ParamVector NormalSolution::Variances() const {
  if (singular) return ParamVector::Zero();
  // (D S^-1 D)(i, i) = (d_i S^-1(i, i)) d_i, Inverse()'s products in its order.
  return scale.cwiseProduct(DiagonalFromFactor(UnitLowerInverse(factor), inv_pivot))
      .cwiseProduct(scale);
}

}  // namespace mpcal::estimators
