// SPDX-License-Identifier: BSD-3-Clause
// `mpcal allan` on recorded and generated series: the values of allan.csv, and the
// recorded log's rejections, each naming where.
#include "experiments/commands/allan_command.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

// Statistical tolerances: k = 4.5 standard deviations. avar ~ avar_true chi^2_edf /
// edf, so ln adev has sd 1 / sqrt(2 edf) (large edf). The seed is fixed, never tuned.
constexpr double kK = 4.5;

// One row of allan.csv: axis,m,tau_s,deviation,ci_low,ci_high,edf,unit.
struct Row {
  std::string axis;
  long long m = 0;
  double tau_s = 0, deviation = 0, ci_low = 0, ci_high = 0, edf = 0;
  std::string unit;
};

std::vector<Row> ReadAllanCsv(const fs::path& path) {
  const std::vector<std::string> lines = Lines(ReadFile(path));
  EXPECT_FALSE(lines.empty());
  if (lines.empty()) return {};
  EXPECT_EQ(lines[0], "axis,m,tau_s,deviation,ci_low,ci_high,edf,unit");
  std::vector<Row> rows;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    std::istringstream s(lines[k]);
    std::vector<std::string> cells;
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    EXPECT_EQ(cells.size(), 8u) << lines[k];
    if (cells.size() != 8u) continue;
    rows.push_back({cells[0], std::stoll(cells[1]), std::stod(cells[2]),
                    std::stod(cells[3]), std::stod(cells[4]), std::stod(cells[5]),
                    std::stod(cells[6]), cells[7]});
  }
  return rows;
}

// The rows of one axis with m <= max_m.
std::vector<Row> AxisRows(const std::vector<Row>& rows, const std::string& axis,
                          long long max_m) {
  std::vector<Row> out;
  for (const Row& r : rows) {
    if (r.axis == axis && r.m <= max_m) out.push_back(r);
  }
  return out;
}

// Least-squares slope of ln adev against ln tau and a bound on its sd valid for any
// correlation between the octaves: slope = sum w_i ln d_i, w_i = (l_i - mean l) /
// sum (l - mean l)^2, so sd <= sum |w_i| / sqrt(2 edf_i).
struct Fit {
  double slope = 0.0;
  double sd_bound = 0.0;
};
Fit LogLogSlope(const std::vector<Row>& rows) {
  double mean_l = 0.0;
  for (const Row& r : rows)
    mean_l += std::log(r.tau_s) / static_cast<double>(rows.size());
  double sxx = 0.0;
  for (const Row& r : rows) sxx += std::pow(std::log(r.tau_s) - mean_l, 2);
  Fit fit;
  for (const Row& r : rows) {
    const double w = (std::log(r.tau_s) - mean_l) / sxx;
    fit.slope += w * std::log(r.deviation);
    fit.sd_bound += std::abs(w) / std::sqrt(2.0 * r.edf);
  }
  return fit;
}

// The Table 1 accelerometer, white noise only, at 100 Hz.
StudyConfig WhiteNoiseStudy() {
  return ParseStudyConfig(
      Concat({"study: monte_carlo\nname: allan\ntrials: 1\nseed: 1\n"
              "noise_generation: raw\npositions: cube26\nsamples_per_position: 100\n"
              "sample_rate_hz: 100\n",
              kAccelerometerYaml}),
      "allan.yaml");
}

// Generated white noise of sigma 4.7 mg (the study's, in its display unit): at m = 1
// the Allan deviation is sigma (avar(1) = E[(y1 - y0)^2] / 2 = sigma^2), within k
// times its own 68 % (1 sd) interval; over the octaves m = 1 .. 64 the log-log slope
// is -1/2 [IEEE952]. 2^18 samples: edf 1.7e5 at m = 1, 6e3 at m = 64.
TEST(Allan, GeneratedWhiteNoiseHasItsSigmaAndSlopeMinusOneHalf) {
  const TempDir dir = FreshTempDir("ps_allan_white");
  const StudyConfig study = WhiteNoiseStudy();
  const double sigma_mg = 4.7;
  ASSERT_NEAR(
      study.sensors[0].noise.white_sigma *
          LabelOf(sim::SensorKind::kAccelerometer, estimators::kBiasX).si_to_display,
      sigma_mg, 1e-12);
  AllanArgs args;
  args.samples = 1 << 18;
  args.seed = 3;
  args.out_dir = dir;
  const std::string text = RunAllan(study, args);
  EXPECT_NE(text.find("262144 samples at 100 Hz"), std::string::npos) << text;
  const std::vector<Row> rows = ReadAllanCsv(dir / "allan.csv");
  EXPECT_EQ(rows.size(), 3u * 18u);  // octaves m = 1 .. 2^17 of each axis
  for (const std::string axis : {"x", "y", "z"}) {
    SCOPED_TRACE("axis " + axis);
    const std::vector<Row> octaves = AxisRows(rows, axis, 64);
    ASSERT_EQ(octaves.size(), 7u);
    const Row& first = octaves.front();
    EXPECT_EQ(first.m, 1);
    EXPECT_DOUBLE_EQ(first.tau_s, 0.01);
    EXPECT_EQ(first.unit, "mg");
    EXPECT_LT(first.ci_low, first.deviation);
    EXPECT_GT(first.ci_high, first.deviation);
    EXPECT_GE(sigma_mg, first.deviation - kK * (first.deviation - first.ci_low));
    EXPECT_LE(sigma_mg, first.deviation + kK * (first.ci_high - first.deviation));
    EXPECT_NEAR(std::log(first.deviation / sigma_mg), 0.0,
                kK / std::sqrt(2.0 * first.edf));
    const Fit fit = LogLogSlope(octaves);
    EXPECT_NEAR(fit.slope, -0.5, kK * fit.sd_bound);
    EXPECT_LT(kK * fit.sd_bound, 0.02);  // the test can tell -1/2 from its neighbours
  }
}

void WriteLog(const fs::path& path, const std::string& rows) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << "time,x,y,z\n" << rows;
}

std::string ErrorOf(const fs::path& log, const fs::path& out) {
  AllanArgs args;
  args.recorded_csv = log;
  args.out_dir = out;
  try {
    RunAllan(std::nullopt, args);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for " << log;
  return "";
}

// A recorded log of an exact alternating +-0.5 signal: avar(1) = (1/2) <(dy)^2> =
// 0.5, deviation 0.707 at tau = 1/fs.
TEST(Allan, ReadsARecordedLog) {
  const TempDir dir = FreshTempDir("ps_allan");
  std::ostringstream rows;
  for (int k = 0; k < 64; ++k) {
    const double v = (k % 2 == 0) ? 0.5 : -0.5;
    rows << k * 0.01 << ',' << v << ',' << v << ',' << v << '\n';
  }
  WriteLog(dir / "log.csv", rows.str());
  AllanArgs args;
  args.recorded_csv = dir / "log.csv";
  args.out_dir = dir;
  const std::string text = RunAllan(std::nullopt, args);
  EXPECT_NE(text.find("64 samples at 100 Hz"), std::string::npos) << text;
  const std::string csv = ReadFile(dir / "allan.csv");
  EXPECT_NE(csv.find("x,1,0.01,0.707106781"), std::string::npos) << csv;
}

// A time column that is not uniform (0, 0.01, 0.05, 0.06: the step is 0.02 on
// average, the second sample is off by half of it) is refused, naming the sample;
// a cell that is not a number is refused naming the file's line.
TEST(Allan, RejectsANonUniformTimeColumnAndANonNumberNamingWhere) {
  const TempDir dir = FreshTempDir("ps_allan_bad");
  const fs::path uneven = dir / "uneven.csv";
  WriteLog(uneven, "0,1,1,1\n0.01,1,1,1\n0.05,1,1,1\n0.06,1,1,1\n");
  EXPECT_NE(ErrorOf(uneven, dir)
                .find(uneven.string() + ": sample 2 breaks the uniform sampling"),
            std::string::npos);
  const fs::path word = dir / "word.csv";
  WriteLog(word, "0,1,1,1\n0.01,1,1,1\n0.02,1,abc,1\n0.03,1,1,1\n0.04,1,1,1\n");
  EXPECT_NE(ErrorOf(word, dir).find(word.string() +
                                    ":4: expected four finite numbers time,x,y,z"),
            std::string::npos);
  const fs::path missing = dir / "missing.csv";
  WriteLog(missing, "0,1,1,1\n0.01,1,1\n");
  EXPECT_NE(ErrorOf(missing, dir).find(missing.string() + ":3: expected four"),
            std::string::npos);
  const fs::path short_log = dir / "short.csv";
  WriteLog(short_log, "0,1,1,1\n0.01,1,1,1\n0.02,1,1,1\n");
  EXPECT_NE(ErrorOf(short_log, dir).find("needs at least 4 samples"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "allan.csv"));
}

TEST(Allan, NeedsAStudyOrALog) {
  AllanArgs args;
  EXPECT_THROW(RunAllan(std::nullopt, args), ConfigError);
  args.sensor = sim::SensorKind::kGyroscope;  // the study has an accelerometer only
  try {
    RunAllan(WhiteNoiseStudy(), args);
    ADD_FAILURE() << "a missing sensor section was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--sensor gyroscope"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
