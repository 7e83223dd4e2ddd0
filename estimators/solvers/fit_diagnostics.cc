// SPDX-License-Identifier: BSD-3-Clause
// Diagnostics of a converged fit; the equations (D1)-(D4) are in fit_diagnostics.h.
#include "estimators/solvers/fit_diagnostics.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <bitset>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "estimators/base/number_text.h"
#include "estimators/internal/observation_checks.h"
#include "estimators/internal/param_subset.h"
#include "estimators/model/mounting_rotation.h"
#include "estimators/model/unit_vector.h"

namespace mpcal::estimators {
namespace {

// Matrices of at most 3 rows (k) and 12 columns (p: the nine, and MSPM's mounting
// rotation): fixed storage, no heap.
constexpr int kMaxColumns = kNumMountedParams;
using RowVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
using RowJacobian =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, kMaxColumns>;
using FullJacobian =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, kMaxColumns>;
using SmallSquare = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
using Normal =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxColumns, kMaxColumns>;
using Step = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxColumns, 1>;

// Double precision throughout (Boost.Math otherwise evaluates in long double).
using DoublePolicy =
    boost::math::policies::policy<boost::math::policies::promote_double<false>>;
using ChiSquared = boost::math::chi_squared_distribution<double, DoublePolicy>;
using Normal01 = boost::math::normal_distribution<double, DoublePolicy>;

// The whitened rows of one position: r_i (k) and J_i (k x p); k = 0 when unused.
struct Rows {
  RowVector r;
  RowJacobian J;
};

// J_i restricted to the estimated parameters.
RowJacobian Columns(const FullJacobian& full, const std::vector<int>& estimated) {
  RowJacobian j(full.rows(), static_cast<Eigen::Index>(estimated.size()));
  for (std::size_t c = 0; c < estimated.size(); ++c) {
    j.col(static_cast<Eigen::Index>(c)) = full.col(estimated[c]);
  }
  return j;
}

// Norm rows (k = 1) at (l_i, xi^): r = w / sqrt(M), J = A / sqrt(M).
Rows NormRows(const NormConditionLinearizer& linearize, const StaticObservation& o,
              const std::vector<int>& estimated, PositionDiagnostic& d) {
  const NormCondition c = linearize(o.mean);
  const double sqrt_m = std::sqrt(o.MeanVariance() * c.B.squaredNorm());  // M_i
  d.misclosure = c.F;                                                     // w_i (5)
  return {RowVector::Constant(1, c.F / sqrt_m), Columns(c.A / sqrt_m, estimated)};
}

// MSPM rows (k = 3): e = l - (T K d + b), J = -H(K d) / sqrt(v); with the mounting
// rotation phi, e = l - (T R^T K d + b), J = -MountedForwardJacobian / sqrt(v) (M1):
// the rows of the linear model in (A, b) at its solution, reparameterised.
Rows KnownOrientationRows(const CalibrationModel& model,
                          const std::optional<MountingEstimate>& mounting, double K,
                          const StaticObservation& o, const std::vector<int>& estimated,
                          PositionDiagnostic& d) {
  const Eigen::Vector3d x = K * *o.direction;
  const double sqrt_v = std::sqrt(o.MeanVariance());
  if (mounting) {
    d.residual = o.mean - MountedForward(model, mounting->phi_rad, x);  // (M1)
    return {d.residual / sqrt_v,
            Columns(-MountedForwardJacobian(model, mounting->phi_rad, x) / sqrt_v,
                    estimated)};
  }
  d.residual = o.mean - model.Forward(x);  // (4)
  return {d.residual / sqrt_v, Columns(-model.ForwardJacobian(x) / sqrt_v, estimated)};
}

// SPM rows: k = 1 at a face s e_j, e = l_j - (b_j + s K (1 + SF_j)); k = 0 elsewhere.
Rows SixPositionRows(const CalibrationModel& model, double K, const StaticObservation& o,
                     const std::vector<int>& estimated, PositionDiagnostic& d) {
  for (int axis = 0; axis < 3; ++axis) {
    for (double s : {1.0, -1.0}) {
      if ((*o.direction - s * Eigen::Vector3d::Unit(axis)).norm() >
          kUnitVectorTolerance) {
        continue;
      }
      const double sqrt_v = std::sqrt(o.MeanVariance());
      const double predicted = model.bias()[axis] + s * K * model.T()(axis, axis);
      d.residual[axis] = o.mean[axis] - predicted;
      FullJacobian full = FullJacobian::Zero(1, kNumParams);
      full(0, kSfX + axis) = -s * K / sqrt_v;
      full(0, kBiasX + axis) = -1.0 / sqrt_v;
      return {RowVector::Constant(1, d.residual[axis] / sqrt_v),
              Columns(full, estimated)};
    }
  }
  return {RowVector(0), RowJacobian(0, static_cast<Eigen::Index>(estimated.size()))};
}

std::vector<Rows> WhitenedRows(Method method, std::span<const StaticObservation> obs,
                               double K, const Estimate& estimate,
                               const std::vector<int>& estimated,
                               std::vector<PositionDiagnostic>& positions) {
  const CalibrationModel model(estimate.xi);
  const NormConditionLinearizer linearize(model, K);
  std::vector<Rows> rows;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    PositionDiagnostic& d = positions[i];
    switch (method) {
      case Method::kNorm:
        rows.push_back(NormRows(linearize, obs[i], estimated, d));
        break;
      case Method::kKnownOrientationLsq:
        rows.push_back(
            KnownOrientationRows(model, estimate.mounting, K, obs[i], estimated, d));
        break;
      case Method::kSixPosition:
        rows.push_back(SixPositionRows(model, K, obs[i], estimated, d));
        break;
    }
    d.used = rows.back().r.size() > 0;
    d.chi_square = rows.back().r.squaredNorm();
  }
  return rows;
}

// The smallest eigenvalue of I - H_ii (k <= 3).
double SmallestEigenvalue(const SmallSquare& m) {
  if (m.rows() == 1) return m(0, 0);
  return Eigen::SelfAdjointEigenSolver<SmallSquare>(m, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .minCoeff();
}

// The statistics (D2) of one position, with its rows moved by the re-solved Delta.
void TestPosition(const Rows& rows, const Normal& inverse, const Step& delta,
                  PositionDiagnostic& d) {
  const RowVector r = rows.r + rows.J * delta;
  const SmallSquare hat = rows.J * inverse * rows.J.transpose();  // H_ii
  const auto k = r.size();
  const SmallSquare unexplained = SmallSquare::Identity(k, k) - hat;
  d.leverage = hat.trace();
  d.testable = SmallestEigenvalue(unexplained) >= kMinUnexplainedShare;
  if (!d.testable) {
    d.statistic = d.standardized = 0.0;
    d.p_value = 1.0;
    return;
  }
  d.statistic = r.dot(unexplained.ldlt().solve(r));                     // t_i (D2)
  d.standardized = k == 1 ? r[0] / std::sqrt(unexplained(0, 0)) : 0.0;  // s_i (D2)
  d.p_value = boost::math::cdf(
      boost::math::complement(ChiSquared(static_cast<double>(k)), d.statistic));
}

// One pass of (D2) over the active positions: Delta re-solved on them (exact for the
// linear problem; ~0 on the first pass, at the solution), then each one's
// statistics. False when N is not positive definite.
bool TestActive(const std::vector<Rows>& rows, const std::vector<bool>& active,
                std::vector<PositionDiagnostic>& positions) {
  const Eigen::Index p = rows.front().J.cols();
  Normal normal = Normal::Zero(p, p);
  Step gradient = Step::Zero(p);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!active[i]) continue;
    normal.noalias() += rows[i].J.transpose() * rows[i].J;  // N
    gradient.noalias() += rows[i].J.transpose() * rows[i].r;
  }
  const Eigen::LLT<Normal> llt(normal);
  if (llt.info() != Eigen::Success) return false;
  const Normal inverse = llt.solve(Normal::Identity(p, p));
  const Step delta = -inverse * gradient;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (active[i]) TestPosition(rows[i], inverse, delta, positions[i]);
  }
  return true;
}

// The active testable position with the largest statistic, or -1.
int LargestStatistic(const std::vector<bool>& active,
                     const std::vector<PositionDiagnostic>& positions) {
  int best = -1;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!active[i] || !positions[i].testable) continue;
    if (best < 0 ||
        positions[i].statistic > positions[static_cast<std::size_t>(best)].statistic) {
      best = static_cast<int>(i);
    }
  }
  return best;
}

// Data snooping (D3): flag the largest statistic above c, drop the position, test
// again; until nothing exceeds c or no redundancy is left.
void Snoop(const std::vector<Rows>& rows, double alpha, FitDiagnostics& out) {
  const int k = out.rows_per_position;
  int redundancy = out.redundancy;
  std::vector<bool> active(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) active[i] = out.positions[i].used;
  if (!TestActive(rows, active, out.positions)) return;
  for (const PositionDiagnostic& d : out.positions) out.tested_positions += d.testable;
  if (out.tested_positions == 0) return;
  const double per_test = alpha / out.tested_positions;  // Bonferroni
  out.critical_value =
      boost::math::quantile(boost::math::complement(ChiSquared(k), per_test));
  if (k == 1) {
    out.critical_standardized =
        boost::math::quantile(boost::math::complement(Normal01(), per_test / 2.0));
  }
  while (true) {
    const int best = LargestStatistic(active, out.positions);
    if (best < 0 || !(out.positions[static_cast<std::size_t>(best)].statistic >
                      *out.critical_value)) {
      return;
    }
    out.positions[static_cast<std::size_t>(best)].outlier = true;
    out.outliers.push_back(best);
    active[static_cast<std::size_t>(best)] = false;
    redundancy -= k;
    if (redundancy < 1 || !TestActive(rows, active, out.positions)) return;
  }
}

[[noreturn]] void Reject(const std::string& what) {
  throw std::invalid_argument("DiagnoseFit: " + what);
}

void CheckArguments(Method method, std::span<const StaticObservation> observations,
                    double K, const Estimate& estimate,
                    const FitDiagnosticsOptions& options) {
  const double alpha = options.false_alarm_rate;
  if (!std::isfinite(alpha) || !(alpha > 0.0 && alpha < 1.0)) {
    throw std::invalid_argument("FitDiagnosticsOptions.false_alarm_rate = " +
                                NumberText(alpha) + " must be in (0, 1)");
  }
  if (!estimate.ok()) {
    Reject("estimate.status = " + std::string(StatusName(estimate.status)) +
           ": the diagnostics need a converged fit");
  }
  std::bitset<kNumParams> expected;
  expected.set();
  if (method == Method::kSixPosition) {  // SF and b: th is not estimated
    expected.reset(kThetaYz).reset(kThetaZy).reset(kThetaZx);
  }
  if (estimate.estimated != expected) {
    Reject("estimate.estimated = " + estimate.estimated.to_string() +
           " is not the set the method " + std::string(MethodName(method)) +
           " estimates (" + expected.to_string() + ", bit j = xi_j from the right)");
  }
  if (estimate.mounting && method != Method::kKnownOrientationLsq) {
    Reject(
        "estimate.mounting is set: only the method mspm estimates the mounting "
        "rotation, not " +
        std::string(MethodName(method)));
  }
  const bool need_directions = method != Method::kNorm;
  if (auto bad = CheckObservations(
          observations, K, {.min_positions = 1, .need_directions = need_directions})) {
    Reject(bad->message);
  }
}

}  // namespace

FitDiagnostics DiagnoseFit(Method method, std::span<const StaticObservation> observations,
                           double K, const Estimate& estimate,
                           const FitDiagnosticsOptions& options) {
  CheckArguments(method, observations, K, estimate, options);
  FitDiagnostics out;
  out.rows_per_position = method == Method::kKnownOrientationLsq ? 3 : 1;
  out.false_alarm_rate = options.false_alarm_rate;
  out.positions.resize(observations.size());
  std::vector<int> estimated = ParamIndices(estimate.estimated);
  if (estimate.mounting) {
    for (int a = 0; a < 3; ++a) estimated.push_back(kMountingX + a);
  }
  const std::vector<Rows> rows =
      WhitenedRows(method, observations, K, estimate, estimated, out.positions);
  out.redundancy = -static_cast<int>(estimated.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    out.redundancy += static_cast<int>(rows[i].r.size());
    out.weighted_sum_of_squares += out.positions[i].chi_square;  // Omega (D1)
  }
  if (out.redundancy > 0) {
    const double sigma0_squared = out.weighted_sum_of_squares / out.redundancy;  // (D1)
    out.variance_factor = sigma0_squared;
    out.global_p_value = boost::math::cdf(
        boost::math::complement(ChiSquared(out.redundancy), out.weighted_sum_of_squares));
    out.scaled_covariance = ParamMatrix(sigma0_squared * estimate.covariance);  // (D4)
  }
  Snoop(rows, options.false_alarm_rate, out);
  return out;
}

}  // namespace mpcal::estimators
