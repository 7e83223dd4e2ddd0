// SPDX-License-Identifier: BSD-3-Clause
#include "sim/rig.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimators/model/unit_vector.h"
#include "estimators/solvers/method.h"
#include "sim/generator.h"

namespace mpcal::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kRate = 30.0 * kDeg;  // turntable [rad/s]
constexpr double kFs = 819.2;          // [Hz]
constexpr int kSamples = 4100;

std::vector<Eigen::Vector3d> Inputs(const Rig& rig, std::uint64_t trial = 0) {
  std::vector<Eigen::Vector3d> x(static_cast<std::size_t>(rig.num_visits()));
  RigWorkspace ws;
  rig.TrueInputs(MakeRandomKey(7, trial), x, ws);
  return x;
}

Rig Turntable(RigErrors e, double rate = kRate, const char* set = "cube26") {
  return Rig(MakePositionSet(set), SensorKind::kGyroscope, rate, e, kSamples, kFs);
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

TEST(RigTest, RotateByTurnsAboutTheVectorByItsNorm) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  EXPECT_EQ(RotateBy(Eigen::Vector3d::Zero(), x), x);
  const Eigen::Vector3d y =
      RotateBy(0.5 * std::numbers::pi * Eigen::Vector3d::UnitZ(), x);
  EXPECT_NEAR((y - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);  // rounding of pi/2
  // A rotation perpendicular to u turns it by exactly |phi|.
  const Eigen::Vector3d phi(0.0, 1e-3, -2e-3);
  EXPECT_NEAR(AngleBetween(RotateBy(phi, x), x), phi.norm(), 1e-15);
  EXPECT_NEAR(RotateBy(phi, x).norm(), 1.0, 1e-15);
}

// The closed form against the sum it replaces, at the heading where the mean is rho
// itself; 4100 terms of rounding 1e-16 each: 1e-13 at most.
TEST(RigTest, DirichletMeanIsTheMeanOfTheSamples) {
  for (const double step : {1e-6, 6.39e-4, 0.1, 1.0, -0.3, 3.0}) {
    for (const int n : {1, 2, 7, 4100}) {
      const double phase = 0.5 * (n - 1) * step;
      double sum = 0.0;
      for (int k = 0; k < n; ++k) sum += std::cos(phase - k * step);
      EXPECT_NEAR(DirichletMean(step, n), sum / n, 1e-13) << step << " " << n;
    }
  }
  EXPECT_EQ(DirichletMean(0.0, 10), 1.0);
  // Whole turns: 8 samples an eighth of a turn apart.
  EXPECT_NEAR(DirichletMean(std::numbers::pi / 4, 8), 0.0, 1e-15);
}

TEST(RigTest, IdealRigGivesTheReferenceAlongTheNominalDirection) {
  for (const double rate : {kRate, -kRate}) {
    for (const bool both : {false, true}) {
      const Rig rig = Turntable({.both_directions = both}, rate);
      EXPECT_FALSE(rig.random());
      ASSERT_EQ(rig.num_visits(), both ? 52 : 26);
      const auto x = Inputs(rig);
      const auto mounts = MakePositionSet("cube26").directions;
      for (int i = 0; i < rig.num_visits(); ++i) {
        const auto k = static_cast<std::size_t>(both ? i / 2 : i);
        const double sense = both && i % 2 == 1 ? -1.0 : 1.0;
        const Eigen::Vector3d d = rig.nominal_directions()[static_cast<std::size_t>(i)];
        EXPECT_EQ(d, (rate > 0 ? sense : -sense) * mounts[k]) << i;
        EXPECT_EQ(x[static_cast<std::size_t>(i)], std::abs(rate) * d) << i;
      }
    }
  }
}

// Rounding: a few ulps of w = 0.52 (4 eps w = 4.7e-16).
constexpr double kRateRounding = 4.0 * std::numeric_limits<double>::epsilon() * kRate;

TEST(RigTest, RateErrorScalesEveryInput) {
  const auto x = Inputs(Turntable({.rate_error = 1e-3}));
  for (const Eigen::Vector3d& v : x) EXPECT_NEAR(v.norm(), kRate * 1.001, kRateRounding);
}

// At the pole the Earth rate is all axial: x_+ = (w + W) u, and turning both ways the
// pair sums to 2 W u.
TEST(RigTest, AxialEarthRateAddsToOneSenseAndCancelsInThePair) {
  const double lat = 90.0 * kDeg;
  const auto mounts = MakePositionSet("cube26").directions;
  const auto one_way = Inputs(Turntable({.latitude_rad = lat}));
  const auto both = Inputs(Turntable({.both_directions = true, .latitude_rad = lat}));
  for (std::size_t k = 0; k < mounts.size(); ++k) {
    EXPECT_NEAR((one_way[k] - (kRate + kEarthRateRadPerS) * mounts[k]).norm(), 0.0,
                kRateRounding);
    const Eigen::Vector3d pair = both[2 * k] + both[2 * k + 1];
    EXPECT_NEAR((pair - 2.0 * kEarthRateRadPerS * mounts[k]).norm(), 0.0, kRateRounding);
  }
}

// At the equator it is all horizontal: perpendicular to the axis, of size W |rho|.
TEST(RigTest, HorizontalEarthRateIsTheWindowMeanOfATurningVector) {
  const Rig rig = Turntable({.latitude_rad = 0.0});
  EXPECT_TRUE(rig.random());
  const double rho = DirichletMean(kRate / kFs, kSamples);
  ASSERT_GT(std::abs(rho), 0.5);  // 150 deg in the window: far from whole turns
  const auto mounts = MakePositionSet("cube26").directions;
  const auto x = Inputs(rig);
  for (std::size_t k = 0; k < mounts.size(); ++k) {
    const Eigen::Vector3d h = x[k] - kRate * mounts[k];
    EXPECT_NEAR(h.dot(mounts[k]), 0.0, kRateRounding);
    EXPECT_NEAR(h.norm(), kEarthRateRadPerS * std::abs(rho), kRateRounding);
  }
}

// A count per mount: each visit's window mean is that of its own N_i (rho of N_i),
// and the two visits of a mount share the mount's count.
TEST(RigTest, HorizontalEarthRateUsesEachVisitsSampleCount) {
  PositionSet mounts = MakePositionSet("cube26");
  for (std::size_t k = 0; k < mounts.directions.size(); ++k) {
    mounts.samples.push_back(200 + 300 * static_cast<int>(k));
  }
  const Rig rig(mounts, SensorKind::kGyroscope, kRate,
                {.both_directions = true, .latitude_rad = 0.0}, 0, kFs);
  ASSERT_EQ(rig.visit_samples().size(), 52u);
  const auto x = Inputs(rig);
  for (std::size_t k = 0; k < mounts.directions.size(); ++k) {
    const int n = mounts.samples[k];
    const double rho = DirichletMean(kRate / kFs, n);
    for (std::size_t visit : {2 * k, 2 * k + 1}) {
      EXPECT_EQ(rig.visit_samples()[visit], n) << visit;
      const double sense = visit % 2 == 0 ? 1.0 : -1.0;
      const Eigen::Vector3d h = x[visit] - sense * kRate * mounts.directions[k];
      EXPECT_NEAR(h.dot(mounts.directions[k]), 0.0, kRateRounding) << visit;
      EXPECT_NEAR(h.norm(), kEarthRateRadPerS * std::abs(rho), kRateRounding) << visit;
    }
  }
}

// Every mount given the count N gives the bits of samples_per_position = N, also
// with the per-visit rate scatter.
TEST(RigTest, EqualCountsPerMountGiveTheBitsOfOneCount) {
  for (double jitter : {0.0, 1e-4}) {
    const RigErrors e{.rate_jitter_sigma = jitter, .latitude_rad = 0.7};
    PositionSet counted = MakePositionSet("cube26");
    counted.samples.assign(counted.directions.size(), kSamples);
    const Rig one(MakePositionSet("cube26"), SensorKind::kGyroscope, kRate, e, kSamples,
                  kFs);
    const Rig each(counted, SensorKind::kGyroscope, kRate, e, 0, kFs);
    for (std::uint64_t trial = 0; trial < 3; ++trial) {
      EXPECT_EQ(Inputs(one, trial), Inputs(each, trial)) << "jitter " << jitter;
    }
  }
}

TEST(RigTest, VisitSampleCountsFollowTheMounts) {
  PositionSet mounts = MakePositionSet("six");
  EXPECT_EQ(VisitSampleCounts(mounts, 10, false), std::vector<int>(6, 10));
  mounts.samples = {1, 2, 3, 4, 5, 6};
  EXPECT_EQ(VisitSampleCounts(mounts, 10, false), mounts.samples);
  EXPECT_EQ(VisitSampleCounts(mounts, 10, true),
            (std::vector<int>{1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6}));
}

// The heading is uniform: E[cos^2] = 1/2 for the first basis coordinate. cos^2 of a
// uniform angle has variance 1/8; 26 x 400 values, tolerance 4.5 sd.
TEST(RigTest, HorizontalEarthRateHeadingIsUniform) {
  const Rig rig = Turntable({.latitude_rad = 0.0});
  const auto mounts = MakePositionSet("cube26").directions;
  const double size = kEarthRateRadPerS * DirichletMean(kRate / kFs, kSamples);
  double sum = 0.0;
  int count = 0;
  for (std::uint64_t t = 0; t < 400; ++t) {
    const auto x = Inputs(rig, t);
    for (std::size_t k = 0; k < mounts.size(); ++k) {
      const double c = (x[k] - kRate * mounts[k])
                           .dot(estimators::PerpendicularBasis(mounts[k]).col(0));
      sum += c * c / (size * size);
      ++count;
    }
  }
  EXPECT_NEAR(sum / count, 0.5, 4.5 * std::sqrt(0.125 / count));
}

// angle^2 / sigma^2 is chi-square with 2 degrees of freedom (the two components of
// phi perpendicular to u; to O(sigma^2) = 1e-8 relative at sigma = 1e-4): mean 2,
// variance 4. 26 x 400 values, tolerance 4.5 sd. Both visits of a mount share it.
TEST(RigTest, PoseErrorTurnsEachMountByTheGivenSigma) {
  constexpr double kSigma = 1e-4;
  const Rig rig = Turntable({.pose_sigma_rad = kSigma, .both_directions = true});
  EXPECT_TRUE(rig.random());
  const auto mounts = MakePositionSet("cube26").directions;
  double sum = 0.0;
  int count = 0;
  for (std::uint64_t t = 0; t < 400; ++t) {
    const auto x = Inputs(rig, t);
    for (std::size_t k = 0; k < mounts.size(); ++k) {
      EXPECT_EQ(x[2 * k], -x[2 * k + 1]);
      EXPECT_NEAR(x[2 * k].norm(), kRate, kRateRounding);
      const double angle = AngleBetween(x[2 * k], mounts[k]);
      sum += angle * angle / (kSigma * kSigma);
      ++count;
    }
  }
  EXPECT_NEAR(sum / count, 2.0, 4.5 * 2.0 / std::sqrt(count));
}

// |x_i| / w - 1 ~ N(e, sigma_e^2): the sample mean within 4.5 sigma_e / sqrt(n), the
// sample variance within 4.5 sigma_e^2 sqrt(2 / (n - 1)).
TEST(RigTest, RateJitterScattersEachVisit) {
  constexpr double kError = 2e-4, kJitter = 1e-3;
  const Rig rig = Turntable({.rate_error = kError, .rate_jitter_sigma = kJitter});
  std::vector<double> r;
  for (std::uint64_t t = 0; t < 200; ++t) {
    for (const Eigen::Vector3d& v : Inputs(rig, t)) r.push_back(v.norm() / kRate - 1.0);
  }
  const double n = static_cast<double>(r.size());
  double mean = 0.0, var = 0.0;
  for (double v : r) mean += v / n;
  for (double v : r) var += (v - mean) * (v - mean) / (n - 1);
  EXPECT_NEAR(mean, kError, 4.5 * kJitter / std::sqrt(n));
  EXPECT_NEAR(var, kJitter * kJitter, 4.5 * kJitter * kJitter * std::sqrt(2 / (n - 1)));
}

TEST(RigTest, BadErrorsThrowNamingTheField) {
  const auto message = [](RigErrors e, SensorKind sensor, double fs) -> std::string {
    try {
      Rig(MakePositionSet("six"), sensor, kRate, e, kSamples, fs);
    } catch (const std::invalid_argument& error) {
      return error.what();
    }
    return "";
  };
  const auto gyro = SensorKind::kGyroscope;
  EXPECT_NE(message({.pose_sigma_rad = -1}, gyro, kFs).find("rig.pose_sigma_rad"),
            std::string::npos);
  EXPECT_NE(message({.rate_error = -1}, gyro, kFs).find("rig.rate_error"),
            std::string::npos);
  EXPECT_NE(message({.rate_jitter_sigma = NAN}, gyro, kFs).find("rig.rate_jitter_sigma"),
            std::string::npos);
  EXPECT_NE(message({.latitude_rad = 2.0}, gyro, kFs).find("[-pi/2, pi/2]"),
            std::string::npos);
  EXPECT_NE(message({.latitude_rad = 0.5}, gyro, 0.0).find("sample_rate_hz > 0"),
            std::string::npos);
  EXPECT_NE(message({.latitude_rad = 0.5}, gyro, 0.1).find("half a turn"),
            std::string::npos);
  EXPECT_NE(message({.both_directions = true}, SensorKind::kAccelerometer, kFs)
                .find("gyroscope only"),
            std::string::npos);
  EXPECT_EQ(message({.pose_sigma_rad = 0.01}, SensorKind::kAccelerometer, kFs), "");
}

// ------------------------------------------------------------------------------
// What the errors do to the methods, without noise (sigma = 0 in the generator; the
// estimators get a weight sigma of 1 mdps).

using estimators::CalibrationModel;
using estimators::Estimate;
using estimators::Method;
using estimators::StaticObservation;

CalibrationModel Gyro() {
  return CalibrationModel::FromParts(Eigen::Vector3d(3e-4, -2e-4, 1e-4),
                                     Eigen::Vector3d(0.05, -0.03, 0.02) * kDeg,
                                     Eigen::Vector3d(0.02, -0.01, 0.015) * kDeg);
}

Estimate Calibrate(Method method, RigErrors errors, std::uint64_t trial = 0) {
  GeneratorOptions o;
  o.sensor = SensorKind::kGyroscope;
  o.truth.model = Gyro();
  o.positions = MakePositionSet("cube26");
  o.rig = errors;
  o.reference = kRate;
  o.samples_per_position = kSamples;
  o.sample_rate_hz = kFs;
  const Generator g(o);
  std::vector<StaticObservation> obs(static_cast<std::size_t>(g.num_visits()));
  GeneratorWorkspace ws;
  g.Generate(3, trial, obs, ws);
  for (StaticObservation& ob : obs) ob.sigma = 1e-3 * kDeg;
  return estimators::Calibrate(method, obs, kRate);
}

// The largest |error| over the parameters the estimate has.
double WorstError(const Estimate& e) {
  double worst = 0.0;
  for (int j = 0; j < estimators::kNumParams; ++j) {
    if (e.estimated[j]) worst = std::max(worst, std::abs(e.xi[j] - Gyro().xi()[j]));
  }
  return worst;
}

// MPM reads no direction: a 1 deg pose error leaves it exact (GH converges to 1e-10
// in the step; rounding of readings of 0.5 rad/s: 1e-13), while MSPM's angles take
// errors of the order of the pose error itself (1.7e-2 rad) and SPM's SF and b only
// of its square (or of it times the small angles th).
TEST(RigTest, PoseErrorLeavesTheNormMethodExact) {
  const RigErrors pose{.pose_sigma_rad = 1.0 * kDeg};
  const Estimate mpm = Calibrate(Method::kNorm, pose);
  ASSERT_TRUE(mpm.ok()) << mpm.message;
  EXPECT_LT(WorstError(mpm), 1e-12);
  const Estimate mspm = Calibrate(Method::kKnownOrientationLsq, pose);
  ASSERT_TRUE(mspm.ok());
  EXPECT_GT(WorstError(mspm), 1e-3);
  const Estimate spm = Calibrate(Method::kSixPosition, pose);
  ASSERT_TRUE(spm.ok());
  EXPECT_GT(WorstError(spm), 1e-6);
  EXPECT_LT(WorstError(spm), 10.0 * (kDeg * kDeg));
}

// A table rate of w (1 + e) makes T look (1 + e) times larger to every method:
// 1 + SF' = (1 + SF)(1 + e), th' = (1 + e) th, b' = b. Rounding: 1e-13.
TEST(RigTest, RateErrorScalesTheEstimatedMatrix) {
  constexpr double kError = 1e-3;
  for (const Method m :
       {Method::kNorm, Method::kKnownOrientationLsq, Method::kSixPosition}) {
    const Estimate e = Calibrate(m, {.rate_error = kError});
    ASSERT_TRUE(e.ok()) << e.message;
    const CalibrationModel truth = Gyro();
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(1.0 + e.xi[estimators::kSfX + a],
                  (1.0 + truth.xi()[estimators::kSfX + a]) * (1.0 + kError), 1e-13);
      EXPECT_NEAR(e.xi[estimators::kBiasX + a], truth.xi()[estimators::kBiasX + a],
                  1e-13);
    }
  }
}

// At the pole, one way: |x| = w + W, so MMPM's SF takes +W/w = 1.4e-4 (to rounding
// and W/w squared). Both ways, each direction has the radii w + W and w - W: the
// first-order errors cancel, leaving (W/w)^2 = 2e-8.
TEST(RigTest, TurningBothWaysCancelsTheAxialEarthRate) {
  const double lat = 90.0 * kDeg, ratio = kEarthRateRadPerS / kRate;
  const Estimate one_way = Calibrate(Method::kNorm, {.latitude_rad = lat});
  ASSERT_TRUE(one_way.ok());
  const Estimate both =
      Calibrate(Method::kNorm, {.both_directions = true, .latitude_rad = lat});
  ASSERT_TRUE(both.ok());
  for (int a = 0; a < 3; ++a) {
    const int j = estimators::kSfX + a;
    const double truth = Gyro().xi()[j];
    EXPECT_NEAR(one_way.xi[j] - truth, (1.0 + truth) * ratio, ratio * ratio);
    EXPECT_LT(std::abs(both.xi[j] - truth), ratio * ratio);
  }
}

}  // namespace
}  // namespace mpcal::sim
