// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/gyro/segment_integral.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "tests/estimators/test_util.h"

namespace mpcal::estimators {
namespace {

// The log generator's move profile (S7) of a turn by theta in D seconds: the rate
// theta s'(tau) / D, s' = 140 u^3, u = tau (1 - tau).
double ProfileRate(double theta, double duration, double t) {
  const double tau = std::clamp(t / duration, 0.0, 1.0);
  const double u = tau * (1.0 - tau);
  return theta * 140.0 * u * u * u / duration;
}

// Times over [0, D] at fs with a jitter of +-j samples inside, the ends exact.
std::vector<double> Times(double duration, double fs, double jitter) {
  std::mt19937_64 engine(7);
  const int n = static_cast<int>(std::lround(duration * fs));
  std::vector<double> t;
  for (int k = 0; k <= n; ++k) {
    const double u = static_cast<double>(engine() >> 11) * 0x1p-53;
    const double d = (k == 0 || k == n) ? 0.0 : jitter * (2.0 * u - 1.0);
    t.push_back((k + d) / fs);
  }
  return t;
}

TEST(TrapezoidWeights, SumToTheSpanAndHalveTheEnds) {
  const std::vector<double> t = {0.0, 0.01, 0.025, 0.03};
  const std::vector<double> a = TrapezoidWeights(t);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_DOUBLE_EQ(a[0], 0.005);
  EXPECT_DOUBLE_EQ(a[1], 0.0125);
  EXPECT_DOUBLE_EQ(a[2], 0.01);
  EXPECT_DOUBLE_EQ(a[3], 0.0025);
}

// A rate linear between samples is integrated exactly (to rounding: 4 ulp of the
// sum's terms).
TEST(TrapezoidIntegral, IsExactForRatesLinearBetweenSamples) {
  const std::vector<double> t = {0.0, 0.5, 1.25, 2.0};
  std::vector<Eigen::Vector3d> l;
  for (double s : t) l.emplace_back(1.0 + 2.0 * s, -3.0 * s, 0.5);
  const Eigen::Vector3d s = TrapezoidIntegral(t, l);
  EXPECT_NEAR(s.x(), 2.0 + 4.0, 1e-15 * 8);
  EXPECT_NEAR(s.y(), -6.0, 1e-15 * 8);
  EXPECT_NEAR(s.z(), 1.0, 1e-15 * 8);
}

// (E): a full turn in 4 s on the profile at 100 Hz with +-10 % jitter integrates
// within D h_max^2 max|w''| / 12 of 2 pi; on uniform times (w' = 0 at both ends) the
// error is of higher order (measured 5.7e-10 rad at 100 Hz, 3.3e-11 at 204.8 Hz;
// checked to be below (E) by 100x).
TEST(TrapezoidIntegral, TurnErrorWithinTheDiscretisationBound) {
  const double theta = 2.0 * std::numbers::pi, duration = 4.0;
  for (const double jitter : {0.0, 0.1}) {
    for (const double fs : {100.0, 204.8}) {
      const std::vector<double> t = Times(duration, fs, jitter);
      std::vector<Eigen::Vector3d> l;
      for (double s : t) l.emplace_back(0.0, 0.0, ProfileRate(theta, duration, s));
      double h_max = 0.0;
      for (std::size_t j = 1; j < t.size(); ++j) h_max = std::max(h_max, t[j] - t[j - 1]);
      const double w2_max = theta * 52.5 / std::pow(duration, 3);  // segment_integral.h
      const double bound = duration * h_max * h_max * w2_max / 12.0;  // (E)
      const double error = std::abs(TrapezoidIntegral(t, l).z() - theta);
      SCOPED_TRACE(::testing::Message() << "fs " << fs << " jitter " << jitter);
      EXPECT_LE(error, jitter == 0.0 ? bound / 100.0 : bound);
    }
  }
}

TEST(TrapezoidWeights, RefusesTooFewOrNonIncreasingTimes) {
  testing::ExpectInvalidArgument([] { TrapezoidWeights(std::vector<double>{1.0}); },
                                 "at least 2");
  testing::ExpectInvalidArgument(
      [] {
        TrapezoidWeights(std::vector<double>{0.0, 1.0, 1.0});
      },
      "time 2");
  testing::ExpectInvalidArgument(
      [] {
        TrapezoidIntegral(std::vector<double>{0.0, 1.0},
                          std::vector<Eigen::Vector3d>(3, Eigen::Vector3d::Zero()));
      },
      "3 readings");
}

}  // namespace
}  // namespace mpcal::estimators
