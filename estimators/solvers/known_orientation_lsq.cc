// SPDX-License-Identifier: BSD-3-Clause
// MSPM, the modified six-position method: known directions, linear least squares.
//
// With the known input x_i = K d_i, Eq. (4) is linear in xi:
//   l_i - x_i = (T - I) x_i + b = H(x_i) xi,   H = ForwardJacobian(x_i)  (3 x 9)
// Weighted normal equations over positions i with weights 1/v_i, v_i = sigma^2/N_i:
//   (sum H_i^T H_i / v_i) xi = sum H_i^T (l_i - x_i) / v_i
#include "estimators/solvers/known_orientation_lsq.h"

#include <optional>

#include "estimators/internal/normal_equations.h"
#include "estimators/internal/observation_checks.h"
#include "estimators/model/mounting_rotation.h"

namespace mpcal::estimators {
namespace {

using Regressors = Eigen::Matrix<double, 4, 1>;  // [x_f; 1]

// The general matrix's least squares: N = sum w z z^T, C = sum w z l^T with
// z = [K d; 1], so that [A^T; b^T] = N^-1 C. Empty when N is singular.
struct GeneralFit {
  Eigen::Matrix3d A;
  Eigen::Vector3d b;
};
std::optional<GeneralFit> FitGeneralMatrix(std::span<const StaticObservation> obs,
                                           double K) {
  Eigen::Matrix4d N = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 4, 3> C = Eigen::Matrix<double, 4, 3>::Zero();
  for (const StaticObservation& o : obs) {
    Regressors z;
    z << K * *o.direction, 1.0;
    const double w = 1.0 / o.MeanVariance();
    N.noalias() += w * z * z.transpose();
    C.noalias() += w * z * o.mean.transpose();  // (M1), l_r = A_r x_f + b_r
  }
  const std::optional<Eigen::Matrix4d> N_inverse = ScaledInverse<4>(N);
  if (!N_inverse) return std::nullopt;
  const Eigen::Matrix<double, 4, 3> X = *N_inverse * C;
  return GeneralFit{.A = X.topRows<3>().transpose(), .b = X.row(3).transpose()};
}

// The information of (xi, phi) at the solution, sum J_i^T J_i / v_i.
MountedMatrix MountedInformation(const MountedParameters& p,
                                 std::span<const StaticObservation> obs, double K) {
  MountedMatrix info = MountedMatrix::Zero();
  for (const StaticObservation& o : obs) {
    const MountedJacobian J =
        MountedForwardJacobian(p.model, p.phi_rad, K * *o.direction);
    info.noalias() += J.transpose() * J / o.MeanVariance();
  }
  return info;
}

}  // namespace

Estimate SolveKnownOrientationLsq(std::span<const StaticObservation> observations,
                                  double K, CovarianceOutput covariance) {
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
  if (covariance == CovarianceOutput::kFull) {
    e.covariance = s.Inverse();
  } else {
    e.covariance.diagonal() = s.Variances();  // the rest stays 0
  }
  e.estimated.set();
  e.status = Status::kConverged;
  return e;
}

Estimate SolveMountedKnownOrientationLsq(std::span<const StaticObservation> observations,
                                         double K) {
  if (auto bad = CheckObservations(observations, K,
                                   {.min_positions = 1, .need_directions = true})) {
    return *bad;
  }
  const std::optional<GeneralFit> fit = FitGeneralMatrix(observations, K);
  if (!fit) {
    return FailedEstimate(Status::kSingularDesign,
                          "MSPM with the mounting rotation: the known directions do not "
                          "determine the 3 x 3 matrix and the bias (all in one plane, or "
                          "fewer than four positions)");
  }
  const std::optional<MountedParameters> p = SplitMountedMatrix(fit->A, fit->b);
  if (!p) {
    return FailedEstimate(Status::kInvalidInput,
                          "MSPM with the mounting rotation: the readings make an axis "
                          "read against its direction (the fitted matrix has det <= 0)");
  }
  const std::optional<MountedMatrix> covariance =
      ScaledInverse<kNumMountedParams>(MountedInformation(*p, observations, K));
  if (!covariance) {
    return FailedEstimate(Status::kSingularDesign,
                          "MSPM with the mounting rotation: the known directions do not "
                          "determine the twelve parameters");
  }
  Estimate e;
  e.xi = p->model.xi();
  e.covariance = covariance->topLeftCorner<kNumParams, kNumParams>();
  e.mounting = MountingEstimate{.phi_rad = p->phi_rad,
                                .covariance = covariance->bottomRightCorner<3, 3>()};
  e.estimated.set();
  e.status = Status::kConverged;
  return e;
}

}  // namespace mpcal::estimators
