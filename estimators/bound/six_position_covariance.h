// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The covariance of SPM's own estimate (solvers/six_position.h), exact: SPM is a
// linear function of the position means and unbiased for every truth of [Paper,
// Eq. (4)] (at the face s e_a axis a reads s T_aa K + b_a: T is lower triangular), so
// its mean squared error is its covariance. It is not the Cramer-Rao bound of its
// faces (bound/crlb.h): SPM reads each axis at its own two faces only, and the bound
// counts the bias's readings at all six.
//
// Axis a of visit i has the mean m_i[a]; the face +-e_a's mean is the weighted mean
// of its visits, weights w_i = N_i / sum_(j at the face) N_j (SolveSixPosition's
// inverse variances sigma^2 / N_i, one sigma for every visit). With the weight vectors
// p_a, q_a of the faces +e_a and -e_a over all visits (zero elsewhere):
//
//   b_a  = (p_a + q_a)^T m[a] / 2,   SF_a = (p_a - q_a)^T m[a] / (2 K) - 1
//   Var b_a         = (p + q)^T C (p + q) / 4
//   Var SF_a        = (p - q)^T C (p - q) / (4 K^2)
//   Cov(SF_a, b_a)  = (p - q)^T C (p + q) / (4 K)
//
// C the covariance of one axis' visit means: Design::covariance, or diag(sigma^2 / N_i)
// under white noise. The axes' means are independent (I_3 (x) C, crlb.h), so are
// the axes' estimates; th is not estimated (its rows and columns are 0).

#include <optional>

#include "estimators/bound/crlb.h"

namespace mpcal::estimators {

// The covariance above, or nothing when a face has no visit (SolveSixPosition fails:
// kSingularDesign). A face is the directions within kUnitVectorTolerance of +-e_a,
// as SolveSixPosition takes them. With a covariance and no counts (samples empty and
// samples_per_position 0) a face's visits weigh equally. Throws std::invalid_argument
// for a design that breaks crlb.h's preconditions.
std::optional<ParamMatrix> SixPositionCovariance(const Design& design);

}  // namespace mpcal::estimators
