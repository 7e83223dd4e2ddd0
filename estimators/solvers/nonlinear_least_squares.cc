// SPDX-License-Identifier: BSD-3-Clause
// Levenberg-Marquardt as a trust-region method with Marquardt's scaling [More1978]
// (the algorithm of MINPACK's lmder, without its column pivoting).
//
// At an iterate x with r = r(x), J = J(x), each step p solves
//
//   min_p |J p + r|  subject to  |D p| <= Delta                             (TR)
//
//   D = diag(d_j),  d_j = max over the iterates so far of |J_j|  (column norm)  (D)
//
// so that the iterates do not depend on the units of x (x_j -> c_j x_j scales d_j
// by 1/c_j and leaves D p unchanged) [More1978]; a column that has been zero at
// every iterate gets d_j = 1. The solution of (TR) is the Gauss-Newton step when
// that is inside the region (|D p| <= 1.1 Delta), else p(lambda) of
//
//   (J^T J + lambda D^2) p = -J^T r  with lambda > 0 and |D p| = Delta +- 10 %   (LM)
//
// found by the safeguarded Newton iteration of [More1978] on
// phi(lambda) = |D p(lambda)| - Delta (at most 10 solves). Near a solution the
// Gauss-Newton step fits, lambda = 0 and the convergence is that of Gauss-Newton
// (quadratic on a zero-residual problem); a method that keeps lambda > 0 converges
// there only linearly.
//
// (LM) is solved without forming J^T J, whose condition is that of J squared: once
// per iterate J = Q R (Householder QR), and for each lambda the 2n x n problem
//
//   min_p | [R; sqrt(lambda) D] p + [Q^T r; 0] |,   [R; sqrt(lambda) D] = Q' S   (QR)
//
// by a second Householder QR (n <= ~12: 2n x n costs nothing next to r); S^T S is
// J^T J + lambda D^2, which the Newton iteration needs.
//
// The ratio rho of the actual to the predicted decrease of |r|^2 sets the next radius
// and decides acceptance (rho >= 1e-4) as in lmder; a trial point whose residual is
// not finite counts as the worst failure (Delta and lambda change by 10). The tests
// of convergence are lmder's (see nonlinear_least_squares.h).
#include "estimators/solvers/nonlinear_least_squares.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "estimators/base/number_text.h"
#include "estimators/internal/normal_equations.h"

namespace mpcal::estimators {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kTiny = std::numeric_limits<double>::min();

[[noreturn]] void RejectOption(const char* field, double value, const char* constraint) {
  throw std::invalid_argument(std::string("NonlinearLeastSquaresOptions.") + field +
                              " = " + NumberText(value) + " must be " + constraint);
}

void RequireTolerance(const char* field, double value) {
  if (!std::isfinite(value) || !(value >= 0.0)) {
    RejectOption(field, value, "finite and >= 0");
  }
}

// r(x) into `residual` (sized m); false if an entry is not finite.
bool EvaluateResidual(const ResidualFunction& function, const Eigen::VectorXd& x,
                      int num_residuals, Eigen::VectorXd& residual) {
  residual.resize(num_residuals);
  function(x, residual);
  if (residual.size() != num_residuals) {
    throw std::invalid_argument(
        "NonlinearLeastSquaresProblem.residual changed the residual size from " +
        std::to_string(num_residuals) + " to " + std::to_string(residual.size()));
  }
  return residual.allFinite();
}

// J(x) into `jacobian` (analytic or central differences); false if not finite.
bool EvaluateJacobian(const NonlinearLeastSquaresProblem& problem,
                      const Eigen::VectorXd& x, Eigen::MatrixXd& jacobian) {
  if (!problem.jacobian) {
    jacobian = CentralDifferenceJacobian(problem.residual, x, problem.num_residuals);
    return jacobian.allFinite();
  }
  jacobian.resize(problem.num_residuals, x.size());
  problem.jacobian(x, jacobian);
  if (jacobian.rows() != problem.num_residuals || jacobian.cols() != x.size()) {
    throw std::invalid_argument(
        "NonlinearLeastSquaresProblem.jacobian changed the Jacobian size from " +
        std::to_string(problem.num_residuals) + " x " + std::to_string(x.size()) +
        " to " + std::to_string(jacobian.rows()) + " x " +
        std::to_string(jacobian.cols()));
  }
  return jacobian.allFinite();
}

// The linearisation at one iterate: R and Q^T r of (QR), the scaling D of (D).
struct Linearization {
  Eigen::MatrixXd R;      // n x n, upper triangular
  Eigen::VectorXd qtr;    // first n entries of Q^T r
  Eigen::VectorXd scale;  // D, every entry > 0
};

Linearization Linearize(const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                        Eigen::VectorXd& max_column_norm) {
  const Eigen::Index n = J.cols();
  max_column_norm = max_column_norm.cwiseMax(J.colwise().norm().transpose());  // (D)
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(J);
  Linearization lin;
  lin.R = qr.matrixQR().topRows(n).triangularView<Eigen::Upper>();
  Eigen::VectorXd qtr = r;
  qtr.applyOnTheLeft(qr.householderQ().adjoint());
  lin.qtr = qtr.head(n);
  lin.scale = (max_column_norm.array() > 0.0).select(max_column_norm, 1.0);
  return lin;
}

struct DampedSolution {
  Eigen::VectorXd p;
  Eigen::MatrixXd S;  // upper triangular, S^T S = J^T J + lambda D^2
};

// p(lambda) of (LM) by (QR), lambda > 0.
DampedSolution SolveDamped(const Linearization& lin, double lambda) {
  const Eigen::Index n = lin.R.cols();
  Eigen::MatrixXd augmented(2 * n, n);
  augmented << lin.R, Eigen::MatrixXd(std::sqrt(lambda) * lin.scale.asDiagonal());
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * n);
  rhs.head(n) = -lin.qtr;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(augmented);
  return {qr.solve(rhs), qr.matrixQR().topRows(n).triangularView<Eigen::Upper>()};
}

// Hebden's Newton correction of lambda for phi = |D p| - Delta [More1978]:
// phi'(lambda) = -|D p| |S^-T w|^2 with w = D (D p) / |D p|, and the step of Newton's
// method on 1 / |D p| (nearly linear in lambda) is (phi / Delta) / |S^-T w|^2.
double NewtonCorrection(const Eigen::MatrixXd& S, const Eigen::VectorXd& scale,
                        const Eigen::VectorXd& p, double scaled_norm, double phi,
                        double delta) {
  const Eigen::VectorXd w = scale.cwiseProduct(scale.cwiseProduct(p)) / scaled_norm;
  const Eigen::VectorXd v = S.triangularView<Eigen::Upper>().transpose().solve(w);
  return (phi / delta) / v.squaredNorm();
}

struct TrustRegionStep {
  Eigen::VectorXd p;
  double lambda = 0.0;       // 0: the Gauss-Newton step
  double scaled_norm = 0.0;  // |D p|
};

// The solution of (TR) for radius delta, starting the search for lambda at
// lambda_guess (the last step's); MINPACK's lmpar. lambda stays within the bounds
// [lower, upper] that bracket the root of phi: upper = |D^-1 J^T r| / Delta, lower =
// the correction from lambda = 0 when J has full rank (lmpar's bounds).
TrustRegionStep SolveTrustRegion(const Linearization& lin, double delta,
                                 double lambda_guess) {
  const Eigen::VectorXd& d = lin.scale;
  TrustRegionStep s;
  s.p = -lin.R.triangularView<Eigen::Upper>().solve(lin.qtr);  // Gauss-Newton
  const bool full_rank = s.p.allFinite();
  double phi = std::numeric_limits<double>::infinity(), lower = 0.0;
  if (full_rank) {
    s.scaled_norm = d.cwiseProduct(s.p).norm();
    phi = s.scaled_norm - delta;
    if (phi <= 0.1 * delta) return s;
    lower = NewtonCorrection(lin.R, d, s.p, s.scaled_norm, phi, delta);
  }
  const double gradient_norm =
      (lin.R.triangularView<Eigen::Upper>().transpose() * lin.qtr)
          .cwiseQuotient(d)
          .norm();
  double upper = gradient_norm / delta;
  if (upper == 0.0) upper = kTiny / std::min(delta, 0.1);
  double lambda = std::min(std::max(lambda_guess, lower), upper);
  if (lambda == 0.0 && full_rank) lambda = gradient_norm / s.scaled_norm;
  for (int k = 1;; ++k) {
    if (lambda == 0.0) lambda = std::max(kTiny, 1e-3 * upper);
    const DampedSolution damped = SolveDamped(lin, lambda);
    s = {damped.p, lambda, d.cwiseProduct(damped.p).norm()};
    const double previous_phi = phi;
    phi = s.scaled_norm - delta;
    if (std::abs(phi) <= 0.1 * delta || s.scaled_norm == 0.0 || k == 10 ||
        (lower == 0.0 && phi <= previous_phi && previous_phi < 0.0)) {
      return s;
    }
    const double correction =
        NewtonCorrection(damped.S, d, s.p, s.scaled_norm, phi, delta);
    if (phi > 0.0) lower = std::max(lower, lambda);
    if (phi < 0.0) upper = std::min(upper, lambda);
    lambda = std::max(lower, lambda + correction);
  }
}

// max_j |J_j^T r| / (|J_j| |r|) over the non-zero columns; 0 when r = 0.
double MaxGradientCosine(const Eigen::MatrixXd& J, const Eigen::VectorXd& r) {
  const double r_norm = r.norm();
  if (r_norm == 0.0) return 0.0;
  double cosine = 0.0;
  for (Eigen::Index j = 0; j < J.cols(); ++j) {
    const double column_norm = J.col(j).norm();
    if (column_norm > 0.0) {
      cosine = std::max(cosine, std::abs(J.col(j).dot(r)) / (column_norm * r_norm));
    }
  }
  return cosine;
}

// The step's outcome, relative to |r|^2 at the linearisation point.
struct Decrease {
  double actual = -1.0;      // 1 - |r(x + p)|^2 / |r|^2 (-1 if r grew tenfold)
  double predicted = 0.0;    // (|J p|^2 + 2 lambda |D p|^2) / |r|^2, from (LM)
  double directional = 0.0;  // -(|J p|^2 + lambda |D p|^2) / |r|^2
  double rho = 0.0;          // actual / predicted
  bool grew_tenfold = true;  // |r(x + p)| >= 10 |r|
};

Decrease Evaluate(const Linearization& lin, const TrustRegionStep& s, double r_norm,
                  double trial_r_norm) {
  Decrease d;
  d.grew_tenfold = 0.1 * trial_r_norm >= r_norm;
  if (!d.grew_tenfold) d.actual = 1.0 - std::pow(trial_r_norm / r_norm, 2);
  const double linear = std::pow((lin.R * s.p).norm() / r_norm, 2);
  const double damping = std::pow(std::sqrt(s.lambda) * s.scaled_norm / r_norm, 2);
  d.predicted = linear + 2.0 * damping;
  d.directional = -(linear + damping);
  d.rho = d.predicted > 0.0 ? d.actual / d.predicted : 0.0;
  return d;
}

// How the steps from one linearisation ended.
enum class StepsEnd { kAccepted, kConverged, kDiverged, kMaxIterations };

// The iteration's state: the current iterate lives in `out` (x, residual, cost).
struct Solver {
  const NonlinearLeastSquaresProblem& problem;
  const NonlinearLeastSquaresOptions& options;
  NonlinearLeastSquaresResult& out;
  double delta = 0.0;   // Delta of (TR)
  double lambda = 0.0;  // of the last step
  bool first_step = true;

  // lmder's radius update: shrink by t in [0.1, 0.5] (from the quadratic through the
  // decrease along p) when rho <= 1/4, double the step when rho >= 3/4 or it was
  // Gauss-Newton's.
  void UpdateRadius(const Decrease& d, double step_norm) {
    if (d.rho <= 0.25) {
      double t =
          d.actual >= 0.0 ? 0.5 : 0.5 * d.directional / (d.directional + 0.5 * d.actual);
      if (d.grew_tenfold || t < 0.1) t = 0.1;
      delta = t * std::min(delta, step_norm / 0.1);
      lambda /= t;
    } else if (lambda == 0.0 || d.rho >= 0.75) {
      delta = step_norm / 0.5;
      lambda *= 0.5;
    }
  }

  // Steps from the linearisation `lin` at out.x until one is accepted or a test ends
  // the fit.
  StepsEnd TrySteps(const Linearization& lin) {
    Eigen::VectorXd trial_x, trial_r;
    const double r_norm = out.residual.norm();
    while (out.iterations < options.max_iterations) {
      ++out.iterations;
      const TrustRegionStep s = SolveTrustRegion(lin, delta, lambda);
      lambda = s.lambda;
      if (first_step) delta = std::min(delta, s.scaled_norm);
      first_step = false;
      trial_x = out.x + s.p;
      const bool finite =
          s.p.allFinite() &&
          EvaluateResidual(problem.residual, trial_x, problem.num_residuals, trial_r);
      const Decrease d = finite ? Evaluate(lin, s, r_norm, trial_r.norm()) : Decrease{};
      UpdateRadius(d, s.scaled_norm);
      const bool accepted = d.rho >= 1e-4;
      if (accepted) {
        out.x.swap(trial_x);
        out.residual.swap(trial_r);
        out.cost = 0.5 * out.residual.squaredNorm();
      }
      const bool small_radius =
          delta <= options.step_tolerance * lin.scale.cwiseProduct(out.x).norm();
      if (!finite && small_radius) return StepsEnd::kDiverged;
      const bool small_decrease = finite &&
                                  std::abs(d.actual) <= options.cost_tolerance &&
                                  d.predicted <= options.cost_tolerance && d.rho <= 2.0;
      if (small_radius || small_decrease) {
        return StepsEnd::kConverged;
      }
      if (accepted) return StepsEnd::kAccepted;
    }
    return StepsEnd::kMaxIterations;
  }

  // Iterates from out.x (r and J there finite) until a test or a failure ends the
  // fit; leaves J(out.x) in out.jacobian unless it returns kDiverged.
  Status Iterate(std::string& message) {
    Eigen::VectorXd max_column_norm = Eigen::VectorXd::Zero(out.x.size());
    while (MaxGradientCosine(out.jacobian, out.residual) > options.gradient_tolerance) {
      const Linearization lin = Linearize(out.jacobian, out.residual, max_column_norm);
      if (first_step) {  // Delta_0 [More1978]
        const double scaled_x = lin.scale.cwiseProduct(out.x).norm();
        delta = options.initial_radius_factor * (scaled_x > 0.0 ? scaled_x : 1.0);
      }
      const Eigen::VectorXd x_before = out.x;
      const StepsEnd end = TrySteps(lin);
      if (end == StepsEnd::kDiverged) {
        message = "the residual is not finite at any step the trust region allows";
        return Status::kDiverged;
      }
      if (out.x != x_before && !EvaluateJacobian(problem, out.x, out.jacobian)) {
        message = "the Jacobian is not finite at an accepted iterate";
        return Status::kDiverged;
      }
      if (end == StepsEnd::kConverged) return Status::kConverged;
      if (end == StepsEnd::kMaxIterations) {
        message = "did not converge within max_iterations = " +
                  std::to_string(options.max_iterations) + " steps (trust radius " +
                  NumberText(delta) + ", cost " + NumberText(out.cost) + ")";
        return Status::kMaxIterations;
      }
    }
    return Status::kConverged;
  }
};

// The rank test and the covariance at out.x from out.jacobian (finite). With the
// columns scaled to unit norm, J C^-1 = Q S (C = diag |J_j|), S_jj^2 is the
// Cholesky pivot of the unit-diagonal C^-1 J^T J C^-1 (normal_equations.h), and
// (J^T J)^-1 = C^-1 S^-1 S^-T C^-1.
void CovarianceAndRank(NonlinearLeastSquaresResult& out, std::string& singular) {
  const Eigen::Index m = out.jacobian.rows(), n = out.jacobian.cols();
  const Eigen::VectorXd column_norm = out.jacobian.colwise().norm().transpose();
  Eigen::Index zero_column;
  if (column_norm.minCoeff(&zero_column) == 0.0) {
    out.min_pivot = 0.0;
    singular = "r does not depend on x[" + std::to_string(zero_column) + "]";
    return;
  }
  const Eigen::VectorXd inverse_norm = column_norm.cwiseInverse();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(out.jacobian *
                                                 inverse_norm.asDiagonal());
  const Eigen::MatrixXd S = qr.matrixQR().topRows(n).triangularView<Eigen::Upper>();
  Eigen::Index weakest;
  out.min_pivot = S.diagonal().cwiseAbs2().minCoeff(&weakest);
  if (!(out.min_pivot >= kMinPivot)) {
    singular = "x[" + std::to_string(weakest) +
               "] is not determined given the parameters before it (scaled pivot " +
               NumberText(out.min_pivot) + " < " + NumberText(kMinPivot) + ")";
    return;
  }
  const Eigen::MatrixXd S_inverse =
      S.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(n, n));
  out.covariance_unscaled = inverse_norm.asDiagonal() *
                            (S_inverse * S_inverse.transpose()) *
                            inverse_norm.asDiagonal();
  out.residual_variance = m > n ? 2.0 * out.cost / static_cast<double>(m - n) : 0.0;
  out.covariance = out.residual_variance * out.covariance_unscaled;
}

NonlinearLeastSquaresResult Failed(NonlinearLeastSquaresResult out, Status status,
                                   const std::string& message) {
  out.status = status;
  out.message = "NonlinearLeastSquares: " + message;
  return out;
}

// kInvalidInput's message for the start, if it is invalid; fills r(x0) and J(x0).
std::optional<std::string> CheckStart(const NonlinearLeastSquaresProblem& problem,
                                      NonlinearLeastSquaresResult& out) {
  const Eigen::Index n = out.x.size();
  if (n == 0) return "there are no parameters (x0 is empty)";
  if (problem.num_residuals < n) {
    return "m = " + std::to_string(problem.num_residuals) +
           " residuals cannot determine " + std::to_string(n) + " parameters";
  }
  if (!out.x.allFinite()) return std::string("x0 is not finite");
  if (!EvaluateResidual(problem.residual, out.x, problem.num_residuals, out.residual)) {
    return std::string("r(x0) is not finite");
  }
  if (!EvaluateJacobian(problem, out.x, out.jacobian)) {
    return std::string("J(x0) is not finite");
  }
  out.cost = 0.5 * out.residual.squaredNorm();
  return std::nullopt;
}

}  // namespace

void ValidateNonlinearLeastSquaresOptions(const NonlinearLeastSquaresOptions& o) {
  if (o.max_iterations < 1) RejectOption("max_iterations", o.max_iterations, ">= 1");
  RequireTolerance("step_tolerance", o.step_tolerance);
  RequireTolerance("cost_tolerance", o.cost_tolerance);
  RequireTolerance("gradient_tolerance", o.gradient_tolerance);
  if (!std::isfinite(o.initial_radius_factor) || !(o.initial_radius_factor > 0.0)) {
    RejectOption("initial_radius_factor", o.initial_radius_factor, "finite and > 0");
  }
}

NonlinearLeastSquaresResult SolveNonlinearLeastSquares(
    const NonlinearLeastSquaresProblem& problem, const Eigen::VectorXd& x0,
    const NonlinearLeastSquaresOptions& options) {
  ValidateNonlinearLeastSquaresOptions(options);
  if (!problem.residual) {
    throw std::invalid_argument("NonlinearLeastSquaresProblem.residual must be set");
  }
  if (problem.num_residuals < 0) {
    throw std::invalid_argument("NonlinearLeastSquaresProblem.num_residuals = " +
                                std::to_string(problem.num_residuals) + " must be >= 0");
  }
  NonlinearLeastSquaresResult out;
  out.x = x0;
  out.covariance_unscaled = Eigen::MatrixXd::Zero(x0.size(), x0.size());
  out.covariance = out.covariance_unscaled;
  if (auto invalid = CheckStart(problem, out)) {
    return Failed(std::move(out), Status::kInvalidInput, *invalid);
  }
  std::string message;
  Solver solver{problem, options, out};
  const Status status = solver.Iterate(message);
  if (status == Status::kDiverged) return Failed(std::move(out), status, message);
  std::string singular;
  CovarianceAndRank(out, singular);
  if (!singular.empty()) {  // the more telling of the two when out of iterations
    if (!message.empty()) singular += "; " + message;
    return Failed(std::move(out), Status::kSingularDesign, singular);
  }
  if (status != Status::kConverged) return Failed(std::move(out), status, message);
  out.status = Status::kConverged;
  return out;
}

Eigen::MatrixXd CentralDifferenceJacobian(const ResidualFunction& residual,
                                          const Eigen::VectorXd& x, int num_residuals) {
  static const double kRelativeStep = std::cbrt(kEps);
  Eigen::MatrixXd jacobian(num_residuals, x.size());
  Eigen::VectorXd shifted = x;
  Eigen::VectorXd up, down;
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double h = kRelativeStep * std::max(1.0, std::abs(x[j]));
    shifted[j] = x[j] + h;
    const double x_up = shifted[j];
    EvaluateResidual(residual, shifted, num_residuals, up);
    shifted[j] = x[j] - h;
    const double x_down = shifted[j];
    EvaluateResidual(residual, shifted, num_residuals, down);
    shifted[j] = x[j];
    jacobian.col(j) = (up - down) / (x_up - x_down);
  }
  return jacobian;
}

}  // namespace mpcal::estimators
