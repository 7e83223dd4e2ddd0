// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/log_alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "estimators/base/config_error.h"

namespace mpcal::experiments {
namespace {

// A log of rows t, a + b t, c, a - b t at t = t0 + k step (+ jitter j (-1, 0, 1)).
std::string LinearLog(double t0, double step, int rows, double jitter) {
  std::string text = "t,x,y,z\n";
  for (int k = 0; k < rows; ++k) {
    const double t = t0 + k * step + jitter * step * (k % 3 - 1);
    text += std::to_string(t) + "," + std::to_string(2.0 + 3.0 * t) + ",7," +
            std::to_string(2.0 - 3.0 * t) + "\n";
  }
  return text;
}

// (L) is exact on a straight line: the second log's readings at the first's times
// are a + b t within what the text holds (times and readings written with 6
// decimals: 3 x 5e-7 + 5e-7 per axis, < 1e-5 in norm); the first's rows before the second
// starts and after it ends are dropped, its others kept with their lines.
TEST(LogAlignment, InterpolationIsExactOnALineAndDropsRowsOutsideTheSpan) {
  RecordedLog accel = ParseRecordedLog(LinearLog(0.0, 0.01, 300, 0.1), "accel.csv", {});
  const RecordedLog gyro =
      ParseRecordedLog(LinearLog(0.105, 0.008, 300, 0.1), "gyro.csv", {});
  AppendInterpolated(accel, gyro);
  ASSERT_EQ(accel.series.size(), 2u);
  ASSERT_EQ(accel.series[1].size(), accel.t.size());
  EXPECT_GE(accel.t.front(), gyro.t.front());
  EXPECT_LE(accel.t.back(), gyro.t.back());
  EXPECT_GT(accel.t.size(), 200u);
  // The second log starts at 0.105 - 0.0008 s; the first's row 11 (0.11 + 0.001 s,
  // line 13) is its first within.
  EXPECT_EQ(accel.line.front(), 13);
  for (std::size_t i = 0; i < accel.t.size(); ++i) {
    const Eigen::Vector3d want(2.0 + 3.0 * accel.t[i], 7.0, 2.0 - 3.0 * accel.t[i]);
    EXPECT_LT((accel.series[1][i] - want).norm(), 1e-5) << i;  // 6 decimals written
    EXPECT_LT((accel.series[0][i] - want).norm(), 1e-5) << i;  // its own, kept
  }
  EXPECT_EQ(accel.columns.size(), 2u);
}

// A pause of the second log longer than kMaxBridgedPeriods of its period is refused at
// the first row in it; logs of no common time are refused naming both spans.
TEST(LogAlignment, APauseAndNoCommonTimeAreRefused) {
  RecordedLog accel = ParseRecordedLog(LinearLog(0.0, 0.01, 100, 0.0), "accel.csv", {});
  std::string gyro_text = LinearLog(0.0, 0.01, 40, 0.0);
  gyro_text += LinearLog(0.5, 0.01, 40, 0.0).substr(8);  // 0.39 s to 0.5 s: a pause
  const RecordedLog gyro = ParseRecordedLog(gyro_text, "gyro.csv", {});
  try {
    AppendInterpolated(accel, gyro);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();  // the step: 0.5 - 0.39, as doubles subtract
    EXPECT_EQ(what.rfind("accel.csv:42: its time 0.4 s falls in a step of 0.1", 0), 0u)
        << what;
    EXPECT_NE(what.find("s of gyro.csv (lines 41 to 42), more than 4 of its median"),
              std::string::npos)
        << what;
  }
  RecordedLog early = ParseRecordedLog(LinearLog(0.0, 0.01, 10, 0.0), "accel.csv", {});
  const RecordedLog late =
      ParseRecordedLog(LinearLog(5.0, 0.01, 10, 0.0), "gyro.csv", {});
  try {
    AppendInterpolated(early, late);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("share fewer than 2 rows of time"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mpcal::experiments
