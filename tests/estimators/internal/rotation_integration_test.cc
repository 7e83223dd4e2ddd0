// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/internal/rotation_integration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "estimators/model/so3.h"
#include "sim/log_generator.h"

namespace mpcal::estimators {
namespace {

constexpr double kEps = 0x1p-52;

double AngleBetween(const Eigen::Quaterniond& q, const Eigen::Quaterniond& r) {
  return Eigen::AngleAxisd(q.conjugate() * r).angle();
}

TEST(MidpointStencils, InterpolateCubicsExactlyOnJitteredTimes) {
  const std::vector<double> t = {0.0, 0.011, 0.019, 0.032, 0.040, 0.049};
  const auto cubic = [](double x) {
    return 2.0 - 3.0 * x + 40.0 * x * x - 900.0 * x * x * x;
  };
  std::vector<Eigen::Vector3d> w;
  for (double x : t) w.push_back(Eigen::Vector3d::Constant(cubic(x)));
  const std::vector<MidpointStencil> stencils = MidpointStencils(t);
  const std::vector<Eigen::Vector3d> mid = MidpointValues(stencils, w);
  ASSERT_EQ(mid.size(), t.size() - 1);
  for (std::size_t j = 0; j < mid.size(); ++j) {
    EXPECT_NEAR(mid[j].x(), cubic(0.5 * (t[j] + t[j + 1])), 1e-13) << j;
    EXPECT_NEAR(stencils[j].weight.sum(), 1.0, 1e-14) << j;
  }
  EXPECT_EQ(stencils.front().first, 0);
  EXPECT_EQ(stencils.back().first, 2);  // shifted inside at the end
}

TEST(MidpointStencils, FewSamplesUseLowerDegreeAndBadTimesThrow) {
  EXPECT_EQ(MidpointStencils(std::vector<double>{0.0, 0.01})[0].size, 2);
  EXPECT_EQ(MidpointStencils(std::vector<double>{0.0, 0.01, 0.02})[1].size, 3);
  EXPECT_THROW(MidpointStencils(std::vector<double>{0.0}), std::invalid_argument);
  EXPECT_THROW(MidpointStencils(std::vector<double>{0.0, 0.0}), std::invalid_argument);
}

// A constant rate is a rotation about a fixed axis: exp(w T). On q' = 1/2 q (0, w)
// the scheme is RK4 on a rotation of the quaternion by theta/2 per step (theta =
// |w| h): it keeps the series of exp through the fourth power, so each step's phase
// is short by (theta/2)^5/120 and the angle by twice that. The sum over the steps
// is the error, to its next term (a factor (theta/2)^2 ~ 1e-4 smaller): within 1 %.
TEST(IntegrateRotation, ConstantRateIsTheExponentialToRk4sTerm) {
  const Eigen::Vector3d w(1.0, -0.5, 2.0);  // |w| h = 0.023 at h = 0.01
  std::vector<double> t;
  for (int j = 0; j <= 100; ++j) t.push_back(0.01 * j + (j % 3 == 1 ? 0.003 : 0.0));
  const std::vector<Eigen::Vector3d> samples(t.size(), w);
  const std::vector<Eigen::Vector3d> mid = MidpointValues(MidpointStencils(t), samples);
  const Eigen::Quaterniond q = IntegrateRotation(t, samples, mid);
  double predicted = 0.0;
  for (std::size_t j = 0; j + 1 < t.size(); ++j) {
    predicted += 2.0 * std::pow(0.5 * w.norm() * (t[j + 1] - t[j]), 5) / 120.0;
  }
  EXPECT_NEAR(AngleBetween(q, RotationExp(w * (t.back() - t.front()))), predicted,
              0.01 * predicted);
}

// The generator's handheld moves (every motion feature on, +-45 % jitter): the
// integrated rotation over each move against the true one, at 100, 200, 400 Hz.
// Fourth order: the error falls by 2^4 = 16 per doubling; the ratio is tested in
// [8, 32] (a fourth-order scheme's ratio tends to 16 once h is in the asymptotic
// range; the bound of the header holds, the constants are the motion's).
double WorstMoveError(double fs) {
  sim::LogOptions o;
  o.positions = sim::MakePositionSet("fibonacci:8");
  o.samples_per_position = static_cast<int>(fs);
  o.sample_rate_hz = fs;
  o.motion = {.initial_static_s = 0.0,
              .motion_s = 1.5,
              .handheld_rad = DegToRad(8.0),
              .twist_rad = DegToRad(60.0),
              .timestamp_jitter = 0.45};
  const sim::LogTrajectory trajectory(o, 5);
  const sim::SyntheticLog log = sim::GenerateLog(o, 5);
  double worst = 0.0;
  for (const sim::LogSegment& s : log.segments) {
    if (s.kind != sim::LogSegment::kMoving) continue;
    const std::size_t first = static_cast<std::size_t>(s.begin) - 1;
    const std::size_t last = static_cast<std::size_t>(s.end);
    const std::vector<double> t(log.t.begin() + first, log.t.begin() + last + 1);
    const std::vector<Eigen::Vector3d> w(log.gyroscope.begin() + first,
                                         log.gyroscope.begin() + last + 1);
    const Eigen::Quaterniond q =
        IntegrateRotation(t, w, MidpointValues(MidpointStencils(t), w));
    const Eigen::Quaterniond truth =
        trajectory.At(t.front()).attitude.conjugate() * trajectory.At(t.back()).attitude;
    worst = std::max(worst, AngleBetween(q, truth));
  }
  return worst;
}

TEST(IntegrateRotation, IsFourthOrderOnHandheldMoves) {
  const double e100 = WorstMoveError(100.0);
  const double e200 = WorstMoveError(200.0);
  const double e400 = WorstMoveError(400.0);
  RecordProperty("worst_error_100hz_rad", std::to_string(e100));
  std::printf("worst move error [rad]: 100 Hz %.3g, 200 Hz %.3g, 400 Hz %.3g\n", e100,
              e200, e400);
  EXPECT_GT(e200 / e400, 8.0);
  EXPECT_LT(e200 / e400, 32.0);
  EXPECT_GT(e100 / e200, 8.0);
}

// Rates affine in 12 parameters, w = M l + c, on jittered times with a fast
// turn (up to 3 rad/s) and readings of a few rad/s.
struct AffineCase {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> readings, midpoints;
  Eigen::Matrix3d m;
  Eigen::Vector3d c;

  AffineCase() {
    for (int j = 0; j <= 40; ++j) {
      const double x = 0.01 * j + 0.002 * std::sin(7.0 * j);
      t.push_back(x);
      readings.push_back(Eigen::Vector3d(3.0 * std::sin(4.0 * x), 2.0 * x, std::cos(x)));
    }
    midpoints = MidpointValues(MidpointStencils(t), readings);
    m << 1.01, 0.02, -0.01, 0.003, 0.98, 0.015, -0.02, 0.01, 1.02;
    c = Eigen::Vector3d(0.01, -0.02, 0.005);
  }
  static Eigen::Matrix3d M(const Eigen::Matrix<double, 12, 1>& theta) {
    Eigen::Matrix3d m;
    for (int b = 0; b < 3; ++b) m.col(b) = theta.segment<3>(3 + 3 * b);
    return m;
  }
  Eigen::Matrix<double, 12, 1> Theta() const {
    Eigen::Matrix<double, 12, 1> theta;
    theta << c, m.col(0), m.col(1), m.col(2);
    return theta;
  }
  Eigen::Quaterniond Rotation(const Eigen::Matrix<double, 12, 1>& theta) const {
    const Eigen::Matrix3d mt = M(theta);
    const Eigen::Vector3d ct = theta.head<3>();
    return IntegrateCorrectedRotation(
        t, readings, midpoints, [&](const Eigen::Vector3d& l) { return mt * l + ct; });
  }
};

// The corrected integrators take the same steps as IntegrateRotation on the
// corrected rates: the same bits.
TEST(IntegrateCorrectedRotation, IsIntegrateRotationOfTheCorrectedRates) {
  const AffineCase a;
  std::vector<Eigen::Vector3d> sample;
  for (const Eigen::Vector3d& l : a.readings) sample.push_back(a.m * l + a.c);
  const Eigen::Quaterniond q =
      IntegrateRotation(a.t, sample, MidpointValues(MidpointStencils(a.t), sample));
  const auto rate_of = [&](const Eigen::Vector3d& l) { return a.m * l + a.c; };
  const Eigen::Quaterniond direct =
      IntegrateCorrectedRotation(a.t, a.readings, a.midpoints, rate_of);
  const Eigen::Quaterniond with_tangent =
      IntegrateCorrectedRotationTangent(a.t, a.readings, a.midpoints, rate_of).q;
  // The midpoints of the corrected rates and the corrected midpoints differ in
  // rounding only (MID is linear): the angle within a few eps.
  EXPECT_LT(AngleBetween(q, direct), 1e-14);
  EXPECT_EQ(direct.coeffs(), with_tangent.coeffs());
}

// Phi against central differences of the scheme itself, as a left perturbation
// (h = cbrt(eps), the tolerance of nonlinear_least_squares.h's
// CentralDifferenceJacobian: a few eps^(2/3) times the scale, 1e-8 here), at the
// case's parameters and at the identity (c = 0, M = I).
TEST(IntegrateCorrectedRotationTangent, MatchesCentralDifferences) {
  const AffineCase a;
  Eigen::Matrix<double, 12, 1> identity = Eigen::Matrix<double, 12, 1>::Zero();
  identity[3] = identity[7] = identity[11] = 1.0;
  for (const Eigen::Matrix<double, 12, 1>& theta : {a.Theta(), identity}) {
    const Eigen::Matrix3d mt = AffineCase::M(theta);
    const Eigen::Vector3d ct = theta.head<3>();
    const CorrectedRotationTangent at = IntegrateCorrectedRotationTangent(
        a.t, a.readings, a.midpoints,
        [&](const Eigen::Vector3d& l) { return mt * l + ct; });
    for (int col = 0; col < 12; ++col) {
      const double h = std::cbrt(kEps) * std::max(1.0, std::abs(theta[col]));
      Eigen::Matrix<double, 12, 1> plus = theta, minus = theta;
      plus[col] += h;
      minus[col] -= h;
      const Eigen::Vector3d fd = (RotationLog(a.Rotation(plus) * at.q.conjugate()) -
                                  RotationLog(a.Rotation(minus) * at.q.conjugate())) /
                                 (plus[col] - minus[col]);
      EXPECT_LT((fd - at.d_phi.col(col)).norm(),
                1e-8 * std::max(1.0, at.d_phi.col(col).norm()))
          << col;
    }
  }
}

TEST(SampleWeights, SumToTheSpanAndAreTheStepOnAUniformInterior) {
  std::vector<double> t;
  for (int j = 0; j <= 20; ++j) t.push_back(0.01 * j);
  const std::vector<double> a = SampleWeights(t, MidpointStencils(t));
  double sum = 0.0;
  for (double x : a) sum += x;
  EXPECT_NEAR(sum, 0.2, 1e-15);
  // Interior: h/6 + h/6 + (4h/6)(9/16 + 9/16 - 1/16 - 1/16) = h.
  EXPECT_NEAR(a[10], 0.01, 1e-16);
}

}  // namespace
}  // namespace mpcal::estimators
