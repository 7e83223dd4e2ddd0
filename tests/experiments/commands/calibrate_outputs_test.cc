// SPDX-License-Identifier: BSD-3-Clause
// What `mpcal calibrate` writes for a person to read, on simulated handheld count logs
// (log_handheld.yaml made shorter): the design's sample rate as the log's timestamps
// resolve it, one unit for the bias in calibration.json, report.md, design.yaml and
// the prediction, no relative error of an offset, the two sigma0 of --weighting full
// named apart, the prediction's report made by the calibrate command, and report.md's
// numbers to the digits that carry information.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "estimators/base/atomic_files.h"
#include "estimators/base/number_format.h"
#include "estimators/base/units.h"
#include "experiments/commands/calibrate_command.h"
#include "experiments/config/study_yaml.h"
#include "experiments/studies/sensor_setup.h"
#include "tests/experiments/calibration/simulated_calibration.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// `text` with each data row's time written with `decimals` decimals, as a logger of
// that resolution writes it (the +-10 % jitter keeps the rows in order at 1 ms).
std::string WithTimesRounded(const std::string& text, int decimals) {
  std::string out;
  for (const std::string& line : Lines(text)) {
    const std::size_t comma = line.find(',');
    if (line.empty() || line.starts_with('#') || comma == std::string::npos ||
        !(std::isdigit(static_cast<unsigned char>(line[0])) || line[0] == '-')) {
      out += line + "\n";
      continue;
    }
    char time[64];
    std::snprintf(time, sizeof time, "%.*f", decimals, std::stod(line.substr(0, comma)));
    out += time + line.substr(comma) + "\n";
  }
  return out;
}

// `mpcal calibrate DIR/imu.csv --sensor accelerometer --units counts --nominal-scale
// 300 --out DIR/cal --trials N` on `log_text` written there.
CalibrateArgs Calibration(const fs::path& dir, const std::string& log_text, int trials) {
  fs::create_directories(dir);
  WriteFileAtomically(dir / "imu.csv", log_text);
  CalibrateArgs a;
  a.log = (dir / "imu.csv").string();
  a.request.sensor = CalibrationSensor::kAccelerometer;
  a.units = LogUnit::kCounts;
  a.nominal_scale = {300.0};
  a.out = (dir / "cal").string();
  a.trials = trials;
  a.threads = 1;
  a.command_line = "mpcal calibrate " + a.log + " --out " + a.out;
  return a;
}

std::string LineStarting(const std::string& text, const std::string& start) {
  for (const std::string& line : Lines(text)) {
    if (line.starts_with(start)) return line;
  }
  return "";
}

json ReadJson(const fs::path& path) { return json::parse(ReadFile(path)); }

// The median period of a log at 4 decimals (0.1 ms) or 3 (1 ms) is a multiple of
// that step near 10 ms, so design.yaml says 100 Hz, not the 100.00000000009095 of
// subtracting the times; the log as simulate-log writes it (every digit of its
// jittered times) gives a rate of at most 8 digits (ns: 1e-9 of 0.01 s).
TEST(CalibrateOutputs, TheSampleRateIsWhatTheTimestampsResolve) {
  const TempDir dir = FreshTempDir("calibrate_rate");
  const SimulatedRecording rec =
      SimulateRecording(ExampleStudy("log_handheld.yaml", kShortHandheld), 1);
  for (const int decimals : {4, 3}) {
    const fs::path at = dir / std::to_string(decimals);
    const CalibrateArgs args = Calibration(at, WithTimesRounded(rec.text, decimals), 0);
    ASSERT_EQ(CalibrateCommand(args), kExitOk);
    EXPECT_EQ(LineStarting(ReadFile(at / "cal" / "design.yaml"), "sample_rate_hz:"),
              "sample_rate_hz: 100")
        << decimals << " decimals";
  }
  const CalibrateArgs args = Calibration(dir / "full", rec.text, 0);
  ASSERT_EQ(CalibrateCommand(args), kExitOk);
  const std::string rate =
      LineStarting(ReadFile(dir / "full" / "cal" / "design.yaml"), "sample_rate_hz:");
  EXPECT_TRUE(std::regex_match(rate, std::regex(R"(sample_rate_hz: 100(\.\d{1,5})?|)"
                                                R"(sample_rate_hz: 99\.\d{1,6})")))
      << rate;
}

// One unit for the bias: calibration.json's bias_mg is design.yaml's truth (bias_mg,
// which `mpcal crlb` and the prediction read) to rounding (the same double taken to
// mg, design.yaml's read back to SI and to mg again: a few eps, 1e-14 relative);
// report.md shows it beside its sigma in mg; the prediction's report gives the bias's
// absolute RMS and bound, no relative error of an offset, and says which calibrate
// command made it.
TEST(CalibrateOutputs, TheBiasHasOneUnitInEveryFileAndNoRelativeError) {
  const TempDir dir = FreshTempDir("calibrate_units");
  const SimulatedRecording rec =
      SimulateRecording(ExampleStudy("log_handheld.yaml", kShortHandheld), 1);
  const CalibrateArgs args = Calibration(dir, WithTimesRounded(rec.text, 4), 24);
  ASSERT_EQ(CalibrateCommand(args), kExitOk);
  const fs::path cal = dir / "cal";
  const json file = ReadJson(cal / "calibration.json");
  EXPECT_FALSE(file.at("parameters").contains("bias"));
  const json& bias_mg = file.at("parameters").at("bias_mg");
  const json& sigma_mg = file.at("standard_deviation").at("bias_mg");
  const StudyConfig design = LoadStudyConfig((cal / "design.yaml").string());
  const Eigen::Vector3d truth_mg = design.sensors.at(0).truth.bias() * MpsToMilliG(1.0);
  const std::string report = ReadFile(cal / "report.md");
  for (int a = 0; a < 3; ++a) {
    const double value = bias_mg.at(static_cast<std::size_t>(a));
    const double sigma = sigma_mg.at(static_cast<std::size_t>(a));
    EXPECT_NEAR(value, truth_mg[a], 1e-14 * std::abs(value)) << a;
    const std::string name = std::string("b_") + "xyz"[a];
    const std::string row = LineStarting(report, "| " + name + " |");
    EXPECT_TRUE(row.starts_with("| " + name + " | " + ReadableNumber(value, sigma) +
                                " | " + ReadableNumber(sigma, sigma) + " | "))
        << row;
    EXPECT_TRUE(row.ends_with(" | mg |")) << row;
  }
  const std::string prediction = ReadFile(cal / "prediction" / "report.md");
  EXPECT_NE(prediction.find("Made by `" + args.command_line + "`"), std::string::npos)
      << prediction;
  const std::string bias_row = LineStarting(prediction, "| bias | x | ");
  EXPECT_TRUE(
      bias_row.starts_with("| bias | x | " + ReadableNumber(truth_mg.x()) + " | mg | "))
      << bias_row;
  EXPECT_NE(bias_row.find(" | – | – | – | "), std::string::npos) << bias_row;
  const std::string sf_row = LineStarting(prediction, "| scale_factor | x | ");
  EXPECT_EQ(sf_row.find(" | – | – | – | "), std::string::npos) << sf_row;
}

// report.md is for reading: no number of eight decimals or more (the sigma's second
// digit fixes the last one: here ~1e-4 for SF, 0.1 mg, 0.01 deg), no "-0", and the
// same for the prediction's report.
TEST(CalibrateOutputs, TheReportsCarryTheDigitsThatInform) {
  const TempDir dir = FreshTempDir("calibrate_digits");
  const SimulatedRecording rec =
      SimulateRecording(ExampleStudy("log_handheld.yaml", kShortHandheld), 2);
  ASSERT_EQ(CalibrateCommand(Calibration(dir, rec.text, 24)), kExitOk);
  const std::regex noise(R"(\d\.\d{8,}|\d{9,}|(^|[ (])-0(\.0+)?( |$))");
  for (const fs::path& report :
       {dir / "cal" / "report.md", dir / "cal" / "prediction" / "report.md"}) {
    for (const std::string& line : Lines(ReadFile(report))) {
      if (line.find("Made by") != std::string::npos) continue;  // paths, not numbers
      if (line.find("sha256") != std::string::npos) continue;
      EXPECT_FALSE(std::regex_search(line, noise)) << report << ": " << line;
    }
  }
}

// --weighting full fits twice: calibration.json and report.md name the diagonal fit's
// sigma0 and the full-weight fit's apart, with the same values; the diagonal weight
// alone has no full-weight sigma0.
TEST(CalibrateOutputs, TheTwoSigma0OfAFullWeightHaveTwoNames) {
  const TempDir dir = FreshTempDir("calibrate_sigma0");
  std::vector<std::string> drift = kShortHandheld;
  drift.push_back("accelerometer.noise.random_walk_mg_per_sqrt_s=0.3");
  const SimulatedRecording rec =
      SimulateRecording(ExampleStudy("log_handheld.yaml", drift), 1);
  CalibrateArgs args = Calibration(dir / "full", rec.text, 0);
  args.request.weighting = FitWeighting::kFull;
  ASSERT_EQ(CalibrateCommand(args), kExitOk);
  const json file = ReadJson(dir / "full" / "cal" / "calibration.json");
  EXPECT_FALSE(file.contains("sigma0"));
  const double diagonal = file.at("sigma0_diagonal_weight");
  const double full = file.at("sigma0_full_weight");
  const std::string report = ReadFile(dir / "full" / "cal" / "report.md");
  EXPECT_NE(report.find("σ0 of the diagonal-weight fit = " + ReadableNumber(diagonal)),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("σ0 of the full-weight fit = " + ReadableNumber(full)),
            std::string::npos)
      << report;
  const CalibrateArgs plain = Calibration(dir / "diagonal", rec.text, 0);
  ASSERT_EQ(CalibrateCommand(plain), kExitOk);
  const json diagonal_file = ReadJson(dir / "diagonal" / "cal" / "calibration.json");
  EXPECT_TRUE(diagonal_file.contains("sigma0_diagonal_weight"));
  EXPECT_FALSE(diagonal_file.contains("sigma0_full_weight"));
  EXPECT_EQ(ReadFile(dir / "diagonal" / "cal" / "report.md").find("full-weight fit"),
            std::string::npos);
}

}  // namespace
}  // namespace mpcal::experiments::testing
