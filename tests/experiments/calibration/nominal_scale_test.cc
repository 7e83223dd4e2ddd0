// SPDX-License-Identifier: BSD-3-Clause
// The nominal scale of a count log estimated from its static intervals
// (experiments/calibration/nominal_scale.h).
#include "experiments/calibration/nominal_scale.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/logs/recorded_log.h"
#include "tests/experiments/logs/synthetic_log.h"

namespace mpcal::experiments {
namespace {

using testing::Dwell;
using testing::MakeSyntheticLog;
using testing::SyntheticOptions;

constexpr double kGravityMps2 = 9.80665;
constexpr double kStrictest = 2.0;  // the calibration's smallest multiplier

Eigen::Vector3d Unit(double x, double y, double z) {
  return Eigen::Vector3d(x, y, z).normalized();
}

RecordedLog Parse(const std::vector<Dwell>& dwells, const SyntheticOptions& options) {
  return ParseRecordedLog(MakeSyntheticLog(dwells, options).text, "log.csv", {});
}

// The detection of the log in counts, as the calibration makes it.
MovingVarianceDetector Counts(const RecordedLog& log) {
  return MovingVarianceDetector(log.t, log.series[0], {}, log.path);
}

// Poses of gravity [g] round the sphere, a 40 s static start.
const std::vector<Dwell> kPoses = {
    {Unit(0, 0, 1), 40.0},  {Unit(0, 0, -1), 6.0},  {Unit(1, 0, 0), 6.0},
    {Unit(-1, 0, 0), 6.0},  {Unit(0, 1, 0), 6.0},   {Unit(0, -1, 0), 6.0},
    {Unit(1, 1, 1), 6.0},   {Unit(-1, 1, -1), 6.0}, {Unit(1, -1, -1), 6.0},
    {Unit(-1, -1, 1), 6.0},
};

// The readings are offset + 300 counts per g + noise: the sphere's radius is 300
// counts, S = 300 / K counts per m/s^2. Each interval's mean is off by its noise,
// sigma_q / sqrt(N) with sigma_q^2 = 2^2 + 1/12 (rounding, Sheppard) and N >= 300
// samples (an interval is its dwell less a window and its margins); the radius is a
// weighted mean of the radial errors, so within 5 sigma_q / sqrt(300) of 300.
TEST(NominalScale, IsTheRadiusOfTheStaticReadingsOverGravity) {
  const SyntheticOptions options;  // 300 counts per g, offset 32768, noise 2 counts
  const RecordedLog log = Parse(kPoses, options);
  const EstimatedNominalScale s = EstimateNominalScale(
      Counts(log).StaticIntervals(kStrictest), kGravityMps2, "log.csv");
  EXPECT_EQ(s.intervals, static_cast<int>(kPoses.size()));
  const double tolerance = 5.0 * std::sqrt(4.0 + 1.0 / 12.0) / std::sqrt(300.0);
  EXPECT_NEAR(s.radius_counts, options.counts_per_unit, tolerance);
  EXPECT_EQ(s.counts_per_mps2, s.radius_counts / kGravityMps2);
}

// Poses all in the x-y plane (one circle) leave the sphere undetermined: the error
// names the flag to give instead.
TEST(NominalScale, PosesOnOnePlaneAskForTheNominalScale) {
  const std::vector<Dwell> planar = {
      {Unit(1, 0, 0), 40.0}, {Unit(0, 1, 0), 6.0}, {Unit(-1, 0, 0), 6.0},
      {Unit(0, -1, 0), 6.0}, {Unit(1, 1, 0), 6.0}, {Unit(-1, 1, 0), 6.0},
  };
  const RecordedLog log = Parse(planar, SyntheticOptions{});
  try {
    EstimateNominalScale(Counts(log).StaticIntervals(kStrictest), kGravityMps2,
                         "log.csv");
    FAIL() << "a planar log gave a scale";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("log.csv: --units counts without --nominal-scale: the 6 static"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("give --nominal-scale S"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace mpcal::experiments
