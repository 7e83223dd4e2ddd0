// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Dense nonlinear least squares for the small fits outside the Gauss-Helmert
// calibration (n up to about a dozen unknowns, m up to a few thousand residuals):
//
//   minimise  cost(x) = 0.5 |r(x)|^2,   r: R^n -> R^m,  m >= n
//
// by Levenberg-Marquardt as a trust-region method with Marquardt's diagonal scaling
// [More1978] (MINPACK's lmder); nonlinear_least_squares.cc gives the iteration. A
// failed fit is a result with a Status and a message, never an exception or a NaN
// in x.

#include <Eigen/Core>
#include <functional>
#include <string>

#include "estimators/model/estimate.h"

namespace mpcal::estimators {

// r(x): fills `residual`, which arrives sized m; it must keep that size.
using ResidualFunction =
    std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd& residual)>;
// J(x) = dr/dx: fills `jacobian`, which arrives sized m x n; it must keep that size.
using JacobianFunction =
    std::function<void(const Eigen::VectorXd& x, Eigen::MatrixXd& jacobian)>;

// A point where r or J cannot be evaluated (outside the model's domain) is reported
// by a non-finite entry; the solver then shrinks the trust region (see Status).
// Exceptions thrown by the functions propagate unchanged.
struct NonlinearLeastSquaresProblem {
  int num_residuals = 0;      // m (>= 0)
  ResidualFunction residual;  // required
  JacobianFunction jacobian;  // optional; empty: CentralDifferenceJacobian
};

// The tests of convergence are lmder's [More1978], on D = diag(d_j), d_j the largest
// norm of column j of J over the iterates (so that they do not depend on the units
// of x). The three tolerances must be finite and >= 0 (0 turns a test off).
struct NonlinearLeastSquaresOptions {
  int max_iterations = 100;  // >= 1: steps tried, each one evaluation of r
  // Converged when the trust radius, the bound on |D p| for the step p, has fallen
  // to step_tolerance |D x|: the relative error of x is about that.
  double step_tolerance = 1e-10;
  // Converged when the actual and the predicted decrease of the cost are both
  // <= cost_tolerance * cost (and agree within a factor 2).
  double cost_tolerance = 1e-12;
  // Converged when r is orthogonal to every column of J to this cosine:
  // max_j |J_j^T r| / (|J_j| |r|) <= gradient_tolerance.
  double gradient_tolerance = 1e-10;
  // The first trust radius is initial_radius_factor |D x0| (initial_radius_factor
  // when D x0 = 0); finite, > 0. lmder's recommended 100 lets the first step be the
  // Gauss-Newton step unless that has |D p| > 100 |D x0|.
  double initial_radius_factor = 100.0;
};

// Throws std::invalid_argument "NonlinearLeastSquaresOptions.<field> = <value> must
// be ..." unless every field satisfies its constraint above.
void ValidateNonlinearLeastSquaresOptions(const NonlinearLeastSquaresOptions& options);

struct NonlinearLeastSquaresResult {
  // The solution; for a failed fit the last accepted iterate (x0 if none).
  Eigen::VectorXd x;
  double cost = 0.0;         // 0.5 |r(x)|^2
  Eigen::VectorXd residual;  // r(x), m
  Eigen::MatrixXd jacobian;  // J(x), m x n (central differences if none is given)
  // (J^T J)^-1 at x: the covariance of x when the residuals are whitened (unit
  // variance). Zero when J(x) is not finite or the rank test fails.
  Eigen::MatrixXd covariance_unscaled;
  // s^2 (J^T J)^-1 with s^2 = 2 cost / (m - n): the covariance when the residuals
  // share one unknown variance. Zero (and s^2 = 0) when m == n.
  Eigen::MatrixXd covariance;
  double residual_variance = 0.0;  // s^2
  // Rank test: the smallest pivot of J^T J scaled to unit diagonal (1 - R_j^2 of
  // parameter j against those before it), compared with kMinPivot
  // (estimators/internal/normal_equations.h); independent of the units of x.
  double min_pivot = 0.0;
  int iterations = 0;  // steps tried
  // kConverged       one of the three tests above passed and J(x) has full rank;
  // kMaxIterations   max_iterations steps without passing a test;
  // kSingularDesign  converged or out of iterations, but the rank test fails at x:
  //                  a combination of the parameters is not determined;
  // kDiverged        r is not finite at any step down to the step_tolerance radius,
  //                  or J is not finite at an accepted x;
  // kInvalidInput    n == 0, m < n, x0 not finite, or r(x0) or J(x0) not finite
  //                  (then only x = x0, the status and the message are set).
  Status status = Status::kInvalidInput;
  std::string message;  // empty when converged

  bool ok() const { return status == Status::kConverged; }
};

// Levenberg-Marquardt from x0; see nonlinear_least_squares.cc. Throws
// std::invalid_argument for invalid options, a problem without a residual function,
// m < 0, or a function that changes the size of its output.
NonlinearLeastSquaresResult SolveNonlinearLeastSquares(
    const NonlinearLeastSquaresProblem& problem, const Eigen::VectorXd& x0,
    const NonlinearLeastSquaresOptions& options = {});

// J(x) by central differences [Nocedal2006, Sec. 8.1]:
//
//   J_j = (r(x + h_j e_j) - r(x - h_j e_j)) / (2 h_j),
//   h_j = cbrt(eps) max(1, |x_j|)                            (eps = 2^-52)
//
// (2 h_j is taken as the difference of the two rounded abscissae, so the step is
// exact). The error of column j is at most
//
//   h_j^2 / 6 max|d^3 r / dx_j^3|  +  eps_r max|r| / h_j
//
// (truncation plus the rounding eps_r of r's evaluation, eps_r ~ a few eps), both
// terms of order eps^(2/3) = 3.7e-11 times the function's scale when x_j is of order
// 1 or its natural scale is at least 1 (logarithms, dimensionless factors, radians).
// A parameter whose natural scale is much below 1 should be rescaled by the caller.
// 2n evaluations of r.
Eigen::MatrixXd CentralDifferenceJacobian(const ResidualFunction& residual,
                                          const Eigen::VectorXd& x, int num_residuals);

}  // namespace mpcal::estimators
