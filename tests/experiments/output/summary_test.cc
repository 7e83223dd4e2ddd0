// SPDX-License-Identifier: BSD-3-Clause
// summary.csv from a small accumulator whose statistics are computed by hand: mean,
// bias, std, RMS and the 95 % interval of the relative RMS, in display units; empty
// cells where nothing applies; the columns in order.
#include "experiments/output/summary.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "estimators/base/units.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

using estimators::kNumParams;
using estimators::ParamVector;

// Welford's update and Chan's merge differ from the two-pass formulas below by a
// few ulp of the moments; 1e-12 relative is far above that and far below the
// precision a wrong formula would show.
constexpr double kRounding = 1e-12;

// The accelerometer: SF [1e-3, 2e-3, 4e-3], b [2, -1, 0.5] mg, th [0.01, 0, 0.02]
// deg (th_zy = 0: its relative columns are empty).
SensorStudyConfig Accelerometer() {
  SensorStudyConfig s;
  s.kind = sim::SensorKind::kAccelerometer;
  s.truth = estimators::CalibrationModel::FromParts(
      {1e-3, 2e-3, 4e-3}, {MilliGToMps2(2.0), MilliGToMps2(-1.0), MilliGToMps2(0.5)},
      {DegToRad(0.01), 0.0, DegToRad(0.02)});
  return s;
}

// The errors of four converged fits, per parameter: d_t times a scale c_j of the
// parameter's size. Parameter 5 (b_z) has errors whose interval is clipped at 0.
constexpr std::array<double, 4> kErrors = {2.0, 3.0, 4.0, 5.0};
constexpr std::array<double, 4> kClippedErrors = {1.0, 3.0, -1.0, 5.0};
constexpr int kClipped = estimators::kBiasZ;
double Scale(int j) { return j < 3 ? 1e-5 : j < 6 ? 1e-4 : 1e-6; }
double Error(int j, int t) {
  return Scale(j) *
         (j == kClipped ? kClippedErrors : kErrors)[static_cast<std::size_t>(t)];
}

// The four fits, and one that diverged (counted, not averaged).
SensorAccumulator Accumulate(const SensorStudyConfig& sensor) {
  SensorAccumulator acc;
  for (int t = 0; t < 4; ++t) {
    estimators::Estimate e;
    e.status = estimators::Status::kConverged;
    e.iterations = 3;
    for (int j = 0; j < kNumParams; ++j) e.xi[j] = sensor.truth.xi()[j] + Error(j, t);
    acc.Add(e, sensor.truth.xi());
  }
  estimators::Estimate failed;
  failed.status = estimators::Status::kDiverged;
  failed.xi.setConstant(1e6);
  acc.Add(failed, sensor.truth.xi());
  return acc;
}

// A bound of `std` SI for every parameter but th_zx, which is unobservable.
estimators::Crlb BoundOf(double std) {
  estimators::Crlb crlb;
  crlb.estimated.set();
  crlb.observable.set();
  crlb.observable.reset(estimators::kThetaZx);
  crlb.std.setConstant(std);
  crlb.std[estimators::kThetaZx] = 0.0;
  crlb.rank = 8;
  return crlb;
}
// White 1e-6, full noise 2e-6: the columns of each bound tell apart.
SensorBounds Bound() { return {BoundOf(1e-6), BoundOf(2e-6), std::nullopt}; }

// The statistics of parameter j, two-pass, in SI.
struct Expected {
  double mean = 0, std = 0, rms = 0, low = 0, high = 0;
};
Expected ByHand(int j) {
  double mean = 0, mean2 = 0;
  for (int t = 0; t < 4; ++t)
    mean += Error(j, t) / 4, mean2 += std::pow(Error(j, t), 2) / 4;
  double var = 0, var2 = 0;
  for (int t = 0; t < 4; ++t) {
    var += std::pow(Error(j, t) - mean, 2) / 3;
    var2 += std::pow(std::pow(Error(j, t), 2) - mean2, 2) / 3;
  }
  const double half = 1.959963984540054 * std::sqrt(var2 / 4);  // z_0.975 sd / sqrt(M)
  return {mean, std::sqrt(var), std::sqrt(mean2), std::sqrt(std::max(0.0, mean2 - half)),
          std::sqrt(mean2 + half)};
}

void ExpectNear(const std::optional<double>& value, double expected) {
  ASSERT_TRUE(value.has_value());
  EXPECT_NEAR(*value, expected, kRounding * std::abs(expected)) << expected;
}

TEST(Summary, RowsHoldTheStatisticsOfTheConvergedFitsInDisplayUnits) {
  const SensorStudyConfig sensor = Accelerometer();
  const std::vector<SummaryRow> rows =
      BuildSummaryRows(sensor, Accumulate(sensor), Bound());
  ASSERT_EQ(rows.size(), 9u);
  for (int j = 0; j < kNumParams; ++j) {
    SCOPED_TRACE("parameter " + std::to_string(j));
    const SummaryRow& r = rows[static_cast<std::size_t>(j)];
    const ParameterLabel label = LabelOf(sim::SensorKind::kAccelerometer, j);
    // SF in 1, b in mg (1 / 9.80665e-3 per m/s^2), th in deg.
    const double f = j < 3 ? 1.0 : j < 6 ? MpsToMilliG(1.0) : RadToDeg(1.0);
    EXPECT_EQ(r.bound.label.unit, label.unit);
    EXPECT_EQ(r.bound.sensor, "accelerometer");
    const double truth = sensor.truth.xi()[j] * f;
    EXPECT_NEAR(r.bound.true_value, truth, kRounding * std::abs(truth));
    EXPECT_EQ(r.trials_ok, 4);
    EXPECT_EQ(r.trials_failed, 1);
    const Expected e = ByHand(j);
    ExpectNear(r.mean_estimate, truth + e.mean * f);
    ExpectNear(r.bias, e.mean * f);
    ExpectNear(r.std, e.std * f);
    ExpectNear(r.rms_error, e.rms * f);
    ExpectNear(r.abs_error_max, 5.0 * Scale(j) * f);  // |d_t| <= 5 in both lists
    if (j == estimators::kThetaZy) {                  // true value 0: no relative error
      EXPECT_FALSE(r.relative_rms_pct || r.relative_rms_ci_low_pct ||
                   r.relative_rms_ci_high_pct);
    } else {
      const double relative = 100.0 / std::abs(truth);
      ExpectNear(r.relative_rms_pct, e.rms * f * relative);
      ExpectNear(r.relative_rms_ci_high_pct, e.high * f * relative);
      if (j == kClipped) {
        EXPECT_EQ(e.low, 0.0);  // the interval reaches below 0 and is clipped there
        EXPECT_EQ(r.relative_rms_ci_low_pct, 0.0);
      } else {
        EXPECT_GT(e.low, 0.0);
        ExpectNear(r.relative_rms_ci_low_pct, e.low * f * relative);
      }
    }
    if (j == estimators::kThetaZx) {  // unobservable: no bound, no ratio
      EXPECT_EQ(r.bound.observability, Observability::kUnobservable);
      EXPECT_FALSE(r.bound.crlb_std || r.rms_to_crlb);
      EXPECT_FALSE(r.bound.crlb_full_noise_std || r.rms_to_crlb_full_noise);
    } else {
      ExpectNear(r.bound.crlb_std, 1e-6 * f);
      ExpectNear(r.rms_to_crlb, e.rms / 1e-6);
      ExpectNear(r.bound.crlb_full_noise_std, 2e-6 * f);
      ExpectNear(r.rms_to_crlb_full_noise, e.rms / 2e-6);
    }
  }
}

// The hand-computed figures of b_x, to check the formulas themselves: errors 2, 3,
// 4, 5 (x 1e-4 m/s^2): mean 3.5, sample std sqrt(5/3), RMS sqrt(13.5); e^2 = 4, 9,
// 16, 25 has sample variance 83, so the interval of the mean square is 13.5 +-
// 1.96 sqrt(83 / 4).
TEST(Summary, TheFiguresOfOneRowByHand) {
  const SensorStudyConfig sensor = Accelerometer();
  const SummaryRow r =
      BuildSummaryRows(sensor, Accumulate(sensor), Bound())[estimators::kBiasX];
  const double mg = MpsToMilliG(1e-4);
  ExpectNear(r.bias, 3.5 * mg);
  ExpectNear(r.std, std::sqrt(5.0 / 3.0) * mg);
  ExpectNear(r.rms_error, std::sqrt(13.5) * mg);
  const double half = 1.959963984540054 * std::sqrt(83.0 / 4.0);
  ExpectNear(r.relative_rms_ci_low_pct, std::sqrt(13.5 - half) * mg * 100.0 / 2.0);
  ExpectNear(r.relative_rms_ci_high_pct, std::sqrt(13.5 + half) * mg * 100.0 / 2.0);
}

// The quantiles of |e| are the nearest-rank order statistics of the four fits
// (1, 3, 1, 5 x 1e-4 for b_z: p50 = the 2nd smallest, 1e-4; p90, p99, p99.9 = the
// 4th, 5e-4), in mg; the yield counts every trial (the failed one is out) with the
// Clopper-Pearson interval: 2 of 5 within a limit of 2e-4 (|e| = 1, 1, 3, 5 x 1e-4).
TEST(Summary, QuantilesAreOrderStatisticsAndTheYieldCountsEveryTrial) {
  SensorStudyConfig sensor = Accelerometer();
  sensor.spec[estimators::kBiasZ] = 2e-4;
  SensorAccumulator acc;
  for (int t = 0; t < 4; ++t) {
    estimators::Estimate e;
    e.status = estimators::Status::kConverged;
    for (int j = 0; j < kNumParams; ++j) e.xi[j] = sensor.truth.xi()[j] + Error(j, t);
    acc.Add(e, sensor.truth.xi(), sensor.spec);
  }
  acc.Add(estimators::FailedEstimate(estimators::Status::kDiverged, "x"),
          sensor.truth.xi(), sensor.spec);
  const SummaryRow r = BuildSummaryRows(sensor, acc, Bound())[estimators::kBiasZ];
  const double mg = MpsToMilliG(1.0);
  ExpectNear(r.abs_error_quantile[0], 1e-4 * mg);
  for (std::size_t k = 1; k < 4; ++k) ExpectNear(r.abs_error_quantile[k], 5e-4 * mg);
  ExpectNear(r.spec, 2e-4 * mg);
  ExpectNear(r.yield_pct, 40.0);
  // Clopper-Pearson for 2 of 5: the 2.5 % and 97.5 % beta quantiles, 5.27 % and
  // 85.3 % (any table of exact binomial intervals).
  ASSERT_TRUE(r.yield_ci_low_pct && r.yield_ci_high_pct);
  EXPECT_NEAR(*r.yield_ci_low_pct, 5.27, 0.01);
  EXPECT_NEAR(*r.yield_ci_high_pct, 85.34, 0.01);
  EXPECT_EQ(acc.all_within_spec, 2);
  // A parameter without a limit has no yield.
  EXPECT_FALSE(BuildSummaryRows(sensor, acc, Bound())[estimators::kBiasX].yield_pct);
}

// A state of release 0.1 (no maximum, a checkpoint older still: no sketches) gives
// the other statistics and leaves those cells empty.
TEST(Summary, WithoutTheMaximumOrTheSketchesTheirCellsAreEmpty) {
  const SensorStudyConfig sensor = Accelerometer();
  SensorAccumulator acc = Accumulate(sensor);
  acc.abs_error_max = {};
  acc.abs_error = {};
  const SummaryRow r = BuildSummaryRows(sensor, acc, Bound())[estimators::kBiasX];
  EXPECT_TRUE(r.rms_error);
  EXPECT_FALSE(r.abs_error_max);
  EXPECT_FALSE(r.abs_error_quantile[0] || r.abs_error_quantile[3]);
}

const char kHeader[] =
    "sensor,parameter,axis,true_value,unit,trials_ok,trials_failed,mean_estimate,bias,"
    "std,rms_error,relative_rms_pct,relative_rms_ci_low_pct,relative_rms_ci_high_pct,"
    "crlb_std,rms_to_crlb,crlb_full_noise_std,rms_to_crlb_full_noise,rms_ci_low,"
    "rms_ci_high,abs_error_p50,abs_error_p90,abs_error_p99,abs_error_p999,spec,yield_pct,"
    "yield_ci_low_pct,yield_ci_high_pct,abs_error_max";

TEST(Summary, CsvHasTheColumnsInOrderAndNineDigitNumbers) {
  const SensorStudyConfig sensor = Accelerometer();
  const std::vector<SummaryRow> rows =
      BuildSummaryRows(sensor, Accumulate(sensor), Bound());
  std::ostringstream csv;
  WriteSummaryCsv(csv, rows);
  const std::vector<std::string> lines = Lines(csv.str());
  ASSERT_EQ(lines.size(), 10u);
  EXPECT_EQ(lines[0], kHeader);
  const SummaryRow& b = rows[estimators::kBiasX];
  EXPECT_EQ(lines[1 + estimators::kBiasX],
            "accelerometer,bias,x,2,mg,4,1," + FormatNumber(b.mean_estimate) + "," +
                FormatNumber(b.bias) + "," + FormatNumber(b.std) + "," +
                FormatNumber(b.rms_error) + "," + FormatNumber(b.relative_rms_pct) + "," +
                FormatNumber(b.relative_rms_ci_low_pct) + "," +
                FormatNumber(b.relative_rms_ci_high_pct) + "," +
                FormatNumber(b.bound.crlb_std) + "," + FormatNumber(b.rms_to_crlb) + "," +
                FormatNumber(b.bound.crlb_full_noise_std) + "," +
                FormatNumber(b.rms_to_crlb_full_noise) + "," +
                FormatNumber(b.rms_ci_low) + "," + FormatNumber(b.rms_ci_high) + "," +
                FormatNumber(b.abs_error_quantile[0]) + "," +
                FormatNumber(b.abs_error_quantile[1]) + "," +
                FormatNumber(b.abs_error_quantile[2]) + "," +
                FormatNumber(b.abs_error_quantile[3]) + ",,,,," +
                FormatNumber(b.abs_error_max));
  EXPECT_EQ(FormatNumber(b.bias), "0.0356900675");  // 3.5e-4 / 9.80665e-3, %.9g
  // th_zy (true 0): the relative cells are empty; th_zx: no bound, no ratio.
  const std::vector<std::string> zy = CsvCells(lines[1 + estimators::kThetaZy]);
  ASSERT_EQ(zy.size(), 29u);
  EXPECT_EQ(zy[3], "0");
  EXPECT_TRUE(zy[11].empty() && zy[12].empty() && zy[13].empty()) << lines[8];
  EXPECT_FALSE(zy[14].empty() || zy[15].empty() || zy[16].empty() || zy[17].empty())
      << lines[8];
  const std::vector<std::string> zx = CsvCells(lines[1 + estimators::kThetaZx]);
  ASSERT_EQ(zx.size(), 29u);
  EXPECT_TRUE(zx[14].empty() && zx[15].empty() && zx[16].empty() && zx[17].empty())
      << lines[9];

  std::ostringstream led;
  WriteSummaryCsv(led, rows,
                  {.names = {"samples_per_position"},
                   .cells = std::vector<std::vector<std::string>>(9, {"4100"})});
  const std::vector<std::string> led_lines = Lines(led.str());
  EXPECT_EQ(led_lines[0], std::string("samples_per_position,") + kHeader);
  EXPECT_EQ(led_lines[1], "4100," + lines[1]);
}

// No converged fit (none at all, or only failures): every statistic is an empty
// cell, never a NaN or a 0; the bound is still given.
TEST(Summary, NoConvergedFitLeavesTheStatisticsEmpty) {
  const SensorStudyConfig sensor = Accelerometer();
  SensorAccumulator failures;
  for (int t = 0; t < 2; ++t) {
    failures.Add(estimators::FailedEstimate(estimators::Status::kSingularDesign, "x"),
                 sensor.truth.xi());
  }
  for (const SensorAccumulator& acc : {SensorAccumulator{}, failures}) {
    const std::vector<SummaryRow> rows = BuildSummaryRows(sensor, acc, Bound());
    std::ostringstream csv;
    WriteSummaryCsv(csv, rows);
    const std::vector<std::string> lines = Lines(csv.str());
    ASSERT_EQ(lines.size(), 10u);
    for (std::size_t k = 1; k < lines.size(); ++k) {
      const std::vector<std::string> cells = CsvCells(lines[k]);
      ASSERT_EQ(cells.size(), 29u) << lines[k];
      EXPECT_EQ(cells[5], "0");
      EXPECT_EQ(cells[6], std::to_string(acc.failed()));
      for (std::size_t c = 7; c <= 13; ++c) EXPECT_EQ(cells[c], "") << lines[k];
      EXPECT_EQ(cells[15], "") << lines[k];
      EXPECT_EQ(cells[17], "") << lines[k];
      EXPECT_EQ(cells[28], "") << lines[k];
      EXPECT_EQ(cells[14].empty(), k == 1 + estimators::kThetaZx) << lines[k];
      EXPECT_EQ(cells[16].empty(), k == 1 + estimators::kThetaZx) << lines[k];
    }
  }
}

TEST(NumberFormat, NineSignificantDigitsOrAnEmptyCell) {
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(1.0 / 3.0), "0.333333333");
  EXPECT_EQ(FormatNumber(123456789012.0), "1.23456789e+11");
  EXPECT_EQ(FormatNumber(-2.5e-7), "-2.5e-07");
  EXPECT_EQ(FormatNumber(0.0), "0");
  EXPECT_EQ(FormatNumber(std::nullopt), "");
  EXPECT_EQ(FormatNumber(NAN), "");
  EXPECT_EQ(FormatNumber(INFINITY), "");
  EXPECT_EQ(FormatNumber(-INFINITY), "");
}

}  // namespace
}  // namespace mpcal::experiments::testing
