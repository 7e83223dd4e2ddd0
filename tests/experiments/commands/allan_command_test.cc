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

// imu.yaml of the generated white noise: accelerometer_noise_density is the largest
// axis's N in SI, N = sigma / sqrt(fs) = 4.7 mg / 10 = 4.609e-3 m/s^2/sqrt(Hz),
// within k of the fit's sigma (noise.csv: each axis's N, the EDF of 2^18 samples);
// the walk is 0 or within k of its sigma (there is none); update_rate is fs.
TEST(Allan, ImuYamlHoldsTheFittedNoiseInSi) {
  const TempDir dir = FreshTempDir("ps_allan_imu_yaml");
  AllanArgs args;
  args.samples = 1 << 18;
  args.seed = 5;
  args.out_dir = dir;
  RunAllan(WhiteNoiseStudy(), args);
  const double n_si = 4.7e-3 * 9.80665 / std::sqrt(100.0);
  const std::vector<std::string> lines = Lines(ReadFile(dir / "noise.csv"));
  ASSERT_EQ(lines.size(), 10u);
  EXPECT_EQ(lines[0], "axis,coefficient,value,sigma,unit");
  double largest = 0.0, sigma = 0.0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> c = CsvCells(lines[i]);
    if (c[1] == "white_noise_N") {
      EXPECT_EQ(c[4], "mg*sqrt(s)");
      EXPECT_NEAR(std::stod(c[2]), 0.47, kK * std::stod(c[3])) << lines[i];
      if (std::stod(c[2]) > largest) largest = std::stod(c[2]), sigma = std::stod(c[3]);
    }
  }
  const std::string yaml = ReadFile(dir / "imu.yaml");
  const auto value_of = [&](const std::string& key) {
    const std::size_t at = yaml.find(key + ": ");
    EXPECT_NE(at, std::string::npos) << key << " in\n" << yaml;
    return at == std::string::npos ? -1.0 : std::stod(yaml.substr(at + key.size() + 2));
  };
  EXPECT_NEAR(value_of("accelerometer_noise_density"), largest * 9.80665e-3, 1e-9);
  EXPECT_NEAR(value_of("accelerometer_noise_density"), n_si, kK * sigma * 9.80665e-3);
  EXPECT_GE(value_of("accelerometer_random_walk"), 0.0);
  EXPECT_EQ(value_of("update_rate"), 100.0);
  EXPECT_EQ(yaml.find("gyroscope_noise_density"), std::string::npos);
}

// A recorded log whose header gives no unit (and no --units) gets an imu.yaml that
// says why it holds no keys, rather than numbers in an unknown unit.
TEST(Allan, ImuYamlOfAUnitlessLogSaysWhy) {
  const TempDir dir = FreshTempDir("ps_allan_unitless");
  fs::create_directories(dir.path());
  std::ostringstream rows;
  for (int k = 0; k < 64; ++k) rows << k * 0.01 << ',' << k % 2 << ",0," << k % 3 << "\n";
  std::ofstream(dir / "log.csv") << rows.str();
  AllanArgs args;
  args.recorded_csv = dir / "log.csv";
  args.out_dir = dir;
  RunAllan(std::nullopt, args);
  const std::string yaml = ReadFile(dir / "imu.yaml");
  EXPECT_NE(yaml.find("imu.yaml needs SI; give --units"), std::string::npos) << yaml;
  EXPECT_EQ(yaml.find("noise_density"), std::string::npos);
  args.units = LogUnit::kG;
  RunAllan(std::nullopt, args);
  EXPECT_NE(ReadFile(dir / "imu.yaml").find("accelerometer_noise_density: "),
            std::string::npos);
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

// A time column with a missing sample (0, 0.01, 0.05, 0.06, 0.07: a step of four
// median periods) is refused, naming the line after it; the reader's own errors (a
// cell that is not a number, a row short of a field) name the file's line, as
// calibrate's do; fewer than 4 rows are refused.
TEST(Allan, RejectsAGapAndANonNumberNamingWhere) {
  const TempDir dir = FreshTempDir("ps_allan_bad");
  const fs::path uneven = dir / "uneven.csv";
  WriteLog(uneven, "0,1,1,1\n0.01,1,1,1\n0.05,1,1,1\n0.06,1,1,1\n0.07,1,1,1\n");
  EXPECT_NE(
      ErrorOf(uneven, dir).find(uneven.string() + ":4: a step of 0.04 s after line 3"),
      std::string::npos);
  const fs::path word = dir / "word.csv";
  WriteLog(word, "0,1,1,1\n0.01,1,1,1\n0.02,1,abc,1\n0.03,1,1,1\n0.04,1,1,1\n");
  EXPECT_NE(ErrorOf(word, dir).find(word.string() + ":4: column 2 (y): 'abc'"),
            std::string::npos);
  const fs::path missing = dir / "missing.csv";
  WriteLog(missing, "0,1,1,1\n0.01,1,1\n");
  EXPECT_NE(ErrorOf(missing, dir).find(missing.string() + ":3: expected 4 fields"),
            std::string::npos);
  const fs::path short_log = dir / "short.csv";
  WriteLog(short_log, "0,1,1,1\n0.01,1,1,1\n0.02,1,1,1\n");
  EXPECT_NE(ErrorOf(short_log, dir).find("3 rows; the Allan deviation needs 4 at least"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "allan.csv"));
}

// Timestamp jitter of +-10 % (a lab logger's) is no gap: the rows are taken at the
// mean rate, (N - 1) / (t_last - t_first).
TEST(Allan, JitteredTimestampsAreTakenAtTheirMeanRate) {
  const TempDir dir = FreshTempDir("ps_allan_jitter");
  std::ostringstream rows;
  for (int k = 0; k < 65; ++k) {
    const double jitter = k == 0 || k == 64 ? 0.0 : (k % 3 - 1) * 0.001;
    rows << k * 0.01 + jitter << ",1,2,3\n";
  }
  WriteLog(dir / "log.csv", rows.str());
  AllanArgs args;
  args.recorded_csv = dir / "log.csv";
  args.out_dir = dir;
  const std::string text = RunAllan(std::nullopt, args);
  EXPECT_NE(text.find("65 samples at 100 Hz"), std::string::npos) << text;
}

// A log without a header keeps its first row: every sample is in the deviation
// (N - 2m + 1 terms at m = 1: N - 1), also for the other separators and time units
// the reader takes (';', tabs, ms).
TEST(Allan, AHeaderlessLogKeepsEverySample) {
  const TempDir dir = FreshTempDir("ps_allan_headerless");
  fs::create_directories(dir.path());
  const std::vector<std::pair<std::string, std::string>> forms = {
      {",", "0.01"}, {";", "0.01"}, {"\t", "0.01"}, {",", "10"}};
  for (const auto& [separator, step] : forms) {
    std::ostringstream rows;
    for (int k = 0; k < 40; ++k) {
      rows << k * std::stod(step) << separator << (k % 2) << separator << k % 3
           << separator << 1.5 << "\n";
    }
    std::ofstream(dir / "log.csv") << rows.str();
    AllanArgs args;
    args.recorded_csv = dir / "log.csv";
    args.out_dir = dir;
    const std::string text = RunAllan(std::nullopt, args);
    EXPECT_NE(text.find("40 samples at 100 Hz"), std::string::npos)
        << separator << " " << step << ": " << text;
    const std::vector<std::string> lines = Lines(ReadFile(dir / "allan.csv"));
    ASSERT_GT(lines.size(), 1u);
    EXPECT_EQ(CsvCells(lines[1])[0], "x");
    EXPECT_EQ(CsvCells(lines[1])[1], "1");
    // x alternates 0, 1: avar(1) = (1/2) <(dy)^2> = 1/2 over every pair, 39 of them.
    EXPECT_EQ(CsvCells(lines[1])[3], "0.707106781") << lines[1];
  }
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
