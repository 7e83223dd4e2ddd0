// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/gyro/stream_offset.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "estimators/base/units.h"
#include "estimators/gyro/gyro_frame_model.h"
#include "sim/log_generator.h"
#include "tests/estimators/gyro/imu_truth.h"

namespace mpcal::estimators {
namespace {

// 16 poses of 1 s by hand at 100 Hz after 5 s static, 2 s moves with a 5 deg wobble and a
// twist of up to 45 deg, +-10 % jitter; the gyroscope's stream late by `late_s` (the
// generator's offset dt is the opposite: its sample k reads the rate at t_k + dt).
sim::LogOptions HandheldLog(double late_s, bool noise) {
  sim::LogOptions o;
  o.accelerometer.model = AccelTruth();
  o.gyroscope.model = GyroTruth().paper();
  o.gyroscope_rotation_rad = GyroTruth().rho_rad();
  if (noise) {
    o.accelerometer.noise.white_sigma = MilliGToMps2(4.7);
    o.gyroscope.noise.white_sigma = DegToRad(0.6);
  }
  o.positions = sim::MakePositionSet("fibonacci:16");
  o.samples_per_position = 100;
  o.sample_rate_hz = 100.0;
  o.motion = {.initial_static_s = 5.0,
              .motion_s = 2.0,
              .handheld_rad = DegToRad(5.0),
              .twist_rad = DegToRad(45.0),
              .timestamp_jitter = 0.1};
  o.misfits.gyroscope_time_offset_s = -late_s;
  return o;
}

// The log's readings corrected by the truth, as EstimateStreamOffset takes them.
std::optional<StreamOffset> Estimate(const sim::LogOptions& options, std::uint64_t seed) {
  const sim::SyntheticLog log = sim::GenerateLog(options, seed);
  std::vector<Eigen::Vector3d> f, w;
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    f.push_back(AccelTruth().Inverse(log.accelerometer[k]));
    w.push_back(GyroTruth().Inverse(log.gyroscope[k]));
  }
  const std::vector<SampleRange> rests = sim::RestRanges(log);
  const std::vector<bool> used(rests.size() - 1, true);
  return EstimateStreamOffset(log.t, f, w, rests, used, 0.25);
}

// Noise-free, the offset to the discretisation of (O): the central difference and
// the linear interpolation each err by O(h^2) (h = 10 ms), measured 5.5e-7 to
// 7.3e-6 s on these cases (1.3e-5 s before u'_k was given the middle of its two
// samples' times). Tolerance 5e-5 s: 7 times the worst measured, half a percent
// of a period, and a twentieth of the noisy estimate's sd below.
TEST(EstimateStreamOffset, RecoversTheOffsetWithoutNoise) {
  for (const double late_s : {0.0, 0.05, -0.03, 0.123}) {
    const std::optional<StreamOffset> o = Estimate(HandheldLog(late_s, false), 3);
    ASSERT_TRUE(o) << late_s;
    EXPECT_NEAR(o->offset_s, late_s, 5e-5) << late_s;
    EXPECT_EQ(o->motions, 15);
  }
}

// Under both sensors' white noise, the 95 % interval d +- t sd covers the offset at
// its nominal rate: binomial(200, 0.95), 190 expected, sd 3.1; 4 sd gives >= 178.
TEST(EstimateStreamOffset, ItsIntervalCoversTheOffsetAtTheNominalRate) {
  constexpr int kSeeds = 200;
  constexpr double kLate = 0.05;
  int inside = 0;
  double widest = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const std::optional<StreamOffset> o = Estimate(HandheldLog(kLate, true), 100 + seed);
    ASSERT_TRUE(o) << seed;
    inside += std::abs(o->offset_s - kLate) <= o->half_interval_s ? 1 : 0;
    widest = std::max(widest, o->half_interval_s);
  }
  std::printf("%d of %d intervals cover the offset; the widest half interval %.3g s\n",
              inside, kSeeds, widest);
  EXPECT_GE(inside, 178);
  // A useful estimate: the interval within a sample period.
  EXPECT_LT(widest, 0.01);
}

TEST(ShiftedRate, InterpolatesLinearlyAndHoldsTheEnds) {
  const std::vector<double> t{0.0, 0.01, 0.03, 0.04};
  const std::vector<Eigen::Vector3d> rate{
      Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(3, 6, 9),
      Eigen::Vector3d(4, 8, 12)};
  const std::vector<Eigen::Vector3d> shifted = ShiftedRate(t, rate, 0.005);
  EXPECT_TRUE(shifted[0].isApprox(Eigen::Vector3d(0.5, 1, 1.5)));
  EXPECT_TRUE(shifted[1].isApprox(Eigen::Vector3d(1.5, 3, 4.5)));
  EXPECT_TRUE(shifted[2].isApprox(Eigen::Vector3d(3.5, 7, 10.5)));
  EXPECT_EQ(shifted[3], rate[3]);
  EXPECT_EQ(ShiftedRate(t, rate, -1.0)[3], rate[0]);
}

TEST(EstimateStreamOffset, RefusesMismatchedInput) {
  const std::vector<double> t{0.0, 0.01, 0.02};
  const std::vector<Eigen::Vector3d> x(3, Eigen::Vector3d::UnitZ());
  const std::vector<SampleRange> rests{{0, 1}, {2, 3}};
  const std::vector<bool> one{true};
  EXPECT_THROW(EstimateStreamOffset(t, std::span(x).first(2), x, rests, one, 0.1),
               std::invalid_argument);
  EXPECT_THROW(EstimateStreamOffset(t, x, x, rests, {}, 0.1), std::invalid_argument);
  EXPECT_THROW(EstimateStreamOffset(t, x, x, rests, one, 0.0), std::invalid_argument);
  // One motion: no scatter to give a standard deviation.
  EXPECT_FALSE(EstimateStreamOffset(t, x, x, rests, one, 0.1));
}

}  // namespace
}  // namespace mpcal::estimators
