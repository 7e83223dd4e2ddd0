// SPDX-License-Identifier: BSD-3-Clause
// MSPM, the modified six-position method: known directions, linear least squares.
//
// With the known input x_i = K d_i, Eq. (4) is linear in xi:
//   l_i - x_i = (T - I) x_i + b = H(x_i) xi,   H = ForwardJacobian(x_i)  (3 x 9)
// Weighted normal equations over positions i with weights 1/v_i, v_i = sigma^2/N_i:
//   (sum H_i^T H_i / v_i) xi = sum H_i^T (l_i - x_i) / v_i
#include "estimators/solvers/known_orientation_lsq.h"

#include "estimators/internal/normal_equations.h"
#include "estimators/internal/observation_checks.h"

namespace mpcal::estimators {

Estimate SolveKnownOrientationLsq(std::span<const StaticObservation> observations,
                                  double K) {
  if (auto bad = CheckObservations(observations, K,
                                   {.min_positions = 1, .need_directions = true})) {
    return *bad;
  }
  // H(x) is block sparse (ForwardJacobian): row x reads (SF_x, b_x), row y
  // (SF_y, b_y, th_yz), row z (SF_z, b_z, th_zy, th_zx); each row adds only its own
  // block, 19 products per position instead of 3 x 45.
  ParamMatrix normal = ParamMatrix::Zero();
  ParamVector rhs = ParamVector::Zero();
  for (const StaticObservation& o : observations) {
    const Eigen::Vector3d x = K * *o.direction;
    const Eigen::Vector3d y = o.mean - x;
    const double w = 1.0 / o.MeanVariance();
    AccumulateSparseRow<2>({kSfX, kBiasX}, {x[0], 1.0}, y[0], w, normal, rhs);
    AccumulateSparseRow<3>({kSfY, kBiasY, kThetaYz}, {x[1], 1.0, -x[0]}, y[1], w, normal,
                           rhs);
    AccumulateSparseRow<4>({kSfZ, kBiasZ, kThetaZy, kThetaZx}, {x[2], 1.0, x[0], -x[1]},
                           y[2], w, normal, rhs);
  }
  const NormalSolution s = SolveNormalEquations(normal, rhs);
  if (s.singular) {
    return FailedEstimate(Status::kSingularDesign,
                          "MSPM: the known directions do not determine all nine "
                          "parameters (e.g. all in one plane, or too few)");
  }
  Estimate e;
  e.xi = s.solution;
  e.covariance = s.Inverse();
  e.estimated.set();
  e.status = Status::kConverged;
  return e;
}

}  // namespace mpcal::estimators
