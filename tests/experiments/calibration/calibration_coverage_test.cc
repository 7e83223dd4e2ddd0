// SPDX-License-Identifier: BSD-3-Clause
// Coverage of `mpcal calibrate` on `mpcal simulate-log`: over 200 fixed seeds, how
// often the 95 % interval calibration.json implies, estimate +- 1.96 sigma, holds
// the truth, for each of the nine parameters (twelve for the gyroscope by
// integration, below).
//
// The reported standard deviation is max(1, sigma0) times the bound sd_0
// (log_calibration.h), sigma0^2 = Omega / r ~ chi^2_r / r with r = n - 9 the
// redundancy of the n intervals, independent of the estimate (to first order in the
// noise). With Z = (estimate - truth) / sd_0 ~ N(0, 1) the interval covers with
//   p(r) = E[2 Phi(1.96 max(1, sigma0)) - 1]
//        = 0.95 P(chi^2_r <= r) + int_r^inf (2 Phi(1.96 sqrt(q / r)) - 1) f_r(q) dq
// (f_r the chi^2_r density; Gauss-Kronrod quadrature), above 0.95: r = 11 gives
// 0.961. The count k of covering seeds is a sum of independent Bernoulli(p_s), mean
// m = sum p_s, variance v = sum p_s (1 - p_s); the test asserts |k - m| <= 4
// sqrt(v), a 6e-5 two-sided chance per parameter by the normal approximation of the
// binomial, ~1e-3 for the 18 checks, when the reported deviations are right. The
// threshold chosen as the smallest sigma0^2 of several makes sigma0 a little small,
// which the max(1, .) mostly absorbs.
#include <gtest/gtest.h>

#include <array>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

#include "estimators/base/units.h"
#include "estimators/model/mounting_rotation.h"
#include "estimators/model/so3.h"
#include "experiments/calibration/calibration_file.h"
#include "experiments/commands/simulate_log_command.h"
#include "experiments/logs/imucal_sections.h"
#include "tests/experiments/calibration/simulated_calibration.h"

namespace mpcal::experiments::testing {
namespace {

constexpr int kSeeds = 200;
constexpr std::uint64_t kFirstSeed = 1000;
constexpr double kZ95 = 1.96;
constexpr double kToleranceSd = 4.0;

struct CoverageCount {
  std::array<int, estimators::kNumParams> covered{};
  double mean = 0.0;      // m = sum p_s
  double variance = 0.0;  // v = sum p_s (1 - p_s)
};

// p(r) of the header.
double ReportedCoverage(int redundancy) {
  const double r = redundancy;
  const boost::math::chi_squared chi2(r);
  const boost::math::normal normal;
  const auto covers = [&](double q) {
    const double z = kZ95 * std::sqrt(q / r);
    return (1.0 - 2.0 * boost::math::cdf(boost::math::complement(normal, z))) *
           boost::math::pdf(chi2, q);
  };
  const double inflated = boost::math::quadrature::gauss_kronrod<double, 61>::integrate(
      covers, r, std::numeric_limits<double>::infinity());
  const double at_bound =
      1.0 - 2.0 * boost::math::cdf(boost::math::complement(normal, kZ95));
  return at_bound * boost::math::cdf(chi2, r) + inflated;
}

void Count(const ReportedCalibration& r, const estimators::ParamVector& truth,
           int redundancy, CoverageCount& c) {
  for (int j = 0; j < estimators::kNumParams; ++j) {
    if (std::abs(r.parameters[j] - truth[j]) <= kZ95 * r.standard_deviation[j]) {
      ++c.covered[static_cast<std::size_t>(j)];
    }
  }
  const double p = ReportedCoverage(redundancy);
  c.mean += p;
  c.variance += p * (1.0 - p);
}

// Calibrates series[series_index] of every seed's log (each with one interval per
// dwell, `dwells`) and counts the coverage.
CoverageCount Coverage(const StudyConfig& study, const CalibrationRequest& request,
                       std::size_t series_index, const std::string& sensor,
                       std::size_t dwells) {
  CoverageCount c;
  for (int s = 0; s < kSeeds; ++s) {
    const SimulatedRecording rec = SimulateRecording(study, kFirstSeed + s);
    const CalibrationResult result =
        CalibrateLog(rec.log.t, rec.log.series[series_index], request, "imu.csv");
    EXPECT_EQ(result.used.size(), dwells) << "seed " << kFirstSeed + s;
    const int redundancy = static_cast<int>(result.used.size()) - estimators::kNumParams;
    Count(Reported(result), TrueParameters(rec.truth, sensor), redundancy, c);
  }
  return c;
}

void ExpectBinomialCoverage(const CoverageCount& c) {
  const double tolerance = kToleranceSd * std::sqrt(c.variance);
  for (int j = 0; j < estimators::kNumParams; ++j) {
    EXPECT_NEAR(c.covered[static_cast<std::size_t>(j)], c.mean, tolerance)
        << estimators::ParamName(j) << ": covered in "
        << c.covered[static_cast<std::size_t>(j)] << " of " << kSeeds << " seeds";
  }
}

// log_handheld.yaml's accelerometer (MPM, raw counts, the hand's wobble and twist,
// +-10 % jitter) at 20 poses of 4 s after 35 s static: 20 intervals, r = 11.
TEST(CalibrationCoverage, HandheldAccelerometerMpm) {
  const StudyConfig study = ExampleStudy("log_handheld.yaml", kShortHandheld);
  ExpectBinomialCoverage(
      Coverage(study, AccelerometerCountsRequest(), 0, "accelerometer", 20));
}

// The same under a strong rate random walk (0.3 mg/sqrt(s): ~3 mg over the log,
// against 0.1 mg of white noise in a 4 s mean), fitted with --weighting full: the
// walk measured in the initial 35 s (drift_weight.h), the reported sd from the
// full-weight fit's bound and sigma0. (The diagonal fit is overconfident under such
// a walk: `mpcal calibrate` of log_handheld.yaml with it covered 50 % of the nine
// parameters' intervals over 40 seeds, the full weight 97 %.) The full weight's
// intervals hold the coverage p(r) above, within the same binomial tolerance (the
// walk's estimate from 35 s adds a scatter to sd_0 that p(r) does not model: the
// test checks it is small).
TEST(CalibrationCoverage, HandheldAccelerometerMpmFullWeightUnderRandomWalk) {
  const StudyConfig study = ExampleStudy(
      "log_handheld.yaml",
      {"positions=fibonacci:20", "samples_per_position=400", "log.initial_static_s=35",
       "accelerometer.noise.random_walk_mg_per_sqrt_s=0.3"});
  CalibrationRequest request = AccelerometerCountsRequest();
  request.weighting = FitWeighting::kFull;
  ExpectBinomialCoverage(Coverage(study, request, 0, "accelerometer", 20));
}

// log_turntable.yaml's gyroscope (MMPM at 30 deg/s both ways, raw counts, jitter):
// cube26, two rotations a pose, 52 intervals, r = 43.
TEST(CalibrationCoverage, TurntableGyroscopeMmpm) {
  const StudyConfig study = ExampleStudy("log_turntable.yaml");
  ExpectBinomialCoverage(
      Coverage(study, TurntableGyroscopeCountsRequest(), 1, "gyroscope", 52));
}

// A six-face session with the sensor held 1.97 deg rotated in its fixture
// (log_handheld.yaml's accelerometer, raw counts, the hand's motion between the
// faces, jitter; 4 s a face), calibrated as `calibrate --method mspm
// --mounting-rotation estimate --intervals sections.json` with simulate-log's section
// list: r = 3 * 6 - 12 = 6, and p(r) as above for the nine and the three angles.
TEST(CalibrationCoverage, SixFaceMspmWithTheMountingRotation) {
  const StudyConfig study = ExampleStudy(
      "log_handheld.yaml",
      {"positions=six", "samples_per_position=400", "log.initial_static_s=35",
       "accelerometer.mounting_rotation_deg=[1.2,-1.0,1.2]"});
  CalibrationRequest request = AccelerometerCountsRequest();
  request.method = CalibrationMethod::kMspm;
  request.mounting = estimators::MountingRotation::kEstimate;
  const double p = ReportedCoverage(3 * 6 - estimators::kNumMountedParams);
  std::array<int, estimators::kNumMountedParams> covered{};
  for (int s = 0; s < kSeeds; ++s) {
    const std::uint64_t seed = kFirstSeed + s;
    const SimulatedRecording rec = SimulateRecording(study, seed);
    const std::vector<ImucalSection> sections =
        ParseImucalSections(RestSectionsJson(study, "six.yaml", seed), "sections.json");
    request.user_intervals =
        FaceIntervals(sections, "sections.json", rec.log.t, std::nullopt, "imu.csv");
    request.positions = FaceDirections(sections);
    const CalibrationResult result =
        CalibrateLog(rec.log.t, rec.log.series[0], request, "imu.csv");
    ASSERT_TRUE(result.mounting.has_value()) << "seed " << seed;
    const ReportedCalibration reported = Reported(result);
    const estimators::ParamVector truth = TrueParameters(rec.truth, "accelerometer");
    for (int j = 0; j < estimators::kNumParams; ++j) {
      covered[static_cast<std::size_t>(j)] +=
          std::abs(reported.parameters[j] - truth[j]) <=
          kZ95 * reported.standard_deviation[j];
    }
    const nlohmann::json& true_deg = rec.truth["accelerometer"]["mounting_rotation_deg"];
    for (int a = 0; a < 3; ++a) {
      const double error =
          result.mounting->phi_rad[a] * kDegPerRad - true_deg[a].get<double>();
      const double sd = std::sqrt(result.mounting->covariance(a, a)) * kDegPerRad;
      covered[static_cast<std::size_t>(estimators::kMountingX + a)] +=
          std::abs(error) <= kZ95 * sd;
    }
  }
  const double mean = kSeeds * p;
  const double tolerance = kToleranceSd * std::sqrt(kSeeds * p * (1.0 - p));
  for (int j = 0; j < estimators::kNumMountedParams; ++j) {
    EXPECT_NEAR(covered[static_cast<std::size_t>(j)], mean, tolerance)
        << j << ": covered in " << covered[static_cast<std::size_t>(j)] << " of "
        << kSeeds << " seeds";
  }
}

// The gyroscope by integration (calibrate --sensor imu) on log_imu.yaml made a
// little shorter: 30 poses of 3 s by hand, 2 s moves, 40 s static, raw counts,
// +-10 % jitter. Its reported sd is max(1, sigma0) times the a-priori one, sigma0^2
// of the m whitened residuals (2 per motion, 3 per rest: the default bias source,
// every rest) against the 12 parameters: r = m - 12 = 58 + 90 - 12 = 136, and p(r)
// as above for each of the twelve.
TEST(CalibrationCoverage, HandheldGyroscopeByIntegration) {
  const StudyConfig study =
      ExampleStudy("log_imu.yaml", {"positions=fibonacci:30", "log.initial_static_s=40"});
  std::array<int, estimators::kNumGyroParams> covered{};
  double mean = 0.0, variance = 0.0;
  for (int s = 0; s < kSeeds; ++s) {
    const SimulatedRecording rec = SimulateRecording(study, kFirstSeed + s);
    const ImuCalibrationResult result = CalibrateImuLog(
        rec.log.t, rec.log.series[0], rec.log.series[1], ImuCountsRequest(), "imu.csv");
    EXPECT_EQ(result.gyroscope.poses, 30) << "seed " << kFirstSeed + s;
    const ReportedGyroCalibration reported = ReadReportedGyroscope(
        nlohmann::json::parse(ImuCalibrationJson(result, {}, "")).at("gyroscope"));
    const estimators::GyroParamVector truth = TrueGyroParameters(rec.truth);
    for (int j = 0; j < estimators::kNumGyroParams; ++j) {
      if (std::abs(reported.parameters[j] - truth[j]) <=
          kZ95 * reported.standard_deviation[j]) {
        ++covered[static_cast<std::size_t>(j)];
      }
    }
    const double p = ReportedCoverage(result.gyroscope.estimate.residuals -
                                      estimators::kNumGyroParams);
    mean += p;
    variance += p * (1.0 - p);
  }
  std::printf("expected %.1f of %d seeds covered:", mean, kSeeds);
  for (const int c : covered) std::printf(" %d", c);
  std::printf("\n");
  for (int j = 0; j < estimators::kNumGyroParams; ++j) {
    EXPECT_NEAR(covered[static_cast<std::size_t>(j)], mean,
                kToleranceSd * std::sqrt(variance))
        << estimators::GyroParamName(j) << ": covered in "
        << covered[static_cast<std::size_t>(j)] << " of " << kSeeds << " seeds";
  }
}

// The gyroscope by turns of known angle (calibrate --sensor imu --method mspm
// --intervals sections.json with x_rot, y_rot, z_rot) on a six-face session of
// log_imu.yaml's sensors with the IMU held 1.97 deg rotated in its fixture: raw
// counts, the hand's motion between the faces, +-10 % jitter, a full turn of 4 s
// about each axis. The truth in the fixture's frame is T and R' = R_m R(rho), A = T
// R^T R_m^T (sim/log_generator.h: mounting): rho' = log(exp(phi) exp(rho)). Its
// reported sd is max(1, sigma0) times the bound, sigma0^2 of 3 (6 faces + 3 turns)
// rows against 12 parameters: r = 15, and p(r) as above for each of the twelve.
TEST(CalibrationCoverage, SixFaceGyroscopeByKnownAngles) {
  const StudyConfig study =
      ExampleStudy("log_imu.yaml", {"positions=six", "samples_per_position=400",
                                    "log.initial_static_s=35",
                                    "accelerometer.mounting_rotation_deg=[1.2,-1.0,1.2]",
                                    "log.known_angle_turn_deg=360"});
  CalibrationRequest request = ImuCountsRequest();
  request.method = CalibrationMethod::kMspm;
  request.mounting = estimators::MountingRotation::kEstimate;
  request.gyro_method = GyroMethod::kKnownAngle;
  const double p = ReportedCoverage(3 * (6 + 3) - estimators::kNumGyroParams);
  std::array<int, estimators::kNumGyroParams> covered{};
  double sigma0_squared = 0.0;
  for (int s = 0; s < kSeeds; ++s) {
    const std::uint64_t seed = kFirstSeed + s;
    const SimulatedRecording rec = SimulateRecording(study, seed);
    const std::vector<ImucalSection> sections =
        ParseImucalSections(RestSectionsJson(study, "six.yaml", seed), "sections.json");
    request.user_intervals =
        FaceIntervals(sections, "sections.json", rec.log.t, std::nullopt, "imu.csv");
    request.rotation_intervals =
        RotationIntervals(sections, "sections.json", rec.log.t, std::nullopt, "imu.csv");
    request.positions = FaceDirections(sections);
    const ImuCalibrationResult result = CalibrateImuLog(
        rec.log.t, rec.log.series[0], rec.log.series[1], request, "imu.csv");
    ASSERT_EQ(result.gyroscope.segments.size(), 3u) << "seed " << seed;
    sigma0_squared += result.gyroscope.estimate.variance_factor;
    const ReportedGyroCalibration reported = ReadReportedGyroscope(
        nlohmann::json::parse(ImuCalibrationJson(result, {}, "")).at("gyroscope"));
    estimators::GyroParamVector truth = TrueGyroParameters(rec.truth);
    Eigen::Vector3d phi_deg, rho_deg;
    for (int a = 0; a < 3; ++a) {
      phi_deg[a] = rec.truth["accelerometer"]["mounting_rotation_deg"][a].get<double>();
      rho_deg[a] = rec.truth["gyroscope"]["frame_rotation_deg"][a].get<double>();
    }
    truth.tail<3>() =
        estimators::RotationLog(estimators::RotationExp(phi_deg * kRadPerDeg) *
                                estimators::RotationExp(rho_deg * kRadPerDeg)) *
        kDegPerRad;
    for (int j = 0; j < estimators::kNumGyroParams; ++j) {
      covered[static_cast<std::size_t>(j)] +=
          std::abs(reported.parameters[j] - truth[j]) <=
          kZ95 * reported.standard_deviation[j];
    }
  }
  // sigma0^2 ~ chi^2_15 / 15: the mean of 200 within 4 sd, sqrt(2 / 15 / 200).
  EXPECT_NEAR(sigma0_squared / kSeeds, 1.0, 4.0 * std::sqrt(2.0 / 15.0 / kSeeds));
  const double mean = kSeeds * p;
  std::printf("mean sigma0^2 %.3f; expected %.1f of %d seeds covered:",
              sigma0_squared / kSeeds, mean, kSeeds);
  for (const int c : covered) std::printf(" %d", c);
  std::printf("\n");
  const double tolerance = kToleranceSd * std::sqrt(kSeeds * p * (1.0 - p));
  for (int j = 0; j < estimators::kNumGyroParams; ++j) {
    EXPECT_NEAR(covered[static_cast<std::size_t>(j)], mean, tolerance)
        << estimators::GyroParamName(j) << ": covered in "
        << covered[static_cast<std::size_t>(j)] << " of " << kSeeds << " seeds";
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
