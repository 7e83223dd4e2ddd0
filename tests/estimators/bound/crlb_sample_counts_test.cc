// SPDX-License-Identifier: BSD-3-Clause
// The Cramer-Rao bound of a design whose positions average different numbers of
// samples (Design::samples): against independent computations, bit for bit against
// the uniform design when the counts are equal, and against the Monte Carlo spread
// of the norm method on data that the simulator makes with those counts.

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "estimators/bound/crlb.h"
#include "estimators/solvers/gauss_helmert.h"
#include "estimators/solvers/method.h"
#include "sim/generator.h"
#include "tests/estimators/test_designs.h"
#include "tests/estimators/test_util.h"

namespace mpcal::estimators::testing {
namespace {

constexpr double kSigma = 4.7e-3 * kGravity;  // 4.7 mg per sample

// Counts 1 .. 14 over the 14 directions of the faces and corners.
Design CountedDesign() {
  std::vector<Eigen::Vector3d> directions = FaceDirections();
  for (const Eigen::Vector3d& u : CornerDirections()) directions.push_back(u);
  Design design{directions, kGravity, kSigma, 0};
  design.samples.resize(directions.size());
  std::iota(design.samples.begin(), design.samples.end(), 1);
  return design;
}

// Each direction of `design` repeated N_i times, one sample each: the same data as
// far as the information goes (N_i means of one sample carry what their mean does).
Design Replicated(const Design& design) {
  Design ones{{}, design.K, design.sigma, 1};
  for (std::size_t i = 0; i < design.directions.size(); ++i) {
    ones.directions.insert(ones.directions.end(),
                           static_cast<std::size_t>(design.samples[i]),
                           design.directions[i]);
  }
  return ones;
}

// |D (A - B) D|_F / |D B D|_F, D = diag(B)^-1/2 (a relative difference that the
// large SF and th entries cannot hide the small b ones in).
double ScaledDifference(const ParamMatrix& a, const ParamMatrix& b) {
  const ParamVector d = b.diagonal().cwiseSqrt().cwiseInverse();
  return (d.asDiagonal() * (a - b) * d.asDiagonal()).norm() /
         (d.asDiagonal() * b * d.asDiagonal()).norm();
}

// The replicated design sums the same rank-one terms in 105 pieces instead of 14
// scaled ones: the two differ by the rounding of sums of at most 105 terms, ~105 eps
// = 2e-14 relative; the bound then by that times the correlation-scaled condition
// (< 100 here). 1e-11 is rounding with its margin, for the information and the bound.
TEST(CrlbSampleCountsTest, EqualsTheDesignWithEachPositionRepeatedNTimes) {
  const Design counted = CountedDesign();
  const Design ones = Replicated(counted);
  ASSERT_EQ(ones.directions.size(), 105u);
  for (const CalibrationModel& truth :
       {Table1Accelerometer(), LargeErrorAccelerometer()}) {
    EXPECT_LT(ScaledDifference(FisherKnownOrientation(truth, counted),
                               FisherKnownOrientation(truth, ones)),
              1e-11);
    EXPECT_LT(ScaledDifference(FisherGaussHelmertNorm(truth, counted),
                               FisherGaussHelmertNorm(truth, ones)),
              1e-11);
    for (const Method method :
         {Method::kSixPosition, Method::kKnownOrientationLsq, Method::kNorm}) {
      const Crlb a = ComputeCrlb(method, truth, counted);
      const Crlb b = ComputeCrlb(method, truth, ones);
      ASSERT_EQ(a.rank, b.rank) << MethodName(method);
      ASSERT_EQ(a.observable, b.observable) << MethodName(method);
      for (int j = 0; j < kNumParams; ++j) {
        EXPECT_NEAR(a.std[j], b.std[j], 1e-11 * b.std[j])
            << MethodName(method) << " " << ParamName(j);
      }
    }
  }
}

// The explicit model (2 nuisance directions per position, eliminated on the dense
// matrix) weighs each position by its own N_i too; the tolerance is that of the two
// routes in crlb_test.cc (kRoutesAgree, 1e-12).
TEST(CrlbSampleCountsTest, ExplicitModelAgreesWithTheClosedForm) {
  Design design{RandomDirections(30, 11), kGravity, kSigma, 0};
  for (int i = 0; i < 30; ++i) design.samples.push_back(1 + (i * 977) % 8000);
  const CalibrationModel truth = LargeErrorAccelerometer();
  EXPECT_LT(ScaledDifference(FisherExplicitNorm(truth, design),
                             FisherGaussHelmertNorm(truth, design)),
            1e-12);
}

// Counts that are all N: the same operations on the same numbers as
// samples_per_position = N, so the same bits (==), for every method and output.
TEST(CrlbSampleCountsTest, EqualCountsGiveTheBitsOfOneCount) {
  for (const std::vector<Eigen::Vector3d>& directions :
       {Cube26Directions(), FaceDirections(), RandomDirections(20, 3)}) {
    const Design one{directions, kGravity, kSigma, 4100};
    Design each{directions, kGravity, kSigma, 0};
    each.samples.assign(directions.size(), 4100);
    for (const Method method :
         {Method::kSixPosition, Method::kKnownOrientationLsq, Method::kNorm}) {
      const Crlb a = ComputeCrlb(method, LargeErrorAccelerometer(), one);
      const Crlb b = ComputeCrlb(method, LargeErrorAccelerometer(), each);
      EXPECT_EQ(a.fisher, b.fisher) << MethodName(method);
      EXPECT_EQ(a.covariance, b.covariance) << MethodName(method);
      EXPECT_EQ(a.std, b.std) << MethodName(method);
      EXPECT_EQ(a.rank, b.rank) << MethodName(method);
      EXPECT_EQ(a.observable, b.observable) << MethodName(method);
    }
    EXPECT_EQ(FisherExplicitNorm(Table1Accelerometer(), one),
              FisherExplicitNorm(Table1Accelerometer(), each));
  }
}

TEST(CrlbSampleCountsTest, BadCountsThrowNamingTheEntry) {
  Design d = CountedDesign();
  d.samples.pop_back();
  ExpectInvalidArgument([&] { ComputeCrlb(Method::kNorm, Table1Accelerometer(), d); },
                        "Design.samples has 13 entries, expected one per direction (14)");
  d = CountedDesign();
  d.samples[5] = 0;
  ExpectInvalidArgument([&] { FisherKnownOrientation(Table1Accelerometer(), d); },
                        "Design.samples[5] = 0 must be >= 1");
  d.samples[5] = -2;
  ExpectInvalidArgument([&] { FisherExplicitNorm(Table1Accelerometer(), d); },
                        "Design.samples[5] = -2 must be >= 1");
}

// --- Monte Carlo -------------------------------------------------------------------

// cube26 with the faces 8000 samples each, the edges 1000 and the corners 50: the
// simulator draws each position's mean with its own sigma^2 / N_i, the norm method
// weighs each by its observation's N_i, and over M trials the RMS error of every
// parameter is within k s / sqrt(2M) of the bound s (the RMS of M normal errors has
// relative sd 1/sqrt(2M); bias and excess variance are O(s_i^2 / K^2) <= 5e-7, s_i
// = sigma / sqrt(N_i) the noise of a position's mean),
// the mean within k s / sqrt(M). k = 4.5: two-sided p ~ 7e-6 per check, 18 checks.
// Seed fixed, not tuned.
constexpr int kTrials = 4000;
constexpr double kK = 4.5;

std::vector<int> Cube26Counts() {
  std::vector<int> counts(6, 8000);
  counts.insert(counts.end(), 12, 1000);
  counts.insert(counts.end(), 8, 50);
  return counts;
}

TEST(CrlbSampleCountsTest, MonteCarloSpreadOfTheNormMethodMatchesTheBound) {
  const CalibrationModel truth = Table1Accelerometer();
  sim::GeneratorOptions options;
  options.truth = {truth, {.white_sigma = kSigma}};
  options.positions = sim::MakePositionSet("cube26");
  options.positions.samples = Cube26Counts();
  options.reference = kGravity;
  const sim::Generator generator(options);
  Design design{options.positions.directions, kGravity, kSigma, 0};
  design.samples = options.positions.samples;
  const Crlb bound = ComputeCrlb(Method::kNorm, truth, design);
  ASSERT_EQ(bound.rank, kNumParams);
  std::vector<StaticObservation> obs(26);
  sim::GeneratorWorkspace workspace;
  ParamVector sum = ParamVector::Zero(), sum_sq = ParamVector::Zero();
  for (int t = 0; t < kTrials; ++t) {
    generator.Generate(/*seed=*/3, static_cast<std::uint64_t>(t), obs, workspace);
    const Estimate e = SolveGaussHelmertNorm(obs, kGravity);
    ASSERT_TRUE(e.ok()) << e.message;
    const ParamVector error = e.xi - truth.xi();
    sum += error;
    sum_sq += error.cwiseAbs2();
  }
  for (int j = 0; j < kNumParams; ++j) {
    const double s = bound.std[j];
    const double mean = sum[j] / kTrials, rms = std::sqrt(sum_sq[j] / kTrials);
    EXPECT_LE(std::abs(mean), kK * s / std::sqrt(kTrials)) << ParamName(j);
    EXPECT_NEAR(rms, s, kK * s / std::sqrt(2.0 * kTrials)) << ParamName(j);
  }
}

// The check above can tell the counts apart: the bound of the same design with
// every position at the mean count (the same total time) is farther from the
// per-position bound than that tolerance for some parameters, so a bound or a
// simulator that ignored the counts would fail it.
TEST(CrlbSampleCountsTest, MonteCarloToleranceSeparatesTheUniformDesign) {
  const std::vector<int> counts = Cube26Counts();
  Design counted{Cube26Directions(), kGravity, kSigma, 0};
  counted.samples = counts;
  const int mean_count = std::accumulate(counts.begin(), counts.end(), 0) / 26;
  const Design uniform{Cube26Directions(), kGravity, kSigma, mean_count};
  const Crlb a = ComputeCrlb(Method::kNorm, Table1Accelerometer(), counted);
  const Crlb b = ComputeCrlb(Method::kNorm, Table1Accelerometer(), uniform);
  int separated = 0;
  for (int j = 0; j < kNumParams; ++j) {
    if (std::abs(b.std[j] / a.std[j] - 1.0) > 2.0 * kK / std::sqrt(2.0 * kTrials)) {
      ++separated;
    }
  }
  EXPECT_EQ(separated, 6);  // the scale factors and the angles
}

}  // namespace
}  // namespace mpcal::estimators::testing
