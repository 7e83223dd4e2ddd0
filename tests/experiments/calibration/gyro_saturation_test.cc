// SPDX-License-Identifier: BSD-3-Clause
// The gyroscope's clipped motions (gyro_saturation.h): found at the ADC's rails and at
// a given full scale, and, left out, a calibration of a log whose fast moves clip
// that covers the truth as a clean one does.
#include "experiments/calibration/gyro_saturation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "estimators/gyro/integration_data.h"
#include "estimators/solvers/method.h"
#include "sim/log_generator.h"
#include "tests/experiments/calibration/short_handheld_log.h"

namespace mpcal::experiments {
namespace {

using estimators::SampleRange;

// Three rests of 10 samples and two motions of 5 between them, 100 Hz, at 32768.
struct Series {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> counts, si;
  std::vector<SampleRange> rests = {{0, 10}, {15, 25}, {30, 40}};
};
Series Quiet() {
  Series s;
  for (int i = 0; i < 40; ++i) {
    s.t.push_back(0.01 * i);
    s.counts.push_back(Eigen::Vector3d::Constant(32768.0));
    s.si.push_back(Eigen::Vector3d::Zero());
  }
  return s;
}

TEST(FindClippedMotions, NamesTheMotionsNearARailOrTheFullScale) {
  Series s = Quiet();
  EXPECT_TRUE(FindClippedMotions(s.t, s.counts, s.si, s.rests, {}).empty());
  s.counts[12].y() = 856.0;  // 1.3 % of 65536 above 0: near the rail
  s.counts[33].z() = 65352.0;
  s.counts[13].x() = 40000.0;  // a fast turn, far from either rail
  const std::vector<ClippedMotion> c =
      FindClippedMotions(s.t, s.counts, s.si, s.rests, {});
  ASSERT_EQ(c.size(), 1u);  // the 65352 is in rest 2, not in a motion
  EXPECT_EQ(c[0].motion, 0);
  EXPECT_EQ(c[0].clipped_samples, 1);
  EXPECT_DOUBLE_EQ(c[0].start_s, s.t[9]);
  EXPECT_DOUBLE_EQ(c[0].end_s, s.t[15]);
  s.counts[27].x() = 0.9 * 65535.0;  // a signed-free 16-bit range: 10 % from the top
  EXPECT_EQ(FindClippedMotions(s.t, s.counts, s.si, s.rests, {}).size(), 1u);
  s.counts[27].x() = 65535.0 - 0.019 * 65536.0;
  EXPECT_EQ(FindClippedMotions(s.t, s.counts, s.si, s.rests, {}).size(), 2u);
  // In units, only a given full scale: 98 % of it.
  Series u = Quiet();
  u.si[20].x() = u.counts[20].x() = 0.0;
  u.si[27].y() = -0.985;
  const SaturationOptions rps{.units = LogUnit::kRps, .full_scale_radps = 1.0};
  const std::vector<ClippedMotion> d = FindClippedMotions(u.t, u.si, u.si, u.rests, rps);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].motion, 1);
  EXPECT_TRUE(
      FindClippedMotions(u.t, u.si, u.si, u.rests,
                         {.units = LogUnit::kRps, .full_scale_radps = std::nullopt})
          .empty());
  const std::string note = ClippedMotionsNote(d, 2, rps);
  EXPECT_NE(note.find("1 of 2 motions"), std::string::npos) << note;
  EXPECT_NE(note.find("--gyro-full-scale-dps 57.2957795"), std::string::npos) << note;
}

// A short handheld log (short_handheld_log.h) whose gyro clips at 150 deg/s: the
// fit with every motion has sigma0 up to 11 there; with the clipped motions left out,
// over 200 seeds each parameter's 95 % interval holds the truth in [178, 200] of them
// (binomial (200, 0.95): 190 expected, sd 3.1, 4 sd), and sigma0^2 averages 1 within
// 4 sd of its mean over the seeds (each sigma0^2 ~ chi2_r / r, sd sqrt(2 / r)).
TEST(FindClippedMotions, LeftOutTheyLeaveACalibrationThatCoversTheTruth) {
  sim::LogOptions log = ShortHandheldLog(16);
  log.misfits.gyroscope_full_scale_radps = DegToRad(150.0);
  const SaturationOptions options{.units = LogUnit::kRps,
                                  .full_scale_radps = DegToRad(150.0)};
  const estimators::GyroParamVector truth =
      estimators::GyroFrameModel(log.gyroscope.model, log.gyroscope_rotation_rad).xi();
  constexpr int kSeeds = 200;
  Eigen::Matrix<int, estimators::kNumGyroParams, 1> inside =
      Eigen::Matrix<int, estimators::kNumGyroParams, 1>::Zero();
  double sum_f = 0.0, sum_var = 0.0;
  int left_out = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const sim::SyntheticLog l = sim::GenerateLog(log, 7000 + seed);
    const std::vector<SampleRange> rests = sim::RestRanges(l);
    estimators::IntegrationData data = estimators::IntegrationDataFromIntervals(
        l.t, l.accelerometer, l.gyroscope, rests, log.accelerometer.noise.white_sigma,
        log.gyroscope.noise.white_sigma);
    for (const ClippedMotion& c :
         FindClippedMotions(l.t, l.gyroscope, l.gyroscope, rests, options)) {
      data.motions[static_cast<std::size_t>(c.motion)].left_out = true;
      ++left_out;
    }
    std::vector<estimators::StaticObservation> obs;
    for (const estimators::StaticPose& p : data.poses) {
      obs.push_back({.mean = p.accelerometer_mean,
                     .sample_count = p.samples,
                     .sigma = data.accelerometer_sigma,
                     .direction = std::nullopt});
    }
    const estimators::Estimate accel =
        estimators::Calibrate(estimators::Method::kNorm, obs, log.gravity_mps2);
    ASSERT_TRUE(accel.ok()) << accel.message;
    const estimators::GyroEstimate g = estimators::CalibrateGyroByIntegration(
        data, estimators::CalibrationModel(accel.xi), log.gravity_mps2,
        {.bias = estimators::GyroBiasSource::kAllRests, .solver = {}});
    ASSERT_TRUE(g.ok()) << g.message;
    const int r = g.residuals - estimators::kNumGyroParams;
    sum_f += g.variance_factor;
    sum_var += 2.0 / r;
    const estimators::GyroParamMatrix cov =
        std::max(1.0, g.variance_factor) * g.covariance;
    for (int j = 0; j < estimators::kNumGyroParams; ++j) {
      inside[j] += std::abs(g.xi[j] - truth[j]) <= 1.96 * std::sqrt(cov(j, j)) ? 1 : 0;
    }
  }
  std::printf("left out %d motions in %d logs; mean sigma0^2 %.3f; covered", left_out,
              kSeeds, sum_f / kSeeds);
  for (int j = 0; j < estimators::kNumGyroParams; ++j) std::printf(" %d", inside[j]);
  std::printf("\n");
  EXPECT_GT(left_out, kSeeds);  // the misfit is there: more than one per log
  EXPECT_NEAR(sum_f / kSeeds, 1.0, 4.0 * std::sqrt(sum_var) / kSeeds);
  for (int j = 0; j < estimators::kNumGyroParams; ++j) {
    EXPECT_GE(inside[j], 178) << estimators::GyroParamName(j);
  }
}

}  // namespace
}  // namespace mpcal::experiments
