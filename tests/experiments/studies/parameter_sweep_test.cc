// SPDX-License-Identifier: BSD-3-Clause
// The parameter_sweep study: its points, their validation, and a run end to end.
#include "experiments/studies/parameter_sweep.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>
#include <sstream>

#include "estimators/base/config_error.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/config/sweep_points.h"
#include "experiments/studies/run_study.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

const std::string kStudy = Concat({R"(
study: parameter_sweep
name: sweep
trials: 300
seed: 5
noise_generation: aggregate
positions: cube26
samples_per_position: 4100
sample_rate_hz: 819.2
sweep:
  keys: [accelerometer.rig.pose_error_deg, gyroscope.rig.pose_error_deg]
  values: [0, 0.1]
  methods: [spm, mpm]
)",
                                   kAccelerometerYaml, kGyroscopeYaml});

std::string ErrorOf(const std::vector<std::string>& overrides,
                    const std::string& text = kStudy) {
  try {
    ParseStudyConfig(text, "sweep.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return "";
}

void ExpectHas(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << message;
}

// Values outer, methods inner; a value's methods share its seed; "mpm" is MMPM for
// the gyroscope; the value reaches every key, in SI.
TEST(ParameterSweep, PointsCoverValuesTimesMethods) {
  const StudyConfig c = ParseStudyConfig(kStudy, "sweep.yaml");
  ASSERT_EQ(c.kind(), StudyKind::kParameterSweep);
  EXPECT_EQ(SweepColumn(c.As<ParameterSweepStudy>()), "pose_error_deg");
  const std::vector<SweepPoint> points = ParameterSweepPoints(c);
  ASSERT_EQ(points.size(), 4u);
  EXPECT_EQ(points[1].value, "0");
  EXPECT_EQ(points[1].method, estimators::Method::kNorm);
  EXPECT_EQ(points[2].value, "0.1");
  EXPECT_EQ(points[2].method, estimators::Method::kSixPosition);
  EXPECT_EQ(points[0].config.seed, points[1].config.seed);
  EXPECT_EQ(points[0].config.seed, PointSeed(5, 0));
  EXPECT_EQ(points[2].config.seed, PointSeed(5, 1));
  EXPECT_NE(points[1].config.seed, points[2].config.seed);
  for (const SweepPoint& p : points) {
    EXPECT_EQ(p.config.kind(), StudyKind::kMonteCarlo);
    ASSERT_TRUE(p.method.has_value());
    const estimators::Method m = *p.method;
    for (const SensorStudyConfig& s : p.config.sensors) {
      EXPECT_EQ(s.method, m);
      EXPECT_DOUBLE_EQ(s.rig.pose_sigma_rad,
                       (p.value == "0" ? 0.0 : 0.1) * std::numbers::pi / 180.0);
    }
  }
}

// Without methods each sensor keeps its own; a key of a sensor the study does not
// have is an error (the override would create an incomplete section).
TEST(ParameterSweep, WithoutMethodsTheSensorsKeepTheirOwn) {
  const std::string text =
      Concat({kStudy.substr(0, kStudy.find("  methods:")), kAccelerometerYaml});
  const StudyConfig c = ParseStudyConfig(
      text, "sweep.yaml", {"sweep.keys=[accelerometer.rig.pose_error_deg]"});
  const std::vector<SweepPoint> points = ParameterSweepPoints(c);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_FALSE(points[0].method.has_value());
  EXPECT_EQ(points[0].config.sensors[0].method, estimators::Method::kNorm);
  ExpectHas(ErrorOf({}, text),
            "key 'sweep.keys[1]': value 'gyroscope.rig.pose_error_deg' is a key of the "
            "gyroscope, which the study has no section of");
}

TEST(ParameterSweep, BadSweepsNameTheKeyAndValue) {
  ExpectHas(ErrorOf({"study=monte_carlo"}), "is for study: parameter_sweep only");
  ExpectHas(ErrorOf({"sweep.values=[0, -1]"}), "value '-1' must be >= 0");
  ExpectHas(ErrorOf({"sweep.values=[0, -1]"}), "accelerometer.rig.pose_error_deg");
  ExpectHas(ErrorOf({"sweep.keys=[accelerometer.rig.pose_eror_deg]"}),
            "unknown key 'accelerometer.rig.pose_eror_deg'");
  ExpectHas(ErrorOf({"sweep.keys=[study]"}), "cannot be swept");
  ExpectHas(ErrorOf({"sweep.keys=[gyroscope.method]"}), "is set by sweep.methods");
  ExpectHas(ErrorOf({"sweep.methods=[spm, lsq]"}), "key 'sweep.methods[1]'");
  ExpectHas(ErrorOf({"sweep.values=[]"}), "expected a list of values");
  ExpectHas(ErrorOf({"sweep.values=[0, \"1,2\"]"}), "cannot hold a comma");
  const std::string no_sweep =
      kStudy.substr(0, kStudy.find("sweep:\n")) + kAccelerometerYaml;
  ExpectHas(ErrorOf({}, no_sweep), "key 'sweep': missing");
}

std::string SummaryWithoutLeadingColumns(const std::string& csv, int columns) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) {
    std::size_t at = 0;
    for (int c = 0; c < columns; ++c) at = line.find(',', at) + 1;
    out += line.substr(at) + "\n";
  }
  return out;
}

// A point is exactly the monte_carlo study it names: the sweep's rows of a point
// equal, to the byte, those of RunStudy on the point's config.
TEST(ParameterSweep, EveryPointIsItsMonteCarloStudy) {
  const StudyConfig c = ParseStudyConfig(kStudy, "sweep.yaml");
  const TempDir dir = FreshTempDir("sweep_run");
  RunStudyOptions options;
  options.out_dir = dir / "sweep";
  options.threads = 2;
  options.command_line = "test";
  const RunStudyOutcome outcome = RunStudy(c, options).outcome;
  EXPECT_EQ(outcome.trials_done, 4 * 300);
  const std::string summary = ReadFile(options.out_dir / "summary.csv");
  EXPECT_EQ(summary.rfind("pose_error_deg,method,sensor,", 0), 0u) << summary;
  EXPECT_EQ(summary.find("nan"), std::string::npos);
  const std::string report = ReadFile(options.out_dir / "report.md");
  ExpectHas(report, "| 0.1 | mmpm |");
  ExpectHas(report, "| 0 | spm |");

  const SweepPoint point = ParameterSweepPoints(c)[3];  // 0.1 deg, the norm method
  options.out_dir = dir / "point";
  RunStudy(point.config, options);
  std::string expected =
      SummaryWithoutLeadingColumns(ReadFile(options.out_dir / "summary.csv"), 0);
  expected = expected.substr(expected.find('\n') + 1);  // no header
  std::string rows;
  std::istringstream in(summary);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("0.1,mpm,", 0) == 0) rows += line + "\n";
  }
  EXPECT_EQ(SummaryWithoutLeadingColumns(rows, 2), expected);
}

}  // namespace
}  // namespace mpcal::experiments::testing
