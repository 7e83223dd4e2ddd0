// SPDX-License-Identifier: BSD-3-Clause
// Which gyroscope bias source the imu calibration defaults to, by measurement: short
// handheld logs (sim/log_generator.h) that each carry one misfit the integration fit
// does not model, calibrated with the bias fixed to the initial rest and with every
// rest as an observation of zero rate, then the corrected gyroscope's mean checked
// in every rest (gyro_rests.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "estimators/gyro/integration_data.h"
#include "estimators/solvers/method.h"
#include "experiments/calibration/gyro_rests.h"
#include "sim/log_generator.h"
#include "tests/experiments/calibration/short_handheld_log.h"

namespace mpcal::experiments {
namespace {

using estimators::GyroBiasSource;

struct Misfit {
  std::string name;
  sim::LogOptions log;
};

// Each misfit alone, at a size a lab log shows: a bias that wanders (Gauss-Markov,
// 0.01 deg/s over 60 s), the Earth's rate at 48 deg, the gyro's stream 50 ms (five
// samples) late, a full scale of 150 deg/s that the faster moves reach.
std::vector<Misfit> Misfits() {
  std::vector<Misfit> m(5, {"", ShortHandheldLog(12)});
  m[0].name = "none";
  m[1].name = "bias drift";
  m[1].log.gyroscope.noise.bias_instability_sigma = DegToRad(0.01);
  m[1].log.gyroscope.noise.bias_instability_tau_s = 60.0;
  m[2].name = "earth rate";
  m[2].log.misfits.latitude_rad = DegToRad(48.0);
  m[3].name = "time offset";
  m[3].log.misfits.gyroscope_time_offset_s = -0.05;
  m[4].name = "clipping";
  m[4].log.misfits.gyroscope_full_scale_radps = DegToRad(150.0);
  return m;
}

ShortLogFit Fit(const sim::LogOptions& log, std::uint64_t seed, GyroBiasSource bias) {
  return FitShortLog(log, seed, {.bias = bias, .solver = {}});
}

estimators::GyroParamVector Truth(const sim::LogOptions& log) {
  return estimators::GyroFrameModel(log.gyroscope.model, log.gyroscope_rotation_rad).xi();
}

struct Outcome {
  int rests = 0, reading_zero = 0;
  double bias_error_rms_dps = 0.0;  // |b - b_true| over the seeds and axes
  double sigma0 = 0.0;              // the largest over the seeds
};

Outcome Measure(const sim::LogOptions& log, GyroBiasSource bias, int seeds) {
  Outcome out;
  double squares = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const ShortLogFit fit = Fit(log, 1000 + seed, bias);
    const std::vector<GyroRestTimes> times(fit.data.poses.size());
    for (const GyroRest& r :
         CheckGyroRests(fit.data, times, fit.estimate.xi, fit.covariance, bias)) {
      ++out.rests;
      out.reading_zero += r.reads_zero ? 1 : 0;
    }
    const Eigen::Vector3d e =
        (fit.estimate.xi - Truth(log)).segment<3>(estimators::kBiasX);
    squares += e.squaredNorm() / 3.0;
    out.sigma0 = std::max(out.sigma0, std::sqrt(fit.estimate.variance_factor));
  }
  out.bias_error_rms_dps = RadToDeg(std::sqrt(squares / seeds));
  return out;
}

// Measured (10 seeds, 12 rests each; rests reading zero, bias RMS in deg/s):
//
//   misfit        initial-rest           all-rests
//   none          120/120  0.0019        120/120  0.0011
//   bias drift    106/120  0.0093        116/120  0.0073
//   earth rate    117/120  0.0032        119/120  0.0013
//   time offset   120/120  0.0019        120/120  0.0013
//   clipping      120/120  0.0019        120/120  0.0016   (sigma0 up to 21, 11)
//
// Every rest an observation of zero rate is as good or better on each: it averages
// N_total = 5600 samples instead of the initial rest's 2300 (RMS ratio
// sqrt(2300 / 5600) = 0.64 under white noise alone), it follows a drifting bias to
// the middle of the rests instead of the first, and the Earth's rate, whose
// projection differs from pose to pose, averages instead of staying at the first
// pose's. The S7 moves start and end with a rate flat to third order, so even 50 ms of
// offset moves little rate across a rest's edge; the motions' pull on a joint bias
// (the misfit the old soft first-rest row let through) is held by the rests' weight.
//
// Asserted: all-rests reads zero in at least as many rests as initial-rest and has
// the smaller bias RMS, on every misfit (the RMS over 30 errors has a relative sd of
// 1 / sqrt(60) = 13 %, so the expected 0.64 is ~3 sd below 1); and where nothing
// wanders (all but the drift) at most 5 of its 120 rests off zero: under white
// noise a rest fails (REST) with probability <= 1 - 0.9973^3 = 0.8 % (its sd is an
// upper bound), 0.97 expected, and P(>= 6 | Poisson 0.97) = 6e-4.
TEST(GyroBiasSource, AllRestsReadsZeroAtLeastAsOftenOnEachMisfit) {
  constexpr int kSeeds = 10;
  for (const Misfit& m : Misfits()) {
    const Outcome initial = Measure(m.log, GyroBiasSource::kInitialRest, kSeeds);
    const Outcome all = Measure(m.log, GyroBiasSource::kAllRests, kSeeds);
    std::printf(
        "%-12s initial-rest %3d/%3d %.4g deg/s (sigma0 <= %.3g), all-rests "
        "%3d/%3d %.4g deg/s (sigma0 <= %.3g)\n",
        m.name.c_str(), initial.reading_zero, initial.rests, initial.bias_error_rms_dps,
        initial.sigma0, all.reading_zero, all.rests, all.bias_error_rms_dps, all.sigma0);
    EXPECT_GE(all.reading_zero, initial.reading_zero) << m.name;
    EXPECT_LT(all.bias_error_rms_dps, initial.bias_error_rms_dps) << m.name;
    if (m.name != "bias drift") {
      EXPECT_GE(all.reading_zero, all.rests - 5) << m.name;
    }
  }
}

// The reported covariance covers the truth, for both sources: on the clean log, each
// of the 12 parameters inside its 95 % interval (1.96 sd) in 200 seeds. Binomial
// (200, 0.95): 190 expected, sd 3.1; 4 sd gives [178, 200]. max(1, sigma0^2) can
// only widen the interval. Initial rest checks (FIX) of gyro_integration.h, all rests
// the bound.
TEST(GyroBiasSource, ReportedCovarianceCoversTheTruthForBothSources) {
  constexpr int kSeeds = 200;
  const sim::LogOptions log = ShortHandheldLog(12);
  const estimators::GyroParamVector truth = Truth(log);
  for (const GyroBiasSource bias :
       {GyroBiasSource::kInitialRest, GyroBiasSource::kAllRests}) {
    Eigen::Matrix<int, estimators::kNumGyroParams, 1> inside =
        Eigen::Matrix<int, estimators::kNumGyroParams, 1>::Zero();
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const ShortLogFit fit = Fit(log, 5000 + seed, bias);
      for (int j = 0; j < estimators::kNumGyroParams; ++j) {
        const double z =
            (fit.estimate.xi[j] - truth[j]) / std::sqrt(fit.covariance(j, j));
        inside[j] += std::abs(z) <= 1.96 ? 1 : 0;
      }
    }
    for (int j = 0; j < estimators::kNumGyroParams; ++j) {
      EXPECT_GE(inside[j], 178)
          << estimators::GyroParamName(j) << " bias source " << static_cast<int>(bias);
    }
  }
}

// Fixed to the initial rest, the bias is that rest's mean to the last bit and its
// variance sigma_g^2 / N_0; the rest then reads exactly zero.
TEST(GyroBiasSource, InitialRestFixesTheBiasToItsMean) {
  const ShortLogFit fit = Fit(ShortHandheldLog(12), 3, GyroBiasSource::kInitialRest);
  const estimators::StaticPose& first = fit.data.poses.front();
  EXPECT_EQ(fit.estimate.xi.segment<3>(estimators::kBiasX), first.gyroscope_mean);
  const double variance = fit.data.gyroscope_sigma * fit.data.gyroscope_sigma;
  for (int a = 0; a < 3; ++a) {
    EXPECT_DOUBLE_EQ(
        fit.estimate.covariance(estimators::kBiasX + a, estimators::kBiasX + a),
        variance / first.samples);
  }
  const std::vector<GyroRestTimes> times(fit.data.poses.size());
  const std::vector<GyroRest> rests = CheckGyroRests(
      fit.data, times, fit.estimate.xi, fit.covariance, GyroBiasSource::kInitialRest);
  EXPECT_EQ(rests.front().mean_radps, Eigen::Vector3d::Zero());
  EXPECT_TRUE(rests.front().bias_source);
  EXPECT_FALSE(rests.back().bias_source);
}

}  // namespace
}  // namespace mpcal::experiments
