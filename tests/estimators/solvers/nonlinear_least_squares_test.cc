// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/solvers/nonlinear_least_squares.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "estimators/internal/normal_equations.h"
#include "sim/normal.h"
#include "tests/estimators/test_util.h"

namespace mpcal::estimators::testing {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Uniform doubles in [lo, hi] from a fixed-seed mt19937_64, whose output the
// standard specifies (the std distributions it does not).
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double operator()(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(engine_() >> 11) * 0x1p-53;
  }

 private:
  std::mt19937_64 engine_;
};

// What rounding leaves of a noise-free fit. Each residual is evaluated to a few
// ulps of the data scale |y|_inf, so |dr| <= sqrt(m) c eps |y|_inf; to first order
// dx = -(J^T J)^-1 J^T dr, whose entry j is at most sqrt(((J^T J)^-1)_jj) |dr|
// (Cauchy-Schwarz); x_j itself is stored to eps |x_j|. c = 16 ulps covers the few
// operations of each residual below.
double RoundingTolerance(const NonlinearLeastSquaresResult& fit, int j,
                         double data_scale) {
  const double m = static_cast<double>(fit.residual.size());
  return 16.0 * kEps *
         (std::sqrt(m) * data_scale * std::sqrt(fit.covariance_unscaled(j, j)) +
          std::abs(fit.x[j]));
}

void ExpectRecovers(const NonlinearLeastSquaresResult& fit, const VectorXd& truth,
                    double data_scale) {
  ASSERT_TRUE(fit.ok()) << fit.message;
  for (int j = 0; j < truth.size(); ++j) {
    EXPECT_NEAR(fit.x[j], truth[j], RoundingTolerance(fit, j, data_scale)) << "x" << j;
  }
}

// y = a exp(-k t) + c at t = 0, 0.2, ..., 4; x = (a, k, c).
struct ExponentialDecay {
  VectorXd t = VectorXd::LinSpaced(21, 0.0, 4.0);
  VectorXd y;

  explicit ExponentialDecay(const VectorXd& truth) {
    y = truth[0] * (-truth[1] * t.array()).exp() + truth[2];
  }
  void Residual(const VectorXd& x, VectorXd& r) const {
    r = (x[0] * (-x[1] * t.array()).exp() + x[2] - y.array()).matrix();
  }
  void Jacobian(const VectorXd& x, MatrixXd& J) const {
    const Eigen::ArrayXd e = (-x[1] * t.array()).exp();
    J.col(0) = e.matrix();
    J.col(1) = (-x[0] * t.array() * e).matrix();
    J.col(2).setOnes();
  }
  NonlinearLeastSquaresProblem Problem(bool analytic) const {
    NonlinearLeastSquaresProblem p;
    p.num_residuals = static_cast<int>(t.size());
    p.residual = [this](const VectorXd& x, VectorXd& r) { Residual(x, r); };
    if (analytic) {
      p.jacobian = [this](const VectorXd& x, MatrixXd& J) { Jacobian(x, J); };
    }
    return p;
  }
};

// Points on a spherical cap of half-angle 60 deg (a golden-angle spiral):
// r_i = |p_i - c| - R; x = (c, R).
struct SphereFit {
  std::vector<Eigen::Vector3d> points;

  explicit SphereFit(const VectorXd& truth) {
    const int count = 30;
    for (int k = 0; k < count; ++k) {
      const double cos_polar =
          1.0 - (1.0 - std::cos(std::numbers::pi / 3.0)) * (k + 0.5) / count;
      const double sin_polar = std::sqrt(1.0 - cos_polar * cos_polar);
      const double azimuth = 2.399963229728653 * k;  // pi (3 - sqrt 5)
      const Eigen::Vector3d u(sin_polar * std::cos(azimuth),
                              sin_polar * std::sin(azimuth), cos_polar);
      points.push_back(truth.head<3>() + truth[3] * u);
    }
  }
  void Residual(const VectorXd& x, VectorXd& r) const {
    for (std::size_t i = 0; i < points.size(); ++i) {
      r[static_cast<Eigen::Index>(i)] = (points[i] - x.head<3>()).norm() - x[3];
    }
  }
  void Jacobian(const VectorXd& x, MatrixXd& J) const {
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d d = points[i] - x.head<3>();
      const auto row = static_cast<Eigen::Index>(i);
      J.block<1, 3>(row, 0) = -d.transpose() / d.norm();
      J(row, 3) = -1.0;
    }
  }
  NonlinearLeastSquaresProblem Problem(bool analytic) const {
    NonlinearLeastSquaresProblem p;
    p.num_residuals = static_cast<int>(points.size());
    p.residual = [this](const VectorXd& x, VectorXd& r) { Residual(x, r); };
    if (analytic) {
      p.jacobian = [this](const VectorXd& x, MatrixXd& J) { Jacobian(x, J); };
    }
    return p;
  }
};

Eigen::Matrix3d Rotation(const Eigen::Vector3d& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix();
}

// y_i = s R(w) p_i + t for eight points; x = (w, s, t), R(w) = exp([w]x).
struct Registration {
  std::vector<Eigen::Vector3d> points, targets;

  explicit Registration(const VectorXd& truth) {
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p(k % 2 ? 1.0 : -1.0, (k / 2) % 2 ? 2.0 : -1.5,
                              k < 4 ? 0.5 : -2.0 + 0.25 * k);
      points.push_back(p);
    }
    VectorXd r(3 * 8);
    Residual(truth, r, /*with_targets=*/false);
    for (int k = 0; k < 8; ++k) targets.push_back(r.segment<3>(3 * k));
  }
  void Residual(const VectorXd& x, VectorXd& r, bool with_targets = true) const {
    const Eigen::Matrix3d R = Rotation(x.head<3>());
    for (std::size_t k = 0; k < points.size(); ++k) {
      Eigen::Vector3d y = x[3] * R * points[k] + x.tail<3>();
      if (with_targets) y -= targets[k];
      r.segment<3>(3 * static_cast<Eigen::Index>(k)) = y;
    }
  }
};

TEST(NonlinearLeastSquares, RecoversExponentialDecayExactly) {
  const VectorXd truth = Eigen::Vector3d(2.5, 1.3, 0.4);
  const VectorXd x0 = Eigen::Vector3d(1.0, 0.3, 0.0);
  ASSERT_GT((x0 - truth).cwiseAbs().minCoeff(), 0.3);  // not started at the answer
  const ExponentialDecay decay(truth);
  for (bool analytic : {true, false}) {
    SCOPED_TRACE(analytic ? "analytic Jacobian" : "central differences");
    const auto fit = SolveNonlinearLeastSquares(decay.Problem(analytic), x0);
    ExpectRecovers(fit, truth, decay.y.cwiseAbs().maxCoeff());
    EXPECT_GT(fit.iterations, 1);
  }
}

TEST(NonlinearLeastSquares, RecoversSphereFromCapExactly) {
  const VectorXd truth = Eigen::Vector4d(1.0, -2.0, 0.5, 3.0);
  const VectorXd x0 = Eigen::Vector4d(0.0, 0.0, 0.0, 1.0);
  ASSERT_GT((x0 - truth).cwiseAbs().minCoeff(), 0.4);
  const SphereFit sphere(truth);
  const auto fit = SolveNonlinearLeastSquares(sphere.Problem(/*analytic=*/true), x0);
  ExpectRecovers(fit, truth, 6.0);  // |p_i| <= |c| + R < 6
}

TEST(NonlinearLeastSquares, RecoversRotatedScaledRegistrationExactly) {
  VectorXd truth(7);
  truth << 0.3, -0.2, 0.5, 1.7, 0.5, -1.0, 2.0;
  VectorXd x0(7);
  x0 << 0.1, 0.1, 0.1, 1.0, 0.0, 0.0, 0.0;
  ASSERT_GT((x0 - truth).cwiseAbs().minCoeff(), 0.1);
  const Registration registration(truth);
  NonlinearLeastSquaresProblem problem;
  problem.num_residuals = 3 * 8;
  problem.residual = [&](const VectorXd& x, VectorXd& r) { registration.Residual(x, r); };
  const auto fit = SolveNonlinearLeastSquares(problem, x0);  // central differences
  double data_scale = 0.0;
  for (const auto& y : registration.targets) {
    data_scale = std::max(data_scale, y.cwiseAbs().maxCoeff());
  }
  ExpectRecovers(fit, truth, data_scale);
}

// Central differences against the analytic Jacobians at 20 random points of each
// model (amplitudes up to 1e3 exercise h = cbrt(eps) |x|) and at x_j = 0. The error
// bound of nonlinear_least_squares.h is ~eps^(2/3) (4e-11) of the function's scale;
// 1e-7 relative to the column's largest entry (at least 1) leaves a wide margin.
void ExpectFiniteDifferencesMatch(const NonlinearLeastSquaresProblem& problem,
                                  const VectorXd& x) {
  MatrixXd analytic(problem.num_residuals, x.size());
  problem.jacobian(x, analytic);
  const MatrixXd numeric =
      CentralDifferenceJacobian(problem.residual, x, problem.num_residuals);
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double scale = std::max(1.0, analytic.col(j).cwiseAbs().maxCoeff());
    EXPECT_LE((numeric.col(j) - analytic.col(j)).cwiseAbs().maxCoeff(), 1e-7 * scale)
        << "column " << j << " at x = " << x.transpose();
  }
}

TEST(NonlinearLeastSquares, CentralDifferencesMatchAnalyticJacobians) {
  const ExponentialDecay decay(Eigen::Vector3d(2.5, 1.3, 0.4));
  const SphereFit sphere(Eigen::Vector4d(1.0, -2.0, 0.5, 3.0));
  Uniform u(20240611);
  for (int k = 0; k < 20; ++k) {
    const double amplitude = std::pow(10.0, u(-1.0, 3.0)) * (u(0.0, 1.0) < 0.5 ? -1 : 1);
    ExpectFiniteDifferencesMatch(decay.Problem(true),
                                 Eigen::Vector3d(amplitude, u(0.1, 3.0), u(-10.0, 10.0)));
    ExpectFiniteDifferencesMatch(
        sphere.Problem(true),
        Eigen::Vector4d(u(-10.0, 10.0), u(-10.0, 10.0), u(-10.0, 10.0), u(1.0, 10.0)));
  }
  ExpectFiniteDifferencesMatch(decay.Problem(true), Eigen::Vector3d(0.0, 0.0, 0.0));
  ExpectFiniteDifferencesMatch(sphere.Problem(true), Eigen::Vector4d(0.0, 0.0, 0.0, 0.0));
}

// r = (10 (x2 - x1^2), 1 - x1): the curved valley of [More1978]'s test set.
NonlinearLeastSquaresProblem Rosenbrock(bool analytic) {
  NonlinearLeastSquaresProblem p;
  p.num_residuals = 2;
  p.residual = [](const VectorXd& x, VectorXd& r) {
    r << 10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0];
  };
  if (analytic) {
    p.jacobian = [](const VectorXd& x, MatrixXd& J) {
      J << -20.0 * x[0], 10.0, -1.0, 0.0;
    };
  }
  return p;
}

TEST(NonlinearLeastSquares, RosenbrockReachesTheMinimum) {
  for (bool analytic : {true, false}) {
    SCOPED_TRACE(analytic ? "analytic Jacobian" : "central differences");
    const auto fit =
        SolveNonlinearLeastSquares(Rosenbrock(analytic), Eigen::Vector2d(-1.2, 1.0));
    ExpectRecovers(fit, Eigen::Vector2d(1.0, 1.0), 10.0);  // r's terms are ~10
    EXPECT_EQ(fit.residual_variance, 0.0);                 // m == n: no dof
  }
}

TEST(NonlinearLeastSquares, StopsAtMaxIterationsWithItsLastIterate) {
  const VectorXd x0 = Eigen::Vector2d(-1.2, 1.0);
  const auto fit =
      SolveNonlinearLeastSquares(Rosenbrock(true), x0, {.max_iterations = 1});
  EXPECT_EQ(fit.status, Status::kMaxIterations) << fit.message;
  EXPECT_EQ(fit.iterations, 1);
  EXPECT_NE(fit.message.find("max_iterations = 1"), std::string::npos) << fit.message;
  EXPECT_TRUE(fit.x.allFinite());
  EXPECT_LE(fit.cost, 0.5 * (24.2 * 24.2 + 2.2 * 2.2));  // never above the start's cost
  EXPECT_TRUE(fit.covariance_unscaled.allFinite());
}

// r_i = (x0 + x1) t_i + x2 - y_i: only the sum x0 + x1 is determined.
TEST(NonlinearLeastSquares, SumOfTwoParametersIsSingular) {
  const VectorXd t = VectorXd::LinSpaced(10, -1.0, 2.0);
  const VectorXd y = (3.0 * t.array() + 1.0).matrix();
  NonlinearLeastSquaresProblem problem;
  problem.num_residuals = 10;
  problem.residual = [&](const VectorXd& x, VectorXd& r) {
    r = ((x[0] + x[1]) * t.array() + x[2] - y.array()).matrix();
  };
  const auto fit = SolveNonlinearLeastSquares(problem, Eigen::Vector3d(0.5, 0.2, 0.0));
  EXPECT_EQ(fit.status, Status::kSingularDesign) << fit.message;
  EXPECT_NE(fit.message.find("x[1]"), std::string::npos) << fit.message;
  EXPECT_LT(fit.min_pivot, kMinPivot);
  EXPECT_NEAR(fit.x[0] + fit.x[1], 3.0, 1e-9);  // the determined combination is found
  EXPECT_NEAR(fit.x[2], 1.0, 1e-9);
  EXPECT_TRUE(fit.covariance.isZero(0.0));
}

NonlinearLeastSquaresProblem ScalarProblem(ResidualFunction residual) {
  NonlinearLeastSquaresProblem p;
  p.num_residuals = 1;
  p.residual = std::move(residual);
  return p;
}

TEST(NonlinearLeastSquares, NonFiniteStartIsInvalidInput) {
  const auto fit = SolveNonlinearLeastSquares(
      ScalarProblem([](const VectorXd&, VectorXd& r) { r[0] = kNaN; }),
      VectorXd::Ones(1));
  EXPECT_EQ(fit.status, Status::kInvalidInput);
  EXPECT_NE(fit.message.find("r(x0) is not finite"), std::string::npos) << fit.message;
  EXPECT_EQ(fit.x, VectorXd::Ones(1));
}

// The domain x >= 0 lies across the Gauss-Newton step from x0 = 4 (to x = -3.6): the
// trust region shrinks until r is finite, and the fit still converges.
TEST(NonlinearLeastSquares, TrustRegionStepsBackIntoTheDomain) {
  int non_finite = 0;
  const auto fit =
      SolveNonlinearLeastSquares(ScalarProblem([&](const VectorXd& x, VectorXd& r) {
                                   r[0] = std::sqrt(x[0]) - 0.1;
                                   non_finite += std::isnan(r[0]);
                                 }),
                                 VectorXd::Constant(1, 4.0));
  EXPECT_GT(non_finite, 0);  // the path was taken
  ExpectRecovers(fit, VectorXd::Constant(1, 0.01), 2.0);
}

TEST(NonlinearLeastSquares, ResidualNonFiniteEverywhereElseDiverges) {
  const VectorXd x0 = VectorXd::Constant(1, 3.0);
  NonlinearLeastSquaresProblem problem = ScalarProblem(
      [](const VectorXd& x, VectorXd& r) { r[0] = x[0] == 3.0 ? 1.0 : kNaN; });
  problem.jacobian = [](const VectorXd&, MatrixXd& J) { J(0, 0) = 1.0; };
  const auto fit = SolveNonlinearLeastSquares(problem, x0, {.max_iterations = 1000});
  EXPECT_EQ(fit.status, Status::kDiverged) << fit.message;
  EXPECT_EQ(fit.x, x0);  // the last (only) finite iterate
  EXPECT_LT(fit.iterations, 1000);
}

TEST(NonlinearLeastSquares, NonFiniteJacobianAtAnIterateDiverges) {
  NonlinearLeastSquaresProblem problem =
      ScalarProblem([](const VectorXd& x, VectorXd& r) { r[0] = x[0] - 1.0; });
  problem.jacobian = [](const VectorXd& x, MatrixXd& J) {
    J(0, 0) = x[0] > 2.0 ? 1.0 : kNaN;
  };
  const auto fit = SolveNonlinearLeastSquares(problem, VectorXd::Constant(1, 3.0));
  EXPECT_EQ(fit.status, Status::kDiverged) << fit.message;
  EXPECT_TRUE(fit.x.allFinite());
  EXPECT_LT(fit.x[0], 2.0);  // the accepted iterate is kept
  EXPECT_TRUE(fit.covariance.isZero(0.0));
}

TEST(NonlinearLeastSquares, RejectsTooFewResidualsAndBadStarts) {
  const auto two_residuals = [](const VectorXd& x, VectorXd& r) { r << x[0], x[0]; };
  NonlinearLeastSquaresProblem problem;
  problem.num_residuals = 2;
  problem.residual = two_residuals;
  const auto too_few = SolveNonlinearLeastSquares(problem, VectorXd::Ones(3));
  EXPECT_EQ(too_few.status, Status::kInvalidInput);
  EXPECT_NE(too_few.message.find("m = 2 residuals cannot determine 3 parameters"),
            std::string::npos)
      << too_few.message;
  EXPECT_EQ(SolveNonlinearLeastSquares(problem, VectorXd()).status,
            Status::kInvalidInput);
  const auto fit = SolveNonlinearLeastSquares(problem, VectorXd::Constant(1, kNaN));
  EXPECT_EQ(fit.status, Status::kInvalidInput);
  EXPECT_NE(fit.message.find("x0 is not finite"), std::string::npos) << fit.message;
}

TEST(NonlinearLeastSquares, RejectsInvalidOptionsAndProblems) {
  const NonlinearLeastSquaresProblem problem =
      ScalarProblem([](const VectorXd& x, VectorXd& r) { r[0] = x[0]; });
  const VectorXd x0 = VectorXd::Ones(1);
  const auto solve = [&](NonlinearLeastSquaresOptions o) {
    return [&, o] { SolveNonlinearLeastSquares(problem, x0, o); };
  };
  const std::string prefix = "NonlinearLeastSquaresOptions.";
  ExpectInvalidArgument(solve({.max_iterations = 0}), prefix + "max_iterations = 0");
  ExpectInvalidArgument(solve({.step_tolerance = -1e-9}),
                        prefix + "step_tolerance = -1e-09 must be finite and >= 0");
  ExpectInvalidArgument(solve({.cost_tolerance = kNaN}), prefix + "cost_tolerance = nan");
  ExpectInvalidArgument(solve({.gradient_tolerance = kInf}),
                        prefix + "gradient_tolerance = inf");
  ExpectInvalidArgument(solve({.initial_radius_factor = 0.0}),
                        prefix + "initial_radius_factor = 0 must be finite and > 0");
  try {
    ValidateNonlinearLeastSquaresOptions({.max_iterations = 0});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "NonlinearLeastSquaresOptions.max_iterations = 0 must be >= 1");
  }
  NonlinearLeastSquaresProblem missing;
  missing.num_residuals = 1;
  ExpectInvalidArgument([&] { SolveNonlinearLeastSquares(missing, x0); },
                        "NonlinearLeastSquaresProblem.residual");
  NonlinearLeastSquaresProblem resizing = problem;
  resizing.residual = [](const VectorXd&, VectorXd& r) { r.setZero(2); };
  ExpectInvalidArgument([&] { SolveNonlinearLeastSquares(resizing, x0); },
                        "NonlinearLeastSquaresProblem.residual");
}

// The rank test and the iterates do not depend on the units of x: the amplitude in
// units 1e9 times larger (x_0' = 1e-9 x_0, a column 1e9 times longer) gives the same
// iterations, the same scaled pivot and the covariance scaled by 1e-18. The data
// carry a small misfit, so the fit ends at a non-zero residual.
TEST(NonlinearLeastSquares, IndependentOfTheUnitsOfX) {
  ExponentialDecay decay(Eigen::Vector3d(2.5, 1.3, 0.4));
  decay.y += 1e-3 * (7.0 * decay.t.array()).sin().matrix();
  const VectorXd x0 = Eigen::Vector3d(1.0, 0.3, 0.0);
  const auto fit = SolveNonlinearLeastSquares(decay.Problem(true), x0);
  ASSERT_TRUE(fit.ok()) << fit.message;
  ASSERT_GT(fit.cost, 0.0);

  constexpr double kUnit = 1e9;
  NonlinearLeastSquaresProblem scaled = decay.Problem(true);
  scaled.residual = [&](const VectorXd& x, VectorXd& r) {
    decay.Residual(Eigen::Vector3d(kUnit * x[0], x[1], x[2]), r);
  };
  scaled.jacobian = [&](const VectorXd& x, MatrixXd& J) {
    decay.Jacobian(Eigen::Vector3d(kUnit * x[0], x[1], x[2]), J);
    J.col(0) *= kUnit;
  };
  const auto fit_scaled =
      SolveNonlinearLeastSquares(scaled, Eigen::Vector3d(x0[0] / kUnit, x0[1], x0[2]));
  ASSERT_TRUE(fit_scaled.ok()) << fit_scaled.message;
  EXPECT_EQ(fit_scaled.iterations, fit.iterations);
  EXPECT_NEAR(fit_scaled.min_pivot, fit.min_pivot, 1e-12);
  EXPECT_NEAR(kUnit * fit_scaled.x[0], fit.x[0], 1e-12);
  EXPECT_NEAR(kUnit * kUnit * fit_scaled.covariance(0, 0), fit.covariance(0, 0),
              1e-9 * fit.covariance(0, 0));
  // And the covariance is (J^T J)^-1 s^2, s^2 = 2 cost / (m - n).
  const MatrixXd normal_inverse = (fit.jacobian.transpose() * fit.jacobian).inverse();
  EXPECT_TRUE(fit.covariance_unscaled.isApprox(normal_inverse, 1e-12));
  EXPECT_DOUBLE_EQ(fit.residual_variance, 2.0 * fit.cost / (21 - 3));
}

// r_i = exp(x0 t_i) (1 + x1) - 1: the solution x = 0 (an ideal sensor), where the
// relative step test has nothing to be relative to; the fit must still converge.
TEST(NonlinearLeastSquares, ConvergesToTheZeroSolution) {
  const VectorXd t = VectorXd::LinSpaced(12, 0.0, 2.0);
  NonlinearLeastSquaresProblem problem;
  problem.num_residuals = 12;
  problem.residual = [&](const VectorXd& x, VectorXd& r) {
    r = ((x[0] * t.array()).exp() * (1.0 + x[1]) - 1.0).matrix();
  };
  const auto fit = SolveNonlinearLeastSquares(problem, Eigen::Vector2d(0.3, -0.2));
  ExpectRecovers(fit, Eigen::Vector2d::Zero(), 2.0);
}

// A linear model y_i = x0 + x1 t_i + x2 t_i^2 + sigma e_i (t up to 10, so the
// columns differ in length by 50) with M Gaussian trials: the estimates' spread
// matches the reported covariance. For Gaussian errors the sample RMS has standard
// deviation RMS / sqrt(2M), the mean of s^2 = 2 cost / (m - n) has sigma^2
// sqrt(2 / ((m - n) M)); k = 5 (a false alarm ~1e-6 per check, for any seed).
TEST(NonlinearLeastSquares, CovarianceMatchesTheSpreadOfEstimates) {
  constexpr int kTrials = 8000, kM = 40, kN = 3;
  constexpr double kSigma = 0.05, kK = 5.0;
  const VectorXd t = VectorXd::LinSpaced(kM, 0.0, 10.0);
  const VectorXd truth = Eigen::Vector3d(1.0, -0.5, 0.02);
  const VectorXd clean =
      (truth[0] + truth[1] * t.array() + truth[2] * t.array().square()).matrix();
  VectorXd y(kM);
  NonlinearLeastSquaresProblem problem;
  problem.num_residuals = kM;
  problem.residual = [&](const VectorXd& x, VectorXd& r) {
    r = (x[0] + x[1] * t.array() + x[2] * t.array().square() - y.array()).matrix();
  };
  Eigen::Vector3d sum_squares = Eigen::Vector3d::Zero();
  double sum_s2 = 0.0;
  MatrixXd predicted;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<double> e(kM);
    sim::PreciseNormals(sim::MakeRandomKey(20240611, static_cast<std::uint64_t>(trial)),
                        {}, 0, e);
    y = clean + kSigma * Eigen::Map<const VectorXd>(e.data(), kM);
    const auto fit = SolveNonlinearLeastSquares(problem, VectorXd::Zero(kN));
    ASSERT_TRUE(fit.ok()) << "trial " << trial << ": " << fit.message;
    sum_squares += (fit.x - truth).cwiseAbs2();
    sum_s2 += fit.residual_variance;
    if (trial == 0) predicted = kSigma * kSigma * fit.covariance_unscaled;
  }
  for (int j = 0; j < kN; ++j) {
    const double rms = std::sqrt(predicted(j, j));
    EXPECT_NEAR(std::sqrt(sum_squares[j] / kTrials), rms,
                kK * rms / std::sqrt(2.0 * kTrials))
        << "x" << j;
  }
  EXPECT_NEAR(sum_s2 / kTrials, kSigma * kSigma,
              kK * kSigma * kSigma * std::sqrt(2.0 / ((kM - kN) * kTrials)));
}

}  // namespace
}  // namespace mpcal::estimators::testing
