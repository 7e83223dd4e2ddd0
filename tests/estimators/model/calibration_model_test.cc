// SPDX-License-Identifier: BSD-3-Clause
// The model of [Paper, Eq. (4)] and its analytic Jacobians against central
// differences (h = cbrt(eps) max(1, |p|): truncation O(h^2) and rounding O(eps/h)
// are both ~4e-11 relative, so 1e-7 relative leaves a wide margin yet catches any
// wrong term, which is O(1)).
#include "estimators/model/calibration_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "tests/estimators/test_designs.h"

namespace mpcal::estimators::testing {
namespace {

constexpr int kPoints = 20;
constexpr double kRelTol = 1e-7;

struct Point {
  CalibrationModel model;
  Eigen::Vector3d x;
};

// Random models with errors up to SF 5 %, b 0.5, th 0.03 rad and inputs up to 10.
std::vector<Point> Points() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Point> points;
  for (int k = 0; k < kPoints; ++k) {
    ParamVector xi;
    for (int j = 0; j < 3; ++j) {
      xi[kSfX + j] = 0.05 * u(rng);
      xi[kBiasX + j] = 0.5 * u(rng);
      xi[kThetaYz + j] = 0.03 * u(rng);
    }
    points.push_back(
        {CalibrationModel(xi), 10.0 * Eigen::Vector3d(u(rng), u(rng), u(rng))});
  }
  // Edge cases: the ideal sensor and inputs along an axis.
  points.push_back({CalibrationModel(), Eigen::Vector3d(0.0, 0.0, 9.8)});
  points.push_back({LargeErrorAccelerometer(), Eigen::Vector3d(9.8, 0.0, 0.0)});
  return points;
}

double Step(double p) {
  return std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(p));
}

// Central-difference Jacobian of f: R^n -> R^m at p.
template <int M, int N>
Eigen::Matrix<double, M, N> NumericJacobian(
    const std::function<Eigen::Matrix<double, M, 1>(const Eigen::Matrix<double, N, 1>&)>&
        f,
    const Eigen::Matrix<double, N, 1>& p) {
  Eigen::Matrix<double, M, N> j;
  for (int c = 0; c < N; ++c) {
    Eigen::Matrix<double, N, 1> hi = p, lo = p;
    const double h = Step(p[c]);
    hi[c] += h;
    lo[c] -= h;
    j.col(c) = (f(hi) - f(lo)) / (hi[c] - lo[c]);
  }
  return j;
}

template <typename A, typename B>
void ExpectClose(const A& analytic, const B& numeric) {
  const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
  EXPECT_LE((analytic - numeric).cwiseAbs().maxCoeff(), kRelTol * scale)
      << "analytic\n"
      << analytic << "\nnumeric\n"
      << numeric;
}

TEST(CalibrationModel, InverseUndoesForward) {
  for (const Point& p : Points()) {
    const Eigen::Vector3d back = p.model.Inverse(p.model.Forward(p.x));
    // Two triangular operations on |x| <= 17: rounding ~ 10 eps |x|.
    EXPECT_LE((back - p.x).norm(), 1e-13);
  }
}

TEST(CalibrationModel, MatrixHasThePaperLayout) {
  const CalibrationModel m =
      CalibrationModel::FromParts({0.1, 0.2, 0.3}, {0, 0, 0}, {0.01, 0.02, 0.03});
  Eigen::Matrix3d expected;
  expected << 1.1, 0, 0, -0.01, 1.2, 0, 0.02, -0.03, 1.3;  // Eq. (4)
  EXPECT_EQ(m.T(), expected);
}

TEST(CalibrationModel, ForwardJacobianMatchesDifferences) {
  for (const Point& p : Points()) {
    const std::function<Eigen::Vector3d(const ParamVector&)> f =
        [&](const ParamVector& xi) { return CalibrationModel(xi).Forward(p.x); };
    ExpectClose(p.model.ForwardJacobian(p.x), NumericJacobian<3, 9>(f, p.model.xi()));
  }
}

TEST(CalibrationModel, InverseJacobiansMatchDifferences) {
  for (const Point& p : Points()) {
    const Eigen::Vector3d l = p.model.Forward(p.x);
    const std::function<Eigen::Vector3d(const Eigen::Vector3d&)> f_l =
        [&](const Eigen::Vector3d& v) { return p.model.Inverse(v); };
    ExpectClose(p.model.InverseJacobianObservation(), NumericJacobian<3, 3>(f_l, l));
    const std::function<Eigen::Vector3d(const ParamVector&)> f_xi =
        [&](const ParamVector& xi) { return CalibrationModel(xi).Inverse(l); };
    ExpectClose(p.model.InverseJacobianParams(l),
                NumericJacobian<3, 9>(f_xi, p.model.xi()));
  }
}

TEST(CalibrationModel, NormConditionGradientsMatchDifferences) {
  const double K = 9.80665;
  for (const Point& p : Points()) {
    const Eigen::Vector3d l = p.model.Forward(p.x);
    const NormCondition c = LinearizeNormCondition(p.model, l, K);
    EXPECT_NEAR(c.F, p.x.squaredNorm() - K * K, 1e-12 * std::max(1.0, K * K));  // (5)
    const std::function<Eigen::Matrix<double, 1, 1>(const ParamVector&)> f_xi =
        [&](const ParamVector& xi) {
          return Eigen::Matrix<double, 1, 1>(
              LinearizeNormCondition(CalibrationModel(xi), l, K).F);
        };
    ExpectClose(c.A, NumericJacobian<1, 9>(f_xi, p.model.xi()));
    const std::function<Eigen::Matrix<double, 1, 1>(const Eigen::Vector3d&)> f_l =
        [&](const Eigen::Vector3d& v) {
          return Eigen::Matrix<double, 1, 1>(LinearizeNormCondition(p.model, v, K).F);
        };
    ExpectClose(c.B, NumericJacobian<1, 3>(f_l, l));
  }
}

TEST(CalibrationModel, ParamNamesAndBadIndex) {
  EXPECT_EQ(ParamName(kSfX), "sf_x");
  EXPECT_EQ(ParamName(kThetaZx), "theta_zx");
  EXPECT_THROW(ParamName(9), std::invalid_argument);
}

// The invariant: finite, 1 + SF_j > 0. Checked at construction with a message
// naming the parameter; Admits applies the same rule without throwing.
TEST(CalibrationModel, InvariantIsCheckedAtConstructionNamingTheParameter) {
  const auto expect_rejected = [](int j, double value, const std::string& words) {
    ParamVector xi = ParamVector::Constant(0.01);
    xi[j] = value;
    EXPECT_FALSE(CalibrationModel::Admits(xi)) << ParamName(j) << " = " << value;
    try {
      CalibrationModel m(xi);
      ADD_FAILURE() << "accepted " << ParamName(j) << " = " << value;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(ParamName(j))), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int j = 0; j < kNumParams; ++j) {
    expect_rejected(j, nan, "must be finite");
    expect_rejected(j, -inf, "must be finite");
  }
  for (const int j : {kSfX, kSfY, kSfZ}) {
    expect_rejected(j, -1.0, "must be > 0");  // T singular
    expect_rejected(j, -1.5, "must be > 0");  // the axis flipped
  }
  // The edge of the domain and large but admissible values.
  ParamVector xi = ParamVector::Zero();
  xi[kSfY] = -1.0 + 1e-12;
  xi[kBiasZ] = -1e300;
  xi[kThetaZx] = 3.0;
  EXPECT_TRUE(CalibrationModel::Admits(xi));
  EXPECT_NO_THROW(CalibrationModel{xi});
  EXPECT_TRUE(CalibrationModel::Admits(ParamVector::Zero()));
}

}  // namespace
}  // namespace mpcal::estimators::testing
