// SPDX-License-Identifier: BSD-3-Clause
// The tables beside summary.csv (studies/study_tables.h): the first-order rig
// prediction against the simulator and the estimator, and the joint yield against the
// per-parameter ones.
#include "experiments/studies/study_tables.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "estimators/base/number_format.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/studies/run_study.h"
#include "sim/rig.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

void RunInto(const StudyConfig& config, const fs::path& dir) {
  RunStudyOptions options;
  options.out_dir = dir;
  options.threads = 2;
  options.command_line = "test";
  RunStudy(config, options);
}

// The cells of the rows of `csv` whose first cells are `prefix`, by column name.
std::vector<std::string> Column(const std::string& csv, const std::string& prefix,
                                const std::string& column) {
  const std::vector<std::string> lines = Lines(csv);
  const std::vector<std::string> header = CsvCells(lines.at(0));
  const auto at = static_cast<std::size_t>(
      std::find(header.begin(), header.end(), column) - header.begin());
  std::vector<std::string> cells;
  for (const std::string& line : lines) {
    if (line.starts_with(prefix)) cells.push_back(CsvCells(line).at(at));
  }
  return cells;
}

// A gyroscope on a 30 deg/s table with nearly no noise: its mean SF error is the
// rig's systematic one. 1200 samples at 100 Hz are 12 s, one whole turn of the table,
// so the horizontal Earth rate averages to zero over every window (rig.h: rho = 0),
// for the known-orientation methods too, which would otherwise see it as a
// zero-mean error of first order (W cos(lat) rho / w per visit).
const std::string kTable = Concat({R"(study: monte_carlo
name: rig_prediction
trials: 40
seed: 4
noise_generation: aggregate
positions: cube26
samples_per_position: 1200
sample_rate_hz: 100.0
gyroscope:
  method: mmpm
  turntable_rate_dps: 30.0
  scale_factor: [3.0e-4, -2.0e-4, 5.0e-4]
  bias_dps: [0.05, 0.05, 0.05]
  nonorthogonality_deg: [0.02, 0.02, 0.02]
  noise: { white_sigma_dps: 1.0e-6 }
  rig: { rate_error_ppm: 1000, site_latitude_deg: 56.5 }
)"});

// The mean SF error of MMPM (and SPM, MSPM) on the simulated rig sits on the
// first-order prediction: one way e + W sin(lat) / w, both ways e, times (1 + SF).
// One way the input is exactly w (1 + e) + W sin(lat) along each direction; what the
// prediction leaves out is of second order in W / w = 1.39e-4: turning both ways
// MMPM's pair of magnitudes w (1 + e) +- W sin(lat) fits no further from w (1 + e)
// than their root mean square, (W sin(lat) / w)^2 / 2 = 7e-9 above it. The noise (1e-6
// deg/s per sample, 1200 samples, 26 positions, 40 trials) moves the mean by ~1e-10.
// Hence 2e-8; the prediction is 1.1e-3, and a wrong sign or a missing Earth term (1.2e-4)
// is four decades off.
TEST(RigPrediction, IsTheMeanScaleFactorErrorOfTheSimulatedRig) {
  for (const char* method : {"mmpm", "mspm", "spm"}) {
    for (const char* both : {"false", "true"}) {
      SCOPED_TRACE(std::string(method) + ", both directions " + both);
      const StudyConfig config =
          ParseStudyConfig(kTable, "<test>",
                           {std::string("gyroscope.method=") + method,
                            std::string("gyroscope.rig.both_directions=") + both});
      const TempDir dir = FreshTempDir(std::string("rig_prediction_") + method + both);
      RunInto(config, dir);
      const std::string prediction = ReadFile(dir / "rig_prediction.csv");
      const std::string summary = ReadFile(dir / "summary.csv");
      const auto predicted =
          Column(prediction, "gyroscope,scale_factor,", "first_order_bias");
      const auto measured = Column(summary, "gyroscope,scale_factor,", "bias");
      ASSERT_EQ(predicted.size(), 3u);
      ASSERT_EQ(measured.size(), 3u);
      const double sf[3] = {3.0e-4, -2.0e-4, 5.0e-4};
      const double earth =
          std::string(both) == "true"
              ? 0.0
              : kEarthRateRadPerS * std::sin(56.5 * M_PI / 180) / (30 * M_PI / 180);
      for (int a = 0; a < 3; ++a) {
        // The prediction is the formula of sim/rig_first_order.h, to the cell's nine
        // digits ...
        EXPECT_NEAR(std::stod(predicted[a]), (1 + sf[a]) * (1e-3 + earth), 1e-11);
        // ... and the simulated rig's mean error.
        EXPECT_NEAR(std::stod(measured[a]), std::stod(predicted[a]), 2e-8) << a;
      }
    }
  }
}

TEST(RigPrediction, IsNotWrittenForAnIdealTableOrWithoutOne) {
  const StudyConfig ideal = ParseStudyConfig(
      kTable, "<test>",
      {"gyroscope.rig.rate_error_ppm=0", "gyroscope.rig.both_directions=true"});
  // An ideal table still has the Earth rate here: only with neither is there no file.
  const StudyConfig none = ParseStudyConfig(
      Concat(
          {"study: monte_carlo\nname: n\ntrials: 10\nseed: 1\n"
           "noise_generation: aggregate\npositions: cube26\nsamples_per_position: 100\n"
           "sample_rate_hz: 100.0\n",
           kGyroscopeYaml}),
      "<test>");
  const TempDir a = FreshTempDir("rig_prediction_ideal"), b = FreshTempDir("rig_none");
  RunInto(ideal, a);
  RunInto(none, b);
  EXPECT_TRUE(fs::exists(a / "rig_prediction.csv"));
  EXPECT_FALSE(fs::exists(b / "rig_prediction.csv"));
  EXPECT_FALSE(fs::exists(b / "yield.csv"));
}

// The joint yield counts the trials with every limited parameter within its limit: no
// more than any one parameter's yield, and its interval holds it.
TEST(JointYield, IsAtMostEveryParametersYield) {
  const StudyConfig config = LoadStudyConfig(
      std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/adis16354_population.yaml",
      {"trials=400", "navigation.durations_s=[1]"});
  const TempDir dir = FreshTempDir("joint_yield");
  RunInto(config, dir);
  const std::string yield = ReadFile(dir / "yield.csv");
  const std::string summary = ReadFile(dir / "summary.csv");
  ASSERT_EQ(Lines(yield).size(), 3u) << yield;
  for (const char* sensor : {"accelerometer", "gyroscope"}) {
    SCOPED_TRACE(sensor);
    const std::string row = std::string(sensor) + ",";
    const double joint = std::stod(Column(yield, row, "yield_pct").at(0));
    const double trials = std::stod(Column(yield, row, "trials").at(0));
    const double within = std::stod(Column(yield, row, "within_all").at(0));
    EXPECT_EQ(trials, 400);
    EXPECT_NEAR(joint, 100 * within / trials, 1e-6);  // 9 digits of the cell
    EXPECT_LE(std::stod(Column(yield, row, "yield_ci_low_pct").at(0)), joint);
    EXPECT_GE(std::stod(Column(yield, row, "yield_ci_high_pct").at(0)), joint);
    int limited = 0;
    for (const std::string& cell : Column(summary, row, "yield_pct")) {
      if (cell.empty()) continue;
      ++limited;
      EXPECT_LE(joint, std::stod(cell) + 1e-6);
    }
    EXPECT_EQ(std::stoi(Column(yield, row, "limited_parameters").at(0)), limited);
  }
}

// A sweep's report.md gives, beside the relative table, each point's RMS error and
// bound in the parameter's unit (as summary.csv has them, to three digits) and the
// joint yield with its exact interval (as yield.csv has it): a parameter sweep and a
// sample_size_sweep, whose reports are written apart.
TEST(JointYield, EverySweepsReportGivesTheAbsoluteErrorsAndTheYield) {
  const std::vector<std::string> kinds = EveryStudyKind("\nname: abs\nseed: 2\n", 200);
  const std::string tail = "sample_rate_hz: 819.2\nnoise_generation: aggregate\n";
  // Each sweep's points, as their rows in summary.csv and yield.csv begin, and as the
  // report's rows begin.
  const std::vector<std::pair<std::string, std::string>> sweep = {
      {"0,mspm,", "| 0 | mspm"}, {"0.1,mpm,", "| 0.1 | mpm"}};
  const std::vector<std::pair<std::string, std::string>> sizes = {{"100,", "| 100 "},
                                                                  {"1000,", "| 1000 "}};
  const TempDir dir = FreshTempDir("sweep_abs");
  for (const auto& [text, points] :
       {std::pair{kinds[3], sweep}, std::pair{kinds[1], sizes}}) {
    std::string study = Concat({text, tail});
    const std::string section = "accelerometer:\n";
    study.insert(study.find(section) + section.size(),
                 "  spec:\n    bias_mg: [0.03, 0.03, 0.03]\n");
    const StudyConfig config = ParseStudyConfig(study, "<test>");
    RunInto(config, dir / config.name);
    const std::string summary = ReadFile(dir / config.name / "summary.csv");
    const std::string yield = ReadFile(dir / config.name / "yield.csv");
    const std::vector<std::string> report =
        Lines(ReadFile(dir / config.name / "report.md"));
    for (const auto& point : points) {
      // Named, not bound: clang before 16 refuses a lambda that captures a
      // structured binding, and the sanitizer build is clang's.
      const std::string& prefix = point.first;
      const std::string& row_start = point.second;
      SCOPED_TRACE(prefix);
      const std::string row = prefix + "accelerometer,bias,x,";
      const std::string absolute =
          ThreeDigits(std::stod(Column(summary, row, "rms_error").at(0))) + " (" +
          ThreeDigits(std::stod(Column(summary, row, "crlb_std").at(0))) + ")";
      const std::string within =
          ThreeDigits(std::stod(Column(yield, prefix, "yield_pct").at(0))) + " (" +
          ThreeDigits(std::stod(Column(yield, prefix, "yield_ci_low_pct").at(0))) +
          " – " +
          ThreeDigits(std::stod(Column(yield, prefix, "yield_ci_high_pct").at(0))) + ")";
      const auto has = [&](const std::string& cell) {
        return std::any_of(report.begin(), report.end(), [&](const std::string& line) {
          return line.starts_with(row_start) && line.find(cell) != std::string::npos;
        });
      };
      EXPECT_TRUE(has(" " + absolute + " |")) << absolute;
      EXPECT_TRUE(has(" " + within + " |")) << within;
    }
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
