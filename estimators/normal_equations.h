#pragma once
// Solving the 9 x 9 normal equations of the least-squares methods, with a rank test
// that does not depend on the units of the parameters.

#include "estimators/calibration_model.h"

namespace mpcal::estimators {

struct NormalSolution {
  bool singular = true;
  ParamVector solution = ParamVector::Zero();  // N^-1 rhs
  ParamMatrix inverse = ParamMatrix::Zero();   // N^-1 (the covariance), if asked
  double min_pivot = 0.0;                      // smallest scaled Cholesky pivot
};

// Solves N s = rhs for a symmetric positive semi-definite N. The matrix is scaled
// to unit diagonal, S = D N D with D = diag(N_jj)^-1/2, so that parameters of
// different units compare. The Cholesky pivot L_jj^2 of S is 1 - R_j^2, the share
// of parameter j's information not explained by the parameters before it; N is
// singular when a diagonal entry is not positive or a pivot is below kMinPivot
// (1e-12: parameter j is then determined 10^6 times worse than if it were alone;
// exact rank loss leaves pivots of ~1e-16).
inline constexpr double kMinPivot = 1e-12;
// Only the lower triangle of N is read. `inverse` (full) is filled only when
// with_inverse (an iteration needs it at the end only).
NormalSolution SolveNormalEquations(const ParamMatrix& N, const ParamVector& rhs,
                                    bool with_inverse);

// Adds one scalar observation a xi ~ y with weight w to the normal equations:
// the lower triangle of N += w a^T a, rhs += w a^T y (45 products instead of 81).
inline void AccumulateNormal(const ParamRow& a, double y, double w, ParamMatrix& N,
                             ParamVector& rhs) {
  for (int j = 0; j < kNumParams; ++j) {
    const double wa = w * a[j];
    for (int i = j; i < kNumParams; ++i) N(i, j) += wa * a[i];
    rhs[j] += wa * y;
  }
}

}  // namespace mpcal::estimators
