// SPDX-License-Identifier: BSD-3-Clause
// Diagnostics of a converged fit: (D1)-(D4) of fit_diagnostics.h.
#include "estimators/solvers/fit_diagnostics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "tests/estimators/test_designs.h"
#include "tests/estimators/test_util.h"

namespace mpcal::estimators::testing {
namespace {

// Per-sample noise and samples of the simulated positions: sqrt(v) = 4.6 mm/s^2, a
// noise-to-reference ratio of 4.7e-4, so the first-order terms of the norm rows are
// exact to ~5e-4 relative (fit_diagnostics.h), far inside the sampling tolerances.
constexpr double kSigma = 0.046;
constexpr int kSamples = 100;
// Sampling tolerances: k standard errors with k = 4.5, a two-sided probability of
// 7e-6 per check, so that the ~60 checks of a test fail together with < 1e-3 for a
// correct implementation, whatever the seed.
constexpr double kStandardErrors = 4.5;

// N(0, 1) by the Box-Muller transform [BoxMuller1958] of uniforms made from the top
// 53 bits of a fixed-seed mt19937_64 (its output is specified by the standard; the
// std distributions are not).
class Normals {
 public:
  explicit Normals(std::uint64_t seed) : engine_(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1p-53;  // (0, 1]
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 engine_;
};

// Readings of the model itself, l_i = T K u_i + b + sqrt(v) z_i, z_i ~ N(0, I).
std::vector<StaticObservation> NoisyObservations(const CalibrationModel& truth,
                                                 const std::vector<Eigen::Vector3d>& dirs,
                                                 double K, Normals& normals) {
  std::vector<StaticObservation> obs =
      NoiseFreeObservations(truth, dirs, K, kSigma, kSamples);
  for (StaticObservation& o : obs) {
    const double sd = std::sqrt(o.MeanVariance());
    o.mean += sd * Eigen::Vector3d(normals(), normals(), normals());
  }
  return obs;
}

FitDiagnostics FitAndDiagnose(Method method, const std::vector<StaticObservation>& obs,
                              double alpha = 0.01) {
  const Estimate e = Calibrate(method, obs, kGravity);
  EXPECT_TRUE(e.ok()) << e.message;
  return DiagnoseFit(method, obs, kGravity, e, {.false_alarm_rate = alpha});
}

double LeverageSum(const FitDiagnostics& d) {
  double sum = 0.0;
  for (const PositionDiagnostic& p : d.positions) sum += p.leverage;
  return sum;
}

// Noise-free data: the fit is the truth to ~1e-12 (gauss_helmert_test.cc), which moves
// a reading by ~3e-12 K, so |w_i| = | |x|^2 - K^2 | <= ~2 K * 3e-12 K: 1e-11 K^2.
TEST(FitDiagnostics, NormResidualsVanishOnExactData) {
  const auto obs = NoiseFreeObservations(LargeErrorAccelerometer(), Cube26Directions(),
                                         kGravity, kSigma, kSamples);
  const FitDiagnostics d = FitAndDiagnose(Method::kNorm, obs);
  EXPECT_EQ(d.rows_per_position, 1);
  EXPECT_EQ(d.redundancy, 26 - 9);
  for (const PositionDiagnostic& p : d.positions) {
    EXPECT_TRUE(p.used);
    EXPECT_LE(std::abs(p.misclosure), 1e-11 * kGravity * kGravity);
    EXPECT_TRUE(p.testable);
  }
  ASSERT_TRUE(d.variance_factor.has_value());
  // sigma0^2 <= max (w / sqrt(M))^2 with sqrt(M) = sqrt(v) 2 K: (1e-11 K / (2
  // sqrt(v)))^2.
  const double bound = 1e-11 * kGravity / (2.0 * kSigma / std::sqrt(kSamples));
  EXPECT_LE(*d.variance_factor, bound * bound);
  EXPECT_DOUBLE_EQ(d.global_p_value, 1.0);  // P(chi2(17) > ~0)
  EXPECT_TRUE(d.outliers.empty());
  // The hat matrix is a projection of rank 9: sum_i h_i = 9 to rounding.
  EXPECT_NEAR(LeverageSum(d), 9.0, 1e-12);
}

// MSPM is linear: the residuals are the rounding of readings ~K, amplified by the
// solve's condition (~1e2): 1e-12 K.
TEST(FitDiagnostics, KnownOrientationResidualsVanishOnExactData) {
  const auto obs = NoiseFreeObservations(LargeErrorAccelerometer(), Cube26Directions(),
                                         kGravity, kSigma, kSamples);
  const FitDiagnostics d = FitAndDiagnose(Method::kKnownOrientationLsq, obs);
  EXPECT_EQ(d.rows_per_position, 3);
  EXPECT_EQ(d.redundancy, 3 * 26 - 9);
  for (const PositionDiagnostic& p : d.positions) {
    EXPECT_LE(p.residual.norm(), 1e-12 * kGravity);
  }
  EXPECT_TRUE(d.outliers.empty());
  EXPECT_NEAR(LeverageSum(d), 9.0, 1e-12);
}

// SPM on the six faces fits six numbers with six parameters: no redundancy, so no
// variance factor, no scaled covariance, and every face determines its own pair.
TEST(FitDiagnostics, SixPositionsHaveNoRedundancy) {
  Normals normals(1);
  const auto obs =
      NoisyObservations(Table1Accelerometer(), FaceDirections(), kGravity, normals);
  const FitDiagnostics d = FitAndDiagnose(Method::kSixPosition, obs);
  EXPECT_EQ(d.redundancy, 0);
  EXPECT_FALSE(d.variance_factor.has_value());
  EXPECT_FALSE(d.scaled_covariance.has_value());
  EXPECT_EQ(d.tested_positions, 0);
  EXPECT_FALSE(d.critical_value.has_value());
  for (const PositionDiagnostic& p : d.positions) {
    EXPECT_TRUE(p.used);
    EXPECT_FALSE(p.testable);
    EXPECT_NEAR(p.leverage, 1.0, 1e-12);
  }
}

// Each face visited twice, plus corners SPM does not use: redundancy 6, the corners
// unused, every face observation testable with leverage 1/2 (equal weights).
TEST(FitDiagnostics, RepeatedFacesGiveSixPositionsRedundancy) {
  std::vector<Eigen::Vector3d> dirs = FaceDirections();
  const auto faces = FaceDirections();
  const auto corners = CornerDirections();
  dirs.insert(dirs.end(), faces.begin(), faces.end());
  dirs.insert(dirs.end(), corners.begin(), corners.end());
  Normals normals(2);
  const auto obs = NoisyObservations(Table1Accelerometer(), dirs, kGravity, normals);
  const FitDiagnostics d = FitAndDiagnose(Method::kSixPosition, obs);
  EXPECT_EQ(d.redundancy, 6);
  ASSERT_TRUE(d.variance_factor.has_value());
  EXPECT_EQ(d.tested_positions, 12);
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    EXPECT_EQ(d.positions[i].used, i < 12) << i;
    if (i < 12) {
      EXPECT_NEAR(d.positions[i].leverage, 0.5, 1e-12) << i;
    }
  }
}

// The critical values of (D3): z^2 = c, and z is the Bonferroni normal quantile.
TEST(FitDiagnostics, CriticalValuesAreTheBonferroniQuantiles) {
  Normals normals(3);
  const auto obs =
      NoisyObservations(Table1Accelerometer(), Cube26Directions(), kGravity, normals);
  const FitDiagnostics d = FitAndDiagnose(Method::kNorm, obs, 0.01);
  ASSERT_EQ(d.tested_positions, 26);
  ASSERT_TRUE(d.critical_standardized.has_value() && d.critical_value.has_value());
  // The upper tail of N(0, 1) at z, 0.5 erfc(z / sqrt 2), is alpha / (2 n_t) (a
  // quantile to ~1e-15 moves the tail by ~z 1e-15 relative); c = z^2.
  const double tail = 0.5 * std::erfc(*d.critical_standardized / std::numbers::sqrt2);
  EXPECT_NEAR(tail, 0.01 / 52.0, 1e-12 * tail);
  EXPECT_NEAR(*d.critical_value, *d.critical_standardized * *d.critical_standardized,
              1e-12 * *d.critical_value);
}

TEST(FitDiagnostics, ScalesTheCovarianceByTheVarianceFactor) {
  Normals normals(4);
  const auto obs =
      NoisyObservations(Table1Accelerometer(), Cube26Directions(), kGravity, normals);
  const Estimate e = Calibrate(Method::kNorm, obs, kGravity);
  ASSERT_TRUE(e.ok());
  const FitDiagnostics d = DiagnoseFit(Method::kNorm, obs, kGravity, e);
  ASSERT_TRUE(d.variance_factor && d.scaled_covariance);
  EXPECT_EQ(*d.scaled_covariance, ParamMatrix(*d.variance_factor * e.covariance));
  EXPECT_DOUBLE_EQ(*d.variance_factor, d.weighted_sum_of_squares / d.redundancy);
}

TEST(FitDiagnostics, RejectsBadArguments) {
  const auto obs = NoiseFreeObservations(Table1Accelerometer(), Cube26Directions(),
                                         kGravity, kSigma, kSamples);
  const Estimate e = Calibrate(Method::kNorm, obs, kGravity);
  ExpectInvalidArgument(
      [&] { DiagnoseFit(Method::kNorm, obs, kGravity, e, {.false_alarm_rate = 1.0}); },
      "FitDiagnosticsOptions.false_alarm_rate = 1");
  ExpectInvalidArgument(
      [&] {
        DiagnoseFit(Method::kNorm, obs, kGravity,
                    FailedEstimate(Status::kMaxIterations, "did not converge"));
      },
      "estimate.status = max_iterations");
  ExpectInvalidArgument([&] { DiagnoseFit(Method::kSixPosition, obs, kGravity, e); },
                        "estimate.estimated = 111111111");
  auto bad = obs;
  bad[3].sigma = 0.0;
  ExpectInvalidArgument([&] { DiagnoseFit(Method::kNorm, bad, kGravity, e); }, "sigma");
}

// A reading moved by `sigmas` standard deviations of its mean along itself (the
// direction the norm condition sees).
void PlantOutlier(StaticObservation& o, double sigmas) {
  o.mean += sigmas * std::sqrt(o.MeanVariance()) * o.mean.normalized();
}

// Noise-free MSPM data with one 20-sigma position: it is the only flag, and once it is
// removed the linear problem fits the others exactly (statistics 0 to rounding: rows
// of ~1e-12 K / sqrt(v) ~ 1e-8, squared).
TEST(FitDiagnostics, SnoopingRemovesTheLeakOfAnOutlier) {
  auto obs = NoiseFreeObservations(Table1Accelerometer(), Cube26Directions(), kGravity,
                                   kSigma, kSamples);
  PlantOutlier(obs[7], 20.0);
  const FitDiagnostics d = FitAndDiagnose(Method::kKnownOrientationLsq, obs);
  ASSERT_EQ(d.outliers, std::vector<int>{7});
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (i != 7) {
      EXPECT_LE(d.positions[i].statistic, 1e-12) << i;
    }
  }
}

struct Moments {
  double sum = 0.0, sum_squares = 0.0;
  int count = 0;
  void Add(double x) {
    sum += x;
    sum_squares += x * x;
    ++count;
  }
  double Mean() const { return sum / count; }
  double Variance() const { return (sum_squares - sum * Mean()) / (count - 1); }
};

constexpr int kTrials = 2000;
// alpha of the moment checks: so small (|s| > 5.9 to flag) that no trial is
// expected to flag (P <= 2e-3 over all trials), so that every statistic is the
// first pass's, the one (D2) describes.
constexpr double kNoFlags = 1e-6;

// (D2) for the norm rows: s_i ~ N(0, 1) at every position, and E[sigma0^2] = 1 with
// sigma0^2 ~ chi2(17) / 17, over kTrials independent trials. Mean within
// k / sqrt(M), variance within k sqrt(2 / M) of 1 (the sample variance of M normals
// has standard deviation ~sqrt(2 / M)), sigma0^2 within k sqrt(2 / (17 M)) of 1.
TEST(FitDiagnosticsMonteCarlo, NormStandardizedResidualsAreStandardNormal) {
  Normals normals(20140601);
  std::vector<Moments> s(26);
  Moments sigma0_squared;
  for (int t = 0; t < kTrials; ++t) {
    const auto obs =
        NoisyObservations(Table1Accelerometer(), Cube26Directions(), kGravity, normals);
    const FitDiagnostics d = FitAndDiagnose(Method::kNorm, obs, kNoFlags);
    ASSERT_TRUE(d.outliers.empty());
    for (int i = 0; i < 26; ++i) s[i].Add(d.positions[i].standardized);
    sigma0_squared.Add(*d.variance_factor);
  }
  for (int i = 0; i < 26; ++i) {
    EXPECT_NEAR(s[i].Mean(), 0.0, kStandardErrors / std::sqrt(kTrials)) << i;
    EXPECT_NEAR(s[i].Variance(), 1.0, kStandardErrors * std::sqrt(2.0 / kTrials)) << i;
  }
  EXPECT_NEAR(sigma0_squared.Mean(), 1.0,
              kStandardErrors * std::sqrt(2.0 / (17.0 * kTrials)));
}

// (D2) for MSPM: t_i ~ chi2(3) (mean 3, variance 6) at every position, and
// sigma0^2 ~ chi2(69) / 69.
TEST(FitDiagnosticsMonteCarlo, KnownOrientationStatisticsAreChiSquare3) {
  Normals normals(20140602);
  std::vector<Moments> t_i(26);
  Moments sigma0_squared;
  for (int t = 0; t < kTrials; ++t) {
    const auto obs =
        NoisyObservations(Table1Accelerometer(), Cube26Directions(), kGravity, normals);
    const FitDiagnostics d = FitAndDiagnose(Method::kKnownOrientationLsq, obs, kNoFlags);
    ASSERT_TRUE(d.outliers.empty());
    for (int i = 0; i < 26; ++i) t_i[i].Add(d.positions[i].statistic);
    sigma0_squared.Add(*d.variance_factor);
  }
  for (int i = 0; i < 26; ++i) {
    EXPECT_NEAR(t_i[i].Mean(), 3.0, kStandardErrors * std::sqrt(6.0 / kTrials)) << i;
  }
  EXPECT_NEAR(sigma0_squared.Mean(), 1.0,
              kStandardErrors * std::sqrt(2.0 / (69.0 * kTrials)));
}

// The family-wise false-alarm rate of (D3) is at most alpha: over M correct trials the
// count of trials with any flag is at most alpha M + k sqrt(alpha (1 - alpha) M).
void ExpectFalseAlarmRateAtMost(Method method, double alpha, std::uint64_t seed) {
  Normals normals(seed);
  int flagged = 0;
  for (int t = 0; t < kTrials; ++t) {
    const auto obs =
        NoisyObservations(Table1Accelerometer(), Cube26Directions(), kGravity, normals);
    flagged += !FitAndDiagnose(method, obs, alpha).outliers.empty();
  }
  EXPECT_LE(flagged,
            alpha * kTrials + kStandardErrors * std::sqrt(alpha * (1 - alpha) * kTrials));
}

TEST(FitDiagnosticsMonteCarlo, FalseAlarmRateIsAtMostAlpha) {
  ExpectFalseAlarmRateAtMost(Method::kNorm, 0.05, 20140603);
  ExpectFalseAlarmRateAtMost(Method::kKnownOrientationLsq, 0.05, 20140604);
}

// A 20-sigma position, planted in turn at each of the 26 (4 trials each): it is
// always flagged first (its s is ~20 sqrt(1 - h) ~ 16, the threshold 3.55), and the
// trials that flag anything else number at most alpha M + k sqrt(alpha M) (after its
// removal the rest is a correct fit).
void ExpectPlantedOutlierFlagged(Method method, std::uint64_t seed) {
  constexpr int kPlanted = 4 * 26;
  constexpr double kAlpha = 0.01;
  Normals normals(seed);
  int extra = 0;
  for (int t = 0; t < kPlanted; ++t) {
    auto obs =
        NoisyObservations(Table1Accelerometer(), Cube26Directions(), kGravity, normals);
    PlantOutlier(obs[t % 26], 20.0);
    const FitDiagnostics d = FitAndDiagnose(method, obs, kAlpha);
    ASSERT_FALSE(d.outliers.empty()) << t;
    EXPECT_EQ(d.outliers.front(), t % 26);
    extra += d.outliers.size() > 1;
  }
  EXPECT_LE(extra, kAlpha * kPlanted + kStandardErrors * std::sqrt(kAlpha * kPlanted));
}

TEST(FitDiagnosticsMonteCarlo, FlagsAPlantedOutlierAndNothingElse) {
  ExpectPlantedOutlierFlagged(Method::kNorm, 20140605);
  ExpectPlantedOutlierFlagged(Method::kKnownOrientationLsq, 20140606);
}

}  // namespace
}  // namespace mpcal::estimators::testing
