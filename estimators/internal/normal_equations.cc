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

// The inverse of S = L D L^T from its factor: S^-1 = L^-T D^-1 L^-1, with the unit
// lower triangular L^-1 by forward substitution (n^3/6 products each; solving for the
// n unit vectors instead costs n^3).
ParamMatrix InverseFromFactor(const ParamMatrix& l, const ParamVector& inv_pivot) {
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
  ParamMatrix inverse;
  MPCAL_UNROLL
  for (int j = 0; j < kNumParams; ++j) {
    MPCAL_UNROLL
    for (int i = j; i < kNumParams; ++i) {
      double s = 0.0;
      MPCAL_UNROLL
      for (int k = i; k < kNumParams; ++k) s += l_inv(k, i) * inv_pivot[k] * l_inv(k, j);
      inverse(i, j) = s;
      inverse(j, i) = s;
    }
  }
  return inverse;
}

// Whether every entry of the lower triangle of N and of rhs is finite, without a
// branch per entry: x * 0 is 0 for finite x and NaN for an infinity or a NaN.
bool LowerTriangleFinite(const ParamMatrix& N, const ParamVector& rhs) {
  double probe = (rhs * 0.0).sum();
  for (int j = 0; j < kNumParams; ++j) {
    for (int i = j; i < kNumParams; ++i) probe += N(i, j) * 0.0;
  }
  return probe == 0.0;
}

}  // namespace

NormalSolution SolveNormalEquations(const ParamMatrix& N, const ParamVector& rhs) {
  NormalSolution out;
  if (!LowerTriangleFinite(N, rhs) || (N.diagonal().array() <= 0.0).any()) return out;
  out.scale = N.diagonal().cwiseSqrt().cwiseInverse();
  const ParamVector& d = out.scale;
  for (int j = 0; j < kNumParams; ++j) {  // S = D N D, lower triangle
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
  return scale.asDiagonal() * InverseFromFactor(factor, inv_pivot) *
         scale.asDiagonal();  // N^-1 = D S^-1 D
}

}  // namespace mpcal::estimators
