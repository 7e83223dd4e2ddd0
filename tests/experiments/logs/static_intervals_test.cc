// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/static_intervals.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/logs/recorded_log.h"
#include "tests/experiments/logs/synthetic_log.h"

namespace mpcal::experiments {
namespace {

using testing::Dwell;
using testing::MakeSyntheticLog;
using testing::SyntheticLog;
using testing::SyntheticOptions;
using testing::TrueDwell;
using testing::TrueReading;

// 5 standard deviations for the statistical checks; seeds are fixed, never tuned.
constexpr double kK = 5.0;
// An interval's end lies up to 2h = 100 samples inside its dwell (h to see no
// motion, h of margin); 100 periods of at most +10 % each are at most 0.1 s longer
// than 1 s, and one more period for the sample grid.
constexpr double kJitterSlack_s = 0.11;
// A multiplier far above the noise (v/rho ~ chi^2_100/100 has sd 0.14: 3 is 14 sd
// above its mean of 1) and far below the motion of a transition.
constexpr double kMultiplier = 3.0;

Eigen::Vector3d Unit(double x, double y, double z) {
  return Eigen::Vector3d(x, y, z).normalized();
}

// Accelerometer dwells [g]: a 40 s static start, then poses, one of them 2 s only:
// too short for min_interval_s = 1 s once a window (1 s) and its margins (2 x 0.5 s)
// are taken off.
const std::vector<Dwell> kAccelerometerDwells = {
    {Unit(0, 0, 1), 40.0},  {Unit(0, 0, -1), 10.0},  {Unit(1, 0, 0), 8.0},
    {Unit(-1, 0, 0), 10.0}, {Unit(0, 1, 0), 2.0},    {Unit(0, -1, 0), 10.0},
    {Unit(1, 1, 1), 6.0},   {Unit(-1, 1, -1), 12.0},
};
constexpr std::size_t kShortDwell = 4;

struct Parsed {
  SyntheticLog synthetic;
  RecordedLog log;
};

Parsed Generate(const std::vector<Dwell>& dwells, const SyntheticOptions& options) {
  Parsed p{MakeSyntheticLog(dwells, options), {}};
  p.log = ParseRecordedLog(p.synthetic.text, "synthetic.csv", {});
  return p;
}

MovingVarianceDetector Detector(const RecordedLog& log, const IntervalOptions& o = {}) {
  return MovingVarianceDetector(log.t, log.series[0], o, log.path);
}

bool Within(const LogInterval& interval, const TrueDwell& dwell) {
  return interval.start_s >= dwell.start_s && interval.end_s <= dwell.end_s;
}

// The mean and sample std of an interval inside a dwell against the truth: white
// noise of sigma plus rounding to counts (variance 1/12, Sheppard), so the mean is
// within kK sigma_q / sqrt(n) and the std within kK sigma_q / sqrt(2 (n - 1)).
void ExpectStatisticsOf(const LogInterval& interval, const Eigen::Vector3d& truth,
                        double sigma) {
  const double sigma_q = std::sqrt(sigma * sigma + 1.0 / 12.0);
  const auto n = static_cast<double>(interval.samples);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(interval.mean[a], truth[a], kK * sigma_q / std::sqrt(n)) << a;
    EXPECT_NEAR(interval.std[a], sigma_q, kK * sigma_q / std::sqrt(2.0 * (n - 1.0))) << a;
  }
}

TEST(StaticIntervals, FindsEveryDwellAndNoneDuringMotion) {
  const SyntheticOptions options;
  const Parsed p = Generate(kAccelerometerDwells, options);
  const MovingVarianceDetector detector = Detector(p.log);
  EXPECT_EQ(detector.half_window(), 50u);
  const std::vector<LogInterval> intervals = detector.StaticIntervals(kMultiplier);
  const std::vector<TrueDwell>& truth = p.synthetic.dwells;
  ASSERT_EQ(intervals.size(), truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const LogInterval& found = intervals[k];
    EXPECT_EQ(found.kind, IntervalKind::kStatic);
    if (k == kShortDwell) continue;
    EXPECT_TRUE(found.used) << k << ": " << found.reason;
    EXPECT_TRUE(Within(found, truth[k]))
        << k << ": [" << found.start_s << ", " << found.end_s << "] s";
    // Where motion ends, a window (1 s: half to see no motion, half the margin).
    const double window_s = k == 0 ? 0.0 : 1.0;
    EXPECT_LE(found.start_s - truth[k].start_s, window_s + kJitterSlack_s) << k;
    const double end_window_s = k + 1 == truth.size() ? 0.0 : 1.0;
    EXPECT_LE(truth[k].end_s - found.end_s, end_window_s + kJitterSlack_s) << k;
    EXPECT_EQ(found.samples, found.end - found.begin);
    EXPECT_EQ(found.start_s, p.log.t[found.begin]);
    EXPECT_EQ(found.end_s, p.log.t[found.end - 1]);
    ExpectStatisticsOf(found, TrueReading(truth[k].value, options), options.noise_counts);
  }
}

TEST(StaticIntervals, ATooShortDwellIsReportedRejected) {
  const Parsed p = Generate(kAccelerometerDwells, SyntheticOptions{});
  const std::vector<LogInterval> intervals = Detector(p.log).StaticIntervals(kMultiplier);
  ASSERT_EQ(intervals.size(), p.synthetic.dwells.size());
  const LogInterval& short_one = intervals[kShortDwell];
  EXPECT_FALSE(short_one.used);
  EXPECT_EQ(short_one.reason.rfind("too short: ", 0), 0u) << short_one.reason;
  const TrueDwell& truth = p.synthetic.dwells[kShortDwell];
  EXPECT_LT(short_one.start_s, truth.end_s);
  EXPECT_GT(short_one.end_s, truth.start_s);
  int rejected = 0;
  for (const LogInterval& i : intervals) rejected += i.used ? 0 : 1;
  EXPECT_EQ(rejected, 1);
}

TEST(StaticIntervals, TheInitialStretchIsTheFirstIntervalAndSetsTheNoise) {
  const SyntheticOptions options;
  const Parsed p = Generate(kAccelerometerDwells, options);
  const MovingVarianceDetector detector = Detector(p.log);
  const std::vector<LogInterval> intervals = detector.StaticIntervals(kMultiplier);
  EXPECT_EQ(intervals.front().begin, 0u);  // the log's start is no motion: no margin
  EXPECT_GE(intervals.front().end, detector.init_samples());
  // rho averages window variances; one phase of disjoint windows (K of them,
  // independent, each (w-1) v / sigma_q^2 ~ chi^2_{w-1}) bounds its variance:
  // relative sd <= sqrt(2 / ((w - 1) K)).
  const double sigma2 = options.noise_counts * options.noise_counts + 1.0 / 12.0;
  const double w = 2.0 * static_cast<double>(detector.half_window()) + 1.0;
  const double windows =
      std::floor(static_cast<double>(detector.init_samples()) / w) - 1.0;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(detector.noise_variance()[a], sigma2,
                kK * sigma2 * std::sqrt(2.0 / ((w - 1.0) * windows)));
  }
  EXPECT_NEAR(detector.median_period_s(), 0.01, 1e-4);
}

TEST(StaticIntervals, TheMultiplierSetsTheThresholdOfEachCall) {
  const Parsed p = Generate(kAccelerometerDwells, SyntheticOptions{});
  const MovingVarianceDetector detector = Detector(p.log);
  // Below any noise: only the init stretch, less the margin where it meets motion.
  const std::vector<LogInterval> none = detector.StaticIntervals(1e-9);
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0].end, detector.init_samples() - detector.half_window());
  // Above any motion: the whole log.
  const std::vector<LogInterval> all = detector.StaticIntervals(1e12);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].end, p.log.t.size());
  // A larger multiplier holds every static sample of a smaller one.
  const std::vector<LogInterval> tight = detector.StaticIntervals(2.0);
  const std::vector<LogInterval> loose = detector.StaticIntervals(6.0);
  ASSERT_EQ(tight.size(), loose.size());
  for (std::size_t k = 0; k < tight.size(); ++k) {
    if (k == kShortDwell) continue;  // its bounds may be of the run, not the interval
    EXPECT_LE(loose[k].begin, tight[k].begin);
    EXPECT_GE(loose[k].end, tight[k].end);
  }
}

// Gyroscope rates [deg/s] on a turntable at 30 deg/s: both senses about several axes,
// stops between them, a bump (the sensor re-mounted: no dwell), and a stretch at
// half the rate that is neither.
constexpr double kTableRate_dps = 30.0;
const std::vector<Dwell> kTurntableDwells = {
    {{0, 0, 0}, 40.0}, {{30, 0, 0}, 10.0},  {{0, 0, 0}, 5.0}, {{-30, 0, 0}, 10.0},
    {{0, 0, 0}, 5.0},  {{15, 15, 0}, 0.0},  {{0, 0, 0}, 5.0}, {{0, 30, 0}, 10.0},
    {{0, 15, 0}, 6.0}, {{0, 0, -30}, 10.0}, {{0, 0, 0}, 8.0},
};

SyntheticOptions GyroscopeOptions() {
  SyntheticOptions o;
  o.counts_per_unit = 100.0;  // counts per deg/s
  o.bias_counts = {40.0, -25.0, 10.0};
  o.noise_counts = 3.0;
  o.seed = 2;
  return o;
}

TEST(RateSegments, FindsBothSensesAndLabelsTheStops) {
  const SyntheticOptions options = GyroscopeOptions();
  const Parsed p = Generate(kTurntableDwells, options);
  const MovingVarianceDetector detector = Detector(p.log);
  RateOptions rate;
  rate.table_rate = kTableRate_dps * options.counts_per_unit;
  const std::vector<LogInterval> segments = detector.RateSegments(kMultiplier, rate);
  const std::vector<TrueDwell>& truth = p.synthetic.dwells;
  ASSERT_EQ(segments.size(), truth.size());
  const Eigen::Vector3d b0 = TrueReading(Eigen::Vector3d::Zero(), options);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const LogInterval& s = segments[k];
    EXPECT_TRUE(Within(s, truth[k])) << k;
    const double true_rate = truth[k].value.norm();
    if (true_rate == kTableRate_dps) {
      EXPECT_EQ(s.kind, IntervalKind::kRotation) << k;
      EXPECT_TRUE(s.used) << k << ": " << s.reason;
      // The sense: the reading moves along the true rate vector, either way.
      EXPECT_GT((s.mean - b0).dot(truth[k].value), 0.99 * rate.table_rate * true_rate)
          << k;
    } else if (true_rate == 0.0) {
      EXPECT_EQ(s.kind, IntervalKind::kStatic) << k;
      EXPECT_TRUE(s.used) << k << ": " << s.reason;
    } else {
      EXPECT_FALSE(s.used) << k;
      EXPECT_EQ(s.reason.rfind("turning at ", 0), 0u) << s.reason;
    }
    ExpectStatisticsOf(s, TrueReading(truth[k].value, options), options.noise_counts);
  }
}

// WithSamples: the turntable log's counts detected once and read in deg/s (a gain
// per axis, as a nominal scale gives): the motion ratio is the same vector, so every
// interval has the same bounds at every multiplier, and its statistics are those of
// the new series, to the bit (IntervalOf on it); b0 too, so the rate segments are
// classified alike with the table rate in the new units.
TEST(StaticIntervals, WithSamplesKeepsTheDetectionAndReadsTheNewSeries) {
  const SyntheticOptions options = GyroscopeOptions();
  const Parsed p = Generate(kTurntableDwells, options);
  const MovingVarianceDetector counts = Detector(p.log);
  const Eigen::Vector3d gain(1.0 / 100.0, 1.0 / 101.0, 1.0 / 99.0);  // dps per count
  std::vector<Eigen::Vector3d> dps;
  for (const Eigen::Vector3d& x : p.log.series[0]) dps.push_back(gain.cwiseProduct(x));
  const MovingVarianceDetector in_dps = counts.WithSamples(dps);
  EXPECT_EQ(in_dps.motion_ratio(), counts.motion_ratio());
  for (const double m : {2.0, 3.0, 10.0}) {
    const std::vector<LogInterval> a = counts.StaticIntervals(m);
    const std::vector<LogInterval> b = in_dps.StaticIntervals(m);
    ASSERT_EQ(a.size(), b.size()) << m;
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].begin, b[k].begin) << m << " " << k;
      EXPECT_EQ(a[k].end, b[k].end) << m << " " << k;
      EXPECT_EQ(a[k].used, b[k].used) << m << " " << k;
      const LogInterval own = IntervalOf(p.log.t, dps, b[k].begin, b[k].end);
      EXPECT_EQ(b[k].mean, own.mean) << m << " " << k;
      EXPECT_EQ(b[k].std, own.std) << m << " " << k;
    }
  }
  RateOptions rate;
  rate.table_rate = kTableRate_dps * options.counts_per_unit;
  const std::vector<LogInterval> a = counts.RateSegments(kMultiplier, rate);
  // The table's rate in deg/s: each axis reads it within 1 % (100 counts per deg/s
  // times gains of 1/99 .. 1/101), far inside the 20 % tolerance.
  rate.table_rate = kTableRate_dps;
  const std::vector<LogInterval> b = in_dps.RateSegments(kMultiplier, rate);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].kind, b[k].kind) << k;
    EXPECT_EQ(a[k].used, b[k].used) << k;
  }
  EXPECT_THROW(counts.WithSamples(std::span(dps).first(dps.size() - 1)),
               std::invalid_argument);
}

TEST(StaticIntervalsErrors, OptionsAndArguments) {
  const Parsed p = Generate(kAccelerometerDwells, SyntheticOptions{});
  for (const auto& [field, change] :
       std::vector<std::pair<std::string, void (*)(IntervalOptions&)>>{
           {"window_s", [](IntervalOptions& o) { o.window_s = 0.0; }},
           {"init_static_s", [](IntervalOptions& o) { o.init_static_s = -1.0; }},
           {"min_interval_s", [](IntervalOptions& o) {
              o.min_interval_s = std::numeric_limits<double>::quiet_NaN();
            }}}) {
    IntervalOptions o;
    change(o);
    try {
      Detector(p.log, o);
      ADD_FAILURE() << field << ": no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
  const MovingVarianceDetector detector = Detector(p.log);
  EXPECT_THROW(detector.StaticIntervals(0.0), std::invalid_argument);
  EXPECT_THROW(detector.RateSegments(3.0, RateOptions{}), std::invalid_argument);
  EXPECT_THROW(detector.RateSegments(3.0, RateOptions{1.0, 0.5}), std::invalid_argument);
  const std::vector<double> t = {0.0, 1.0};
  EXPECT_THROW(MovingVarianceDetector(t, p.log.series[0], {}, "x"),
               std::invalid_argument);
}

// The message of the ConfigError the detector throws for the log; "" if none.
std::string LogErrorOf(const std::vector<double>& t,
                       const std::vector<Eigen::Vector3d>& samples,
                       const IntervalOptions& options) {
  try {
    MovingVarianceDetector(t, samples, options, "log.csv");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(StaticIntervalsErrors, LogsTheDetectorCannotUse) {
  const Parsed p = Generate(kAccelerometerDwells, SyntheticOptions{});
  const std::vector<double>& t = p.log.t;
  const std::vector<Eigen::Vector3d>& x = p.log.series[0];
  IntervalOptions o;
  o.init_static_s = 1000.0;
  EXPECT_EQ(LogErrorOf(t, x, o).rfind("log.csv: the log lasts ", 0), 0u);
  o = {};
  o.window_s = 0.004;  // h = round(0.2) = 0
  EXPECT_NE(LogErrorOf(t, x, o).find("window_s 0.004 s is less than 3 samples"),
            std::string::npos);
  o = {};
  o.init_static_s = 0.5;  // 50 samples, a window is 101
  EXPECT_NE(LogErrorOf(t, x, o).find("less than one window of 101"), std::string::npos);
}

// An axis that never changes (rho = 0, even at the rounding bound) sees no motion:
// the detector works and finds the same dwells, seen on the other axes. (Noise-free
// axes that do change are taken relative to the bound on the rounding of the moving
// variance: tests/experiments/calibration, a noise-free log calibrated exactly.)
TEST(StaticIntervals, AnAxisWithoutNoiseIsTakenRelativeToItsRounding) {
  // Every transition moves x or z as well as y (+y to -y alone would not be seen).
  const std::vector<Dwell> dwells = {
      {Unit(0, 0, 1), 40.0},  {Unit(1, 0, 0), 8.0},    {Unit(0, 1, 0), 10.0},
      {Unit(0, 0, -1), 10.0}, {Unit(-1, 0, 0), 10.0},  {Unit(0, -1, 0), 10.0},
      {Unit(1, 1, 1), 6.0},   {Unit(-1, 1, -1), 12.0},
  };
  const Parsed p = Generate(dwells, SyntheticOptions{});
  std::vector<Eigen::Vector3d> flat = p.log.series[0];
  for (Eigen::Vector3d& v : flat) v.y() = 7.0;
  const MovingVarianceDetector without(p.log.t, flat, {}, "log.csv");
  EXPECT_EQ(without.noise_variance().y(), 0.0);  // exactly constant: no motion seen
  const std::vector<LogInterval> found = without.StaticIntervals(kMultiplier);
  const std::vector<TrueDwell>& truth = p.synthetic.dwells;
  ASSERT_EQ(found.size(), truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    EXPECT_TRUE(found[k].used) << k << ": " << found[k].reason;
    EXPECT_TRUE(Within(found[k], truth[k]))
        << k << ": [" << found[k].start_s << ", " << found[k].end_s << "] s";
  }
}

TEST(IntervalOf, MeanAndSampleStandardDeviation) {
  const std::vector<double> t = {0.0, 1.0, 2.0};
  const std::vector<Eigen::Vector3d> x = {{1, 0, 5}, {2, 0, 5}, {3, 0, 5}};
  const LogInterval all = IntervalOf(t, x, 0, 3);
  EXPECT_EQ(all.mean, Eigen::Vector3d(2, 0, 5));
  EXPECT_EQ(all.std, Eigen::Vector3d(1, 0, 0));  // sqrt((1 + 0 + 1) / 2)
  EXPECT_EQ(IntervalOf(t, x, 2, 3).std, Eigen::Vector3d::Zero());
  EXPECT_THROW(IntervalOf(t, x, 2, 2), std::invalid_argument);
  EXPECT_THROW(IntervalOf(t, x, 0, 4), std::invalid_argument);
}

}  // namespace
}  // namespace mpcal::experiments
