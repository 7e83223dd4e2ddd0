// SPDX-License-Identifier: BSD-3-Clause
// CalibrateLog on logs of `mpcal simulate-log`: the truth recovered from a noise-free
// log to rounding, every dwell of a handheld log found, the nominal scale estimated
// from the calibration's one detection, and the request validated first.
#include "experiments/calibration/log_calibration.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/base/units.h"
#include "experiments/calibration/imu_calibration.h"
#include "experiments/config/study_yaml.h"
#include "sim/sensor_truth.h"
#include "tests/experiments/calibration/simulated_calibration.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

using nlohmann::json;

// Logs in units (no `log.adc_offset_counts`, so no quantisation: simulate-log writes
// each reading as the shortest text that reads back as the same double) through the
// hand's wobble and twist and +-10 % timestamp jitter: log_handheld.yaml's
// accelerometer at 20 poses, and log_turntable.yaml's gyroscope. A study file needs
// a white noise > 0 (the estimators weight by it); NoiseFree() then takes every
// noise away.
const std::string kNoiseFreeHandheld = Concat({R"(
study: monte_carlo
name: noise_free_handheld
trials: 1
seed: 7
noise_generation: raw
positions: fibonacci:20
samples_per_position: 400
sample_rate_hz: 100.0
log: { initial_static_s: 35.0, motion_s: 2.0, handheld_deg: 5.0, twist_deg: 30.0,
       timestamp_jitter: 0.1 }
)",
                                               kLogAccelerometerYaml});
const std::string kNoiseFreeTurntable =
    Concat({R"(
study: monte_carlo
name: noise_free_turntable
trials: 1
seed: 11
noise_generation: raw
positions: cube26
samples_per_position: 500
sample_rate_hz: 100.0
log: { initial_static_s: 40.0, motion_s: 3.0, handheld_deg: 3.0,
       timestamp_jitter: 0.1 }
)",
            LogGyroscopeYaml("mmpm"), "  rig: { both_directions: true }\n"});

// The study of `yaml` with its one sensor's noise model all zero: a log of the
// true readings alone (sim/log_generator.h draws no noise then).
StudyConfig NoiseFree(const std::string& yaml) {
  StudyConfig study = ParseStudyConfig(yaml, "noise_free.yaml");
  study.sensors.at(0).noise = sim::NoiseModel{};
  return study;
}

// Exact readings leave the rounding of the interval means (at most N eps relative
// for N samples summed: 6e-14 for 500) and of the simulated attitude (up = u_k to a
// few eps); the fit amplifies them by the scaled condition of its normal matrix
// (~1e2, gauss_helmert_test.cc) and converges quadratically on exact data: 1e-11 of
// the parameter's scale (1 for SF and angles [rad], K for the bias). The truth's
// own parameters are ~1e-3, so an estimate that missed them fails by 1e8.
void ExpectRecovers(const CalibrationResult& result,
                    const estimators::CalibrationModel& truth, double K) {
  ASSERT_GE(result.used.size(), 10u);
  for (int j = 0; j < estimators::kNumParams; ++j) {
    const double scale = j >= estimators::kBiasX && j <= estimators::kBiasZ ? K : 1.0;
    EXPECT_NEAR(result.estimate.xi[j], truth.xi()[j], 1e-11 * scale)
        << estimators::ParamName(j);
  }
}

TEST(NoiseFreeLog, AccelerometerMpmRecoversTheTruth) {
  const StudyConfig study = NoiseFree(kNoiseFreeHandheld);
  const SimulatedRecording rec = SimulateRecording(study, study.seed);
  const CalibrationRequest request =
      InUnits(AccelerometerCountsRequest(), LogUnit::kMps2);
  const CalibrationResult result =
      CalibrateLog(rec.log.t, rec.log.series[0], request, "imu.csv");
  ExpectRecovers(result, study.sensors[0].truth, result.setup.reference);
}

TEST(NoiseFreeLog, TurntableGyroscopeMmpmRecoversTheTruth) {
  const StudyConfig study = NoiseFree(kNoiseFreeTurntable);
  const SimulatedRecording rec = SimulateRecording(study, study.seed);
  const CalibrationRequest request =
      InUnits(TurntableGyroscopeCountsRequest(), LogUnit::kDps);
  const CalibrationResult result =
      CalibrateLog(rec.log.t, rec.log.series[1], request, "imu.csv");
  ExpectRecovers(result, study.sensors[0].truth, result.setup.reference);
}

// --weighting full on exact data: the walk measured in a noise-free stretch is 0,
// the covariance the white one of the noise-free sigma, and the full-weight fit
// reaches the truth to the same rounding.
TEST(NoiseFreeLog, FullWeightRecoversTheTruth) {
  for (const bool gyroscope : {false, true}) {
    const StudyConfig study =
        NoiseFree(gyroscope ? kNoiseFreeTurntable : kNoiseFreeHandheld);
    const SimulatedRecording rec = SimulateRecording(study, study.seed);
    CalibrationRequest request =
        gyroscope ? InUnits(TurntableGyroscopeCountsRequest(), LogUnit::kDps)
                  : InUnits(AccelerometerCountsRequest(), LogUnit::kMps2);
    request.weighting = FitWeighting::kFull;
    const CalibrationResult result =
        CalibrateLog(rec.log.t, rec.log.series[gyroscope ? 1 : 0], request, "imu.csv");
    ASSERT_TRUE(result.random_walk.has_value());
    EXPECT_EQ(result.random_walk->random_walk, 0.0);
    ASSERT_TRUE(result.design.covariance.has_value());
    ExpectRecovers(result, study.sensors[0].truth, result.setup.reference);
  }
}

// A true dwell: a run of static segments of truth.json with no motion between them
// (the initial stretch and the first pose's dwell are one), in the log's time.
struct TrueDwell {
  double start_s = 0.0, end_s = 0.0;
};

std::vector<TrueDwell> TrueDwells(const json& truth) {
  std::vector<TrueDwell> dwells;
  std::int64_t last_end = -1;
  for (const json& s : truth.at("segments")) {
    if (s.at("kind") != "static") continue;
    if (s.at("begin").get<std::int64_t>() == last_end) {
      dwells.back().end_s = s.at("t_end_s");
    } else {
      dwells.push_back({s.at("t_start_s"), s.at("t_end_s")});
    }
    last_end = s.at("end");
  }
  return dwells;
}

// The fit uses one interval inside each true dwell, and no dwell is left out.
void ExpectEveryDwellFoundOnce(const CalibrationResult& result, const json& truth) {
  const std::vector<TrueDwell> dwells = TrueDwells(truth);
  ASSERT_EQ(dwells.size(), 40u);
  std::vector<int> found(dwells.size(), 0);
  for (const std::size_t i : result.used) {
    const LogInterval& in = result.intervals[i];
    int inside = 0;
    for (std::size_t d = 0; d < dwells.size(); ++d) {
      if (in.start_s >= dwells[d].start_s && in.end_s <= dwells[d].end_s) {
        ++found[d];
        ++inside;
      }
    }
    EXPECT_EQ(inside, 1) << "interval " << in.start_s << " .. " << in.end_s << " s";
  }
  for (std::size_t d = 0; d < dwells.size(); ++d) {
    EXPECT_EQ(found[d], 1) << "dwell " << d << ": " << dwells[d].start_s << " .. "
                           << dwells[d].end_s << " s";
  }
  EXPECT_EQ(result.used.size(), dwells.size());
}

// log_handheld.yaml as written (40 poses by hand, raw counts, +-10 % jitter).
TEST(HandheldLog, EveryDwellIsFoundOnce) {
  const StudyConfig study = ExampleStudy("log_handheld.yaml");
  const SimulatedRecording rec = SimulateRecording(study, study.seed);
  ExpectEveryDwellFoundOnce(
      CalibrateLog(rec.log.t, rec.log.series[0], AccelerometerCountsRequest(), "imu.csv"),
      rec.truth);
}

// The same log without a nominal scale: S from the sphere through the intervals
// found in counts, and the fit on those intervals read in SI (one detection,
// MovingVarianceDetector::WithSamples). It is the calibration with that S given,
// which detects in SI: the two detections' motion ratios differ by rounding only,
// and on a noisy log no sample's ratio lies within rounding of a multiplier, so the
// intervals, the fit and its bound are the same, bit for bit; only the scale's
// provenance differs.
TEST(EstimatedNominalScale, CalibratesAsTheSameScaleGiven) {
  const StudyConfig study = ExampleStudy("log_handheld.yaml", kShortHandheld);
  const SimulatedRecording rec = SimulateRecording(study, study.seed);
  CalibrationRequest request = AccelerometerCountsRequest();
  request.nominal_scale.reset();
  const CalibrationResult estimated =
      CalibrateLog(rec.log.t, rec.log.series[0], request, "imu.csv");
  const LogScale& scale = estimated.setup.scale;
  ASSERT_TRUE(scale.nominal_scale_estimated);
  // R ~ (1 + mean SF) 300 counts, |SF| <= 6e-3 in the study: within 1 % of 300.
  EXPECT_NEAR(scale.nominal_scale.x(), 300.0, 3.0);
  request.nominal_scale = scale.nominal_scale;
  const CalibrationResult given =
      CalibrateLog(rec.log.t, rec.log.series[0], request, "imu.csv");
  EXPECT_FALSE(given.setup.scale.nominal_scale_estimated);
  EXPECT_EQ(given.setup.scale.gain, scale.gain);
  ASSERT_EQ(given.intervals.size(), estimated.intervals.size());
  for (std::size_t i = 0; i < given.intervals.size(); ++i) {
    EXPECT_EQ(given.intervals[i].begin, estimated.intervals[i].begin) << i;
    EXPECT_EQ(given.intervals[i].end, estimated.intervals[i].end) << i;
    EXPECT_EQ(given.intervals[i].mean, estimated.intervals[i].mean) << i;
  }
  EXPECT_EQ(given.used, estimated.used);
  EXPECT_EQ(given.multiplier, estimated.multiplier);
  EXPECT_EQ(given.sigma, estimated.sigma);
  EXPECT_EQ(given.estimate.xi, estimated.estimate.xi);
  EXPECT_EQ(given.covariance, estimated.covariance);
}

// log_handheld.yaml with its white noise far below one count (1e-9 mg against
// 1/300 m/s^2 = 0.34 mg per count): the counts are constant at rest. Detected in
// counts, the running sums of the moving variance (static_intervals.h, (V)) are
// exact integers and a dwell's variance exactly 0, so with the scale estimated
// every dwell is found once, as from the noisy log.
TEST(EstimatedNominalScale, FindsEveryDwellOfALogWithoutNoiseAboveOneCount) {
  const StudyConfig study =
      ExampleStudy("log_handheld.yaml", {"accelerometer.noise.white_sigma_mg=1e-9"});
  const SimulatedRecording rec = SimulateRecording(study, study.seed);
  CalibrationRequest request = AccelerometerCountsRequest();
  request.nominal_scale.reset();
  const CalibrationResult result =
      CalibrateLog(rec.log.t, rec.log.series[0], request, "imu.csv");
  EXPECT_TRUE(result.setup.scale.nominal_scale_estimated);
  ExpectEveryDwellFoundOnce(result, rec.truth);
}

// The request is validated before the log is looked at: an empty log with the full
// weight and outlier rejection is refused for the pair, not for its length; the
// sensor of each entry point is its own.
TEST(CalibrateLog, RefusesARequestValidateRefusesBeforeReadingTheLog) {
  CalibrationRequest request = AccelerometerCountsRequest();
  request.weighting = FitWeighting::kFull;
  request.reject_outliers = true;
  try {
    CalibrateLog({}, {}, request, "imu.csv");
    ADD_FAILURE() << "the full weight with outlier rejection was run";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--weighting full with --reject-outliers"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(CalibrateLog({}, {}, ImuCountsRequest(), "imu.csv"),
               std::invalid_argument);
  EXPECT_THROW(CalibrateImuLog({}, {}, {}, AccelerometerCountsRequest(), "imu.csv"),
               std::invalid_argument);
}

}  // namespace
}  // namespace mpcal::experiments::testing
