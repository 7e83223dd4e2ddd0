// SPDX-License-Identifier: BSD-3-Clause
// MPM / MMPM: the Gauss-Helmert norm solver [Paper, Eqs. (7)-(10)].
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "estimators/base/number_text.h"
#include "estimators/bound/crlb.h"
#include "estimators/solvers/method.h"
#include "sim/generator.h"
#include "tests/estimators/test_designs.h"
#include "tests/estimators/test_util.h"

namespace mpcal::estimators::testing {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTurntableRadps = 30.0 * kDeg;

CalibrationModel Table1Gyroscope() {
  return CalibrationModel::FromParts(Eigen::Vector3d::Constant(3e-4),
                                     Eigen::Vector3d::Constant(0.05 * kDeg),
                                     Eigen::Vector3d::Constant(0.02 * kDeg));
}

std::vector<Eigen::Vector3d> WithoutFaces() {  // edges + corners: the T = I start
  const auto all = Cube26Directions();
  return {all.begin() + 6, all.end()};
}

// Exact data: the solution is the truth up to rounding of readings ~K, amplified
// by the scaled condition of the normal matrix (~1e2): 1e-12 relative to the
// parameter's scale (1 for SF and th, K for b) is a wide bound.
Estimate ExpectRecovers(const CalibrationModel& truth,
                        const std::vector<Eigen::Vector3d>& dirs, double K) {
  const auto obs = NoiseFreeObservations(truth, dirs, K);
  const Estimate e = SolveGaussHelmertNorm(obs, K);
  EXPECT_TRUE(e.ok()) << e.message;
  EXPECT_GT(truth.theta_rad().cwiseAbs().minCoeff(), 1e-5);  // th != 0 to recover
  for (int j = 0; j < kNumParams; ++j) {
    const double scale = (j >= kBiasX && j <= kBiasZ) ? K : 1.0;
    EXPECT_NEAR(e.xi[j], truth.xi()[j], 1e-12 * scale) << ParamName(j);
  }
  return e;
}

// The noisy trials of a sensor on `positions`: white noise `sigma`, reference K,
// 4100 samples a position (the paper's).
sim::Generator WhiteNoiseGenerator(const CalibrationModel& truth, double sigma, double K,
                                   sim::PositionSet positions) {
  sim::GeneratorOptions options;
  options.truth = {truth, {.white_sigma = sigma}};
  options.positions = std::move(positions);
  options.reference = K;
  options.samples_per_position = 4100;
  return sim::Generator(options);
}

// With the six faces the start (SPM formulas, th from the faces' cross-axis
// readings) is exact at exact data: one step, of rounding size (a few u K relative
// to K, amplified by the scaled condition; 1e-13 is wide).
void ExpectRecoversFromTheFaceStart(const CalibrationModel& truth, double K) {
  const Estimate e = ExpectRecovers(truth, Cube26Directions(), K);
  EXPECT_EQ(e.iterations, 1);
  EXPECT_LE(e.final_correction, 1e-13);
}

TEST(GaussHelmertNorm, RecoversAccelerometerExactly) {
  ExpectRecoversFromTheFaceStart(Table1Accelerometer(), kGravity);
  ExpectRecoversFromTheFaceStart(LargeErrorAccelerometer(), kGravity);
}

TEST(GaussHelmertNorm, RecoversTurntableGyroscopeExactly) {
  ExpectRecoversFromTheFaceStart(Table1Gyroscope(), kTurntableRadps);
}

// Without the faces the start is T = I, far from the truth: the solver iterates.
TEST(GaussHelmertNorm, RecoversWithoutTheSixFaces) {
  const Estimate e = ExpectRecovers(LargeErrorAccelerometer(), WithoutFaces(), kGravity);
  EXPECT_GE(e.iterations, 3);
}

// At the truth the returned covariance is the inverse GH normal matrix, which the
// CRLB module computes independently; they agree to rounding of a 9 x 9 inverse.
TEST(GaussHelmertNorm, CovarianceIsTheBoundAtTheTruth) {
  const CalibrationModel truth = Table1Accelerometer();
  const auto obs =
      NoiseFreeObservations(truth, Cube26Directions(), kGravity, 0.046, 4100);
  const Estimate e = SolveGaussHelmertNorm(obs, kGravity);
  ASSERT_TRUE(e.ok());
  const Design design{Cube26Directions(), kGravity, 0.046, 4100};
  const Crlb bound = ComputeCrlb(Method::kNorm, truth, design);
  for (int j = 0; j < kNumParams; ++j) {
    EXPECT_NEAR(std::sqrt(e.covariance(j, j)), bound.std[j], 1e-8 * bound.std[j]);
  }
}

// A one-sided set (a 60 deg cap about +z): the mean reading is ~0.75 K off the
// bias, a start the iteration diverged from; the sphere-fit start recovers it.
TEST(GaussHelmertNorm, RecoversFromAOneSidedSet) {
  ExpectRecovers(LargeErrorAccelerometer(), sim::MakePositionSet("cap:20:60").directions,
                 kGravity);
}

TEST(GaussHelmertNorm, TooFewPositionsIsInvalid) {
  const auto obs =
      NoiseFreeObservations(Table1Accelerometer(), FaceDirections(), kGravity);
  const Estimate e = SolveGaussHelmertNorm(obs, kGravity);
  EXPECT_EQ(e.status, Status::kInvalidInput);
  EXPECT_NE(e.message.find("at least 10"), std::string::npos) << e.message;
}

TEST(GaussHelmertNorm, NonFiniteReadingIsInvalid) {
  auto obs = NoiseFreeObservations(Table1Accelerometer(), Cube26Directions(), kGravity);
  obs[7].mean.z() = std::numeric_limits<double>::infinity();
  const Estimate e = SolveGaussHelmertNorm(obs, kGravity);
  EXPECT_EQ(e.status, Status::kInvalidInput);
  EXPECT_NE(e.message.find("position 7"), std::string::npos) << e.message;
}

TEST(GaussHelmertNorm, NonPositiveReferenceIsInvalid) {
  const auto obs =
      NoiseFreeObservations(Table1Accelerometer(), Cube26Directions(), kGravity);
  for (double K : {0.0, -kGravity, std::numeric_limits<double>::quiet_NaN()}) {
    const Estimate e = SolveGaussHelmertNorm(obs, K);
    EXPECT_EQ(e.status, Status::kInvalidInput);
    EXPECT_NE(e.message.find("reference magnitude"), std::string::npos) << e.message;
  }
}

TEST(GaussHelmertNorm, CoplanarDirectionsAreSingular) {
  const auto obs =
      NoiseFreeObservations(Table1Accelerometer(), EquatorDirections(16), kGravity);
  const Estimate e = SolveGaussHelmertNorm(obs, kGravity);
  EXPECT_EQ(e.status, Status::kSingularDesign) << e.message;
  EXPECT_TRUE(e.xi.allFinite());
  EXPECT_TRUE(e.covariance.allFinite());
}

// Monte Carlo: M trials of the Table 1 accelerometer design (sigma 4.7 mg, 4100
// samples, aggregate noise). For each parameter, with s the CRLB std:
//  - mean error within k s / sqrt(M);
//  - RMS within k s / sqrt(2M) of s (the RMS of M normal errors has relative sd
//    1/sqrt(2M)); the estimator's bias and excess variance are O(sigma^2/K^2) ~ 1e-7.
// k = 4.5: two-sided p ~ 7e-6 per check, 18 checks. Seed fixed, not tuned.
TEST(GaussHelmertNorm, MonteCarloSpreadMatchesTheCramerRaoBound) {
  constexpr int kTrials = 400;
  constexpr double kK = 4.5;
  const CalibrationModel truth = Table1Accelerometer();
  const double sigma = 4.7e-3 * kGravity;
  const sim::PositionSet cube26 = sim::MakePositionSet("cube26");
  const sim::Generator generator = WhiteNoiseGenerator(truth, sigma, kGravity, cube26);
  const Crlb bound =
      ComputeCrlb(Method::kNorm, truth, {cube26.directions, kGravity, sigma, 4100});
  std::vector<StaticObservation> obs(26);
  sim::GeneratorWorkspace workspace;
  ParamVector sum = ParamVector::Zero(), sum_sq = ParamVector::Zero();
  for (int t = 0; t < kTrials; ++t) {
    generator.Generate(/*seed=*/1, t, obs, workspace);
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

// Scale of parameter j in the convergence test: K for the biases, 1 otherwise.
double ParamScale(int j, double K) { return (j >= kBiasX && j <= kBiasZ) ? K : 1.0; }

double ScaledDistance(const ParamVector& a, const ParamVector& b, double K) {
  double d = 0.0;
  for (int j = 0; j < kNumParams; ++j) {
    d = std::max(d, std::abs(a[j] - b[j]) / ParamScale(j, K));
  }
  return d;
}

// The start on the six faces, written from Eq. (4) for data whose first six
// positions are +x -x +y -y +z -z (Cube26Directions): b_i = (l_i+ + l_i-) / 2,
// SF_i = (l_i+ - l_i-) / (2K) - 1 [Paper, SPM], and the angles from the cross-axis
// readings, th_yz = -(l_y(+x) - l_y(-x)) / (2K), th_zy = (l_z(+x) - l_z(-x)) / (2K),
// th_zx = -(l_z(+y) - l_z(-y)) / (2K).
ParamVector FaceStart(const std::vector<StaticObservation>& obs, double K) {
  ParamVector xi = ParamVector::Zero();
  for (int axis = 0; axis < 3; ++axis) {
    const double lp = obs[2 * axis].mean[axis], lm = obs[2 * axis + 1].mean[axis];
    xi[kBiasX + axis] = 0.5 * (lp + lm);
    xi[kSfX + axis] = (lp - lm) / (2.0 * K) - 1.0;
  }
  xi[kThetaYz] = -(obs[0].mean.y() - obs[1].mean.y()) / (2.0 * K);
  xi[kThetaZy] = (obs[0].mean.z() - obs[1].mean.z()) / (2.0 * K);
  xi[kThetaZx] = -(obs[2].mean.z() - obs[3].mean.z()) / (2.0 * K);
  return xi;
}

// One step of (7)-(9) from xi0 with L = l, written independently of the solver:
// LinearizeNormCondition per position, the full normal matrix, Eigen's LDLT.
ParamVector OneStep(const std::vector<StaticObservation>& obs, const ParamVector& xi0,
                    double K) {
  const CalibrationModel model(xi0);
  ParamMatrix normal = ParamMatrix::Zero();
  ParamVector rhs = ParamVector::Zero();
  for (const StaticObservation& o : obs) {
    const NormCondition c = LinearizeNormCondition(model, o.mean, K);
    const double M = o.MeanVariance() * c.B.squaredNorm();
    normal += c.A.transpose() * c.A / M;
    rhs += c.A.transpose() * c.F / M;  // w = F at L = l (8)
  }
  return xi0 - Eigen::LDLT<ParamMatrix>(normal).solve(rhs);  // (9)
}

// Two computations of the same step differ by rounding only: of F = |x|^2 - K^2
// (~4 u K^2 with u = 2^-53, i.e. ~4 u in the scaled units) and of A, B and the sums
// over 26 positions (a few u relative each), amplified by the scaled condition of
// the normal matrix (~3 for cube26 at the face start): below ~26 x 4 u x 3 ~ 4e-14
// of the parameter's scale, so 1e-13 (7e-18 seen).
void ExpectIsOneStep(const Estimate& e, const std::vector<StaticObservation>& obs,
                     double K) {
  const ParamVector xi0 = FaceStart(obs, K);
  const ParamVector xi1 = OneStep(obs, xi0, K);
  for (int j = 0; j < kNumParams; ++j) {
    EXPECT_NEAR(e.xi[j], xi1[j], 1e-13 * ParamScale(j, K)) << ParamName(j);
  }
  EXPECT_EQ(e.iterations, 1);
  EXPECT_NEAR(e.final_correction, ScaledDistance(xi1, xi0, K), 1e-13);
}

// Every failure keeps what was estimated and where the iteration stopped.
void ExpectFailureKeepsItsState(const Estimate& e, Status status) {
  EXPECT_EQ(e.status, status) << e.message;
  EXPECT_FALSE(e.ok());
  EXPECT_TRUE(e.estimated.all());
  EXPECT_TRUE(e.xi.allFinite());
  EXPECT_NE(e.xi, ParamVector::Zero());
  EXPECT_GT(e.final_correction, 0.0);
  EXPECT_TRUE(std::isfinite(e.final_correction));
}

// max_iterations = 1 from the face start, which is not the answer (one edge reads
// 1 % long): the estimate is the first iterate, closer to the answer than the start.
TEST(GaussHelmertNorm, IterationCapKeepsTheLastIterate) {
  const auto obs = Cube26WithOneEdgeOff(LargeErrorAccelerometer(), kGravity);
  const Estimate answer = SolveGaussHelmertNorm(obs, kGravity);
  ASSERT_TRUE(answer.ok()) << answer.message;
  const Estimate e = SolveGaussHelmertNorm(obs, kGravity, {.max_iterations = 1});
  ExpectFailureKeepsItsState(e, Status::kMaxIterations);
  ExpectIsOneStep(e, obs, kGravity);
  EXPECT_GT(e.final_correction, GaussHelmertOptions{}.step_tolerance);
  const ParamVector xi0 = FaceStart(obs, kGravity);
  ASSERT_GT(ScaledDistance(xi0, answer.xi, kGravity), 1e-4);  // not the answer
  EXPECT_LT(ScaledDistance(e.xi, answer.xi, kGravity),
            ScaledDistance(xi0, answer.xi, kGravity));
  EXPECT_NE(e.message.find("did not converge in 1 iteration ("), std::string::npos)
      << e.message;
}

// A start that is off in one bias only (both x faces read 0.01 K high; th = 0, so
// SF and th start at their least-squares values but for this): the first step is
// mostly b_x, and the final correction is that step divided by K (~0.008), not the
// step in m/s^2 (~0.075).
TEST(GaussHelmertNorm, FinalCorrectionScalesTheBiasStepByK) {
  const CalibrationModel truth = CalibrationModel::FromParts(
      Eigen::Vector3d::Constant(5e-4), Eigen::Vector3d::Constant(0.02),
      Eigen::Vector3d::Zero());
  auto obs = NoiseFreeObservations(truth, Cube26Directions(), kGravity);
  obs[0].mean.x() += 0.01 * kGravity;
  obs[1].mean.x() += 0.01 * kGravity;
  const Estimate e = SolveGaussHelmertNorm(obs, kGravity, {.max_iterations = 1});
  ExpectFailureKeepsItsState(e, Status::kMaxIterations);
  ExpectIsOneStep(e, obs, kGravity);
  const ParamVector step = e.xi - FaceStart(obs, kGravity);
  EXPECT_NEAR(e.final_correction, std::abs(step[kBiasX]) / kGravity, 1e-13);
  EXPECT_GT(e.final_correction, 1e-3);
}

// A second step gets closer still, and the message counts both.
TEST(GaussHelmertNorm, IterationCapCountsEveryStep) {
  const auto obs = Cube26WithOneEdgeOff(LargeErrorAccelerometer(), kGravity);
  const Estimate answer = SolveGaussHelmertNorm(obs, kGravity);
  const Estimate one = SolveGaussHelmertNorm(obs, kGravity, {.max_iterations = 1});
  const Estimate two = SolveGaussHelmertNorm(obs, kGravity, {.max_iterations = 2});
  ASSERT_TRUE(answer.ok()) << answer.message;
  ASSERT_GE(answer.iterations, 3);  // the cap of 2 stops it
  ExpectFailureKeepsItsState(two, Status::kMaxIterations);
  EXPECT_EQ(two.iterations, 2);
  EXPECT_LT(ScaledDistance(two.xi, answer.xi, kGravity),
            ScaledDistance(one.xi, answer.xi, kGravity));
  EXPECT_NE(two.message.find("did not converge in 2 iterations"), std::string::npos)
      << two.message;
}

// The convergence test that spares the confirming iteration (gauss_helmert.h): on
// 50 noisy Table 1 trials it stops after two steps, and the answer is within the
// tolerance of the one an iteration run to rounding gives (step_tolerance 1e-15,
// whose confirming step is itself rounding).
TEST(GaussHelmertNorm, EstimatedRemainingErrorIsWithinTheTolerance) {
  for (int t = 0; t < 50; ++t) {
    const auto obs = NoisyTable1Trial(11, static_cast<std::uint64_t>(t));
    const Estimate fast = SolveGaussHelmertNorm(obs, kGravity);
    const Estimate tight =
        SolveGaussHelmertNorm(obs, kGravity, {.step_tolerance = 1e-15});
    ASSERT_TRUE(fast.ok() && tight.ok()) << fast.message << tight.message;
    EXPECT_EQ(fast.iterations, 2) << "trial " << t;
    EXPECT_GT(tight.iterations, fast.iterations) << "trial " << t;
    EXPECT_LE(ScaledDistance(fast.xi, tight.xi, kGravity), 1e-10) << "trial " << t;
  }
}

// A limit of 0.01 on |SF| with a 5 % scale error: the first iterate leaves it.
TEST(GaussHelmertNorm, IterateBeyondTheLimitDiverges) {
  const auto obs = Cube26WithOneEdgeOff(LargeErrorAccelerometer(), kGravity);
  const Estimate e =
      SolveGaussHelmertNorm(obs, kGravity, {.max_abs_scale_or_angle = 0.01});
  ExpectFailureKeepsItsState(e, Status::kDiverged);
  ExpectIsOneStep(e, obs, kGravity);
  EXPECT_NE(e.message.find("diverged at iteration 1"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("0.01"), std::string::npos) << e.message;
}

// Readings of a sensor with a 60 % scale error (beyond the default 0.5): the
// iterate follows the readings out of the small-error model.
TEST(GaussHelmertNorm, ReadingsBeyondTheSmallErrorModelDiverge) {
  const CalibrationModel truth =
      CalibrationModel::FromParts(Eigen::Vector3d(0.6, 0.0, 0.0), Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d(0.01, 0.0, 0.0));
  const auto obs = NoiseFreeObservations(truth, Cube26Directions(), kGravity);
  const Estimate e = SolveGaussHelmertNorm(obs, kGravity);
  ExpectFailureKeepsItsState(e, Status::kDiverged);
  EXPECT_GE(e.iterations, 1);
  EXPECT_GT(std::abs(e.xi[kSfX]), GaussHelmertOptions{}.max_abs_scale_or_angle);
  EXPECT_NE(e.message.find("diverged at iteration"), std::string::npos) << e.message;
}

TEST(GaussHelmertNorm, SingularDesignSaysWhatItEstimated) {
  const auto obs =
      NoiseFreeObservations(Table1Accelerometer(), EquatorDirections(16), kGravity);
  const Estimate e = SolveGaussHelmertNorm(obs, kGravity);
  EXPECT_EQ(e.status, Status::kSingularDesign);
  EXPECT_TRUE(e.estimated.all());
  EXPECT_FALSE(e.message.empty());
}

// The six faces listed twice: the bound calls the angles unobservable, but noise
// makes the normal matrix numerically regular at an iterate, and about 1 % of the
// fits used to stop there "converged" with SF errors of thousands of bound sigmas.
// A fit is converged only where it determines its scale factors and angles, so
// here every converged fit would have to be within 6 bound sigmas of the truth in
// the parameters the bound does determine (a normal error beyond 6 sigma: p ~ 2e-9
// per check), and the fits that stop where the data say nothing are singular, with
// the parameter named. 4000 trials, seed fixed, not tuned.
TEST(GaussHelmertNorm, AStopWhereThePositionsSayNothingIsNotConvergence) {
  constexpr int kTrials = 4000;
  const CalibrationModel truth = Table1Accelerometer();
  const double sigma = 4.7e-3 * kGravity;
  std::vector<Eigen::Vector3d> twice = FaceDirections();
  for (const Eigen::Vector3d& u : FaceDirections()) twice.push_back(u);
  const sim::Generator generator =
      WhiteNoiseGenerator(truth, sigma, kGravity, sim::MakePositionSet(twice));
  const Crlb bound = ComputeCrlb(Method::kNorm, truth, {twice, kGravity, sigma, 4100});
  ASSERT_FALSE(bound.observable[kThetaYz]) << "the design is meant to be degenerate";
  ASSERT_TRUE(bound.observable[kSfX]);
  std::vector<StaticObservation> obs(twice.size());
  sim::GeneratorWorkspace workspace;
  int singular = 0;
  for (int t = 0; t < kTrials; ++t) {
    generator.Generate(/*seed=*/3, t, obs, workspace);
    const Estimate e = SolveGaussHelmertNorm(obs, kGravity);
    if (e.status == Status::kSingularDesign) {
      ++singular;
      EXPECT_NE(e.message.find("do not determine"), std::string::npos) << e.message;
    }
    if (!e.ok()) continue;
    for (int j = 0; j < kNumParams; ++j) {
      if (!bound.observable[static_cast<std::size_t>(j)]) continue;
      EXPECT_LE(std::abs(e.xi[j] - truth.xi()[j]), 6.0 * bound.std[j])
          << "trial " << t << ' ' << ParamName(j);
    }
  }
  EXPECT_GT(singular, 0) << "no fit reached the stationary points this test is about";
}

// kVariances against kFull on `trials` noisy trials of a sensor on `directions`, by
// the diagonal weight and, when given, by a full one; the fits that stopped singular.
int CompareVariancesOnly(const CalibrationModel& truth, double sigma, double K,
                         const std::vector<Eigen::Vector3d>& directions, int trials,
                         const PositionCovariance* weight) {
  const GaussHelmertOptions variances{.covariance = CovarianceOutput::kVariances};
  const sim::Generator generator =
      WhiteNoiseGenerator(truth, sigma, K, sim::MakePositionSet(directions));
  std::vector<StaticObservation> obs(directions.size());
  sim::GeneratorWorkspace workspace;
  int singular = 0;
  for (int t = 0; t < trials; ++t) {
    generator.Generate(/*seed=*/3, t, obs, workspace);
    const std::string what = "trial " + std::to_string(t);
    const Estimate full = SolveGaussHelmertNorm(obs, K);
    singular += full.status == Status::kSingularDesign ? 1 : 0;
    ExpectVariancesOnlyAsFull(full, SolveGaussHelmertNorm(obs, K, variances), what);
    if (weight == nullptr) continue;
    ExpectVariancesOnlyAsFull(SolveGaussHelmertNorm(obs, K, *weight),
                              SolveGaussHelmertNorm(obs, K, *weight, variances),
                              what + ", full weight");
  }
  return singular;
}

// The Table 1 accelerometer and gyroscope on cube26 (the gyroscope's 0.6 deg/s noise
// on a 30 deg/s turntable), by the diagonal and a full weight, and the six faces
// listed twice, where some fits stop singular
// (AStopWhereThePositionsSayNothingIsNotConvergence): kVariances changes nothing
// else, converged or not. Seed fixed, not tuned.
TEST(GaussHelmertNorm, VariancesOnlyChangeNothingElse) {
  const PositionCovariance drift = DriftLikeCovariance(26);
  CompareVariancesOnly(Table1Accelerometer(), 4.7e-3 * kGravity, kGravity,
                       Cube26Directions(), 50, &drift);
  CompareVariancesOnly(Table1Gyroscope(), 0.6 * kDeg, kTurntableRadps, Cube26Directions(),
                       50, &drift);
  std::vector<Eigen::Vector3d> twice = FaceDirections();
  for (const Eigen::Vector3d& u : FaceDirections()) twice.push_back(u);
  EXPECT_GT(CompareVariancesOnly(Table1Accelerometer(), 4.7e-3 * kGravity, kGravity,
                                 twice, 1000, nullptr),
            0)
      << "no fit stopped singular: the test does not cover it";
}

// Each field's bad values throw, naming the field and the value.
TEST(ValidateGaussHelmertOptions, RejectsEveryBadField) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const auto expect_rejected = [](const GaussHelmertOptions& o, const std::string& field,
                                  double value) {
    ExpectInvalidArgument([&] { ValidateGaussHelmertOptions(o); },
                          "GaussHelmertOptions." + field + " = " + NumberText(value));
  };
  for (const int bad : {0, -1, std::numeric_limits<int>::min()}) {
    expect_rejected({.max_iterations = bad}, "max_iterations", bad);
  }
  for (const double bad : {0.0, -1e-10, kNaN, kInf, -kInf}) {
    expect_rejected({.step_tolerance = bad}, "step_tolerance", bad);
    expect_rejected({.max_abs_scale_or_angle = bad}, "max_abs_scale_or_angle", bad);
  }
  for (const int bad : {-1, 2, 7}) {
    expect_rejected({.covariance = static_cast<CovarianceOutput>(bad)}, "covariance",
                    bad);
  }
}

TEST(ValidateGaussHelmertOptions, AcceptsTheDefaultsAndTheEdgesOfEachRange) {
  EXPECT_NO_THROW(ValidateGaussHelmertOptions({}));
  EXPECT_NO_THROW(ValidateGaussHelmertOptions({.max_iterations = 1}));
  EXPECT_NO_THROW(ValidateGaussHelmertOptions(
      {.step_tolerance = std::numeric_limits<double>::denorm_min()}));
  EXPECT_NO_THROW(ValidateGaussHelmertOptions(
      {.max_abs_scale_or_angle = std::numeric_limits<double>::max()}));
  EXPECT_NO_THROW(
      ValidateGaussHelmertOptions({.covariance = CovarianceOutput::kVariances}));
}

// The solver validates before it looks at the data.
TEST(GaussHelmertNorm, BadOptionsThrow) {
  const auto obs =
      NoiseFreeObservations(Table1Accelerometer(), Cube26Directions(), kGravity);
  ExpectInvalidArgument(
      [&] { SolveGaussHelmertNorm(obs, kGravity, {.max_iterations = 0}); },
      "GaussHelmertOptions.max_iterations");
  ExpectInvalidArgument(
      [&] {
        SolveGaussHelmertNorm(
            obs, kGravity, {.step_tolerance = std::numeric_limits<double>::quiet_NaN()});
      },
      "GaussHelmertOptions.step_tolerance");
  ExpectInvalidArgument(
      [&] { SolveGaussHelmertNorm({}, -1.0, {.max_abs_scale_or_angle = -1.0}); },
      "GaussHelmertOptions.max_abs_scale_or_angle");
}

}  // namespace
}  // namespace mpcal::estimators::testing
