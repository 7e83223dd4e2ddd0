// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/fit_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/published_table.h"
#include "experiments/config/study_yaml.h"
#include "experiments/output/summary.h"
#include "experiments/studies/sensor_setup.h"

namespace mpcal::experiments {
namespace {

const std::string kSource =
    std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/table1.yaml";

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mpcal_fit_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

// A table made from the bound at known noise and rate, perturbed per cell by
// `perturb`, written as the published-table CSV.
template <typename Perturb>
std::filesystem::path MakeTable(const std::filesystem::path& dir,
                                const StudyConfig& truth, Perturb perturb) {
  const auto path = dir / "table.csv";
  std::ofstream out(path);
  out << "sensor,parameter,axis,relative_rms_pct\n";
  for (const SensorStudyConfig& s : truth.sensors) {
    for (const CrlbRow& r : BuildCrlbRows(s, SensorBoundsOf(truth, s))) {
      out << r.sensor << ',' << r.label.parameter << ',' << r.label.axis << ','
          << FormatNumber(perturb(*r.relative_crlb_pct)) << '\n';
    }
  }
  return path;
}

nlohmann::json Fit(const StudyConfig& start, const std::filesystem::path& table,
                   const std::filesystem::path& dir) {
  RunFitTable(start, {table, dir});
  std::ifstream in(dir / "fit.json");
  return nlohmann::json::parse(in);
}

// Cells exactly at the bound of (5.5 mg, 0.9 dps, 45 dps): the fit started from the
// study file's (4.7, 0.60, 30) recovers them to the Gauss-Newton tolerance and the
// %.9g printing of the cells (~1e-9 relative); 1e-6 leaves room for the
// finite-difference Jacobian.
TEST(FitTable, RecoversTheNoiseAndRateOfAnExactTable) {
  const auto dir = TempDir("exact");
  const StudyConfig truth =
      LoadStudyConfig(kSource, {"accelerometer.noise.white_sigma_mg=5.5",
                                "gyroscope.noise.white_sigma_dps=0.9",
                                "gyroscope.turntable_rate_dps=45"});
  const auto table = MakeTable(dir, truth, [](double r) { return r; });
  const nlohmann::json fit = Fit(LoadStudyConfig(kSource), table, dir);
  EXPECT_NEAR(fit["accelerometer"]["white_sigma_mg"]["value"].get<double>(), 5.5, 5.5e-6);
  EXPECT_NEAR(fit["gyroscope"]["white_sigma_dps"]["value"].get<double>(), 0.9, 0.9e-6);
  EXPECT_NEAR(fit["gyroscope"]["turntable_rate_dps"]["value"].get<double>(), 45.0, 45e-6);
  EXPECT_EQ(fit["cells"].size(), 18u);
  EXPECT_TRUE(std::filesystem::exists(dir / "fit_overrides.txt"));
  // The model is linear in (log sigma, log K) (studies/fit_table.cc): the solver
  // reports convergence, in a step or two.
  EXPECT_EQ(fit["status"], "converged");
  EXPECT_GE(fit["iterations"].get<int>(), 1);
  EXPECT_LE(fit["iterations"].get<int>(), 3);
}

// A study that gives the accelerometer's white noise as a density gets a density
// override (sigma / sqrt(fs)), which it accepts, and which brings back the fitted
// sigma (to the fit's 1e-6).
TEST(FitTable, OverridesUseTheStudysWhiteNoiseKey) {
  const auto dir = TempDir("density");
  const StudyConfig truth =
      LoadStudyConfig(kSource, {"accelerometer.noise.white_sigma_mg=5.5"});
  const auto table = MakeTable(dir, truth, [](double r) { return r; });
  std::ifstream in(kSource);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string sigma = "white_sigma_mg: 4.7";
  ASSERT_NE(yaml.find(sigma), std::string::npos);
  yaml.replace(yaml.find(sigma), sigma.size(), "white_density_mg_per_sqrt_hz: 0.164");
  RunFitTable(ParseStudyConfig(yaml, "density.yaml"), {table, dir});
  std::ifstream overrides_file(dir / "fit_overrides.txt");
  std::vector<std::string> overrides;
  for (std::string line; std::getline(overrides_file, line);) overrides.push_back(line);
  ASSERT_EQ(overrides.size(), 3u);
  EXPECT_EQ(overrides[0].rfind("accelerometer.noise.white_density_mg_per_sqrt_hz=", 0),
            0u)
      << overrides[0];
  EXPECT_EQ(overrides[1].rfind("gyroscope.noise.white_sigma_dps=", 0), 0u)
      << overrides[1];
  const StudyConfig fitted = ParseStudyConfig(yaml, "density.yaml", overrides);
  EXPECT_NEAR(PerSampleNoise(fitted.sensors[0], fitted.sample_rate_hz).white_sigma,
              MilliGToMps2(5.5), MilliGToMps2(5.5e-6));
}

// Cells scattered as Monte Carlo estimates over M = 500 trials would be (log sd
// 1/sqrt(2M)) and printed to one decimal. The implied M comes from 12 degrees of
// freedom (18 cells - 6 groups), so M_hat / M ~ 12 / chi2(12): it lies in [M/4, 4M]
// unless chi2(12) < 3 or > 48, probability < 0.4 %. Seed fixed, not tuned.
TEST(FitTable, ImpliedTrialsMatchTheScatterOfASimulatedTable) {
  const auto dir = TempDir("scatter");
  const StudyConfig truth = LoadStudyConfig(kSource);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> z(0.0, 1.0);  // test data only
  const double m = 500.0;
  const auto table = MakeTable(dir, truth, [&](double r) {
    return std::round(10.0 * r * std::exp(z(rng) / std::sqrt(2 * m))) / 10.0;
  });
  const nlohmann::json fit = Fit(truth, table, dir);
  ASSERT_FALSE(fit["implied_trials"]["value"].is_null());
  const double implied = fit["implied_trials"]["value"].get<double>();
  EXPECT_GT(implied, m / 4);
  EXPECT_LT(implied, 4 * m);
  EXPECT_TRUE(fit["consistency"]["consistent_at_5pct"].get<bool>() ||
              fit["consistency"]["p_value"].get<double>() > 1e-3);
}

TEST(FitTable, BadTableNamesTheLine) {
  const auto dir = TempDir("bad");
  {
    std::ofstream out(dir / "table.csv");
    out << "sensor,parameter,axis,relative_rms_pct\naccelerometer,scale_factor,w,8.1\n";
  }
  try {
    RunFitTable(LoadStudyConfig(kSource), {dir / "table.csv", dir});
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("table.csv:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'w'"), std::string::npos) << e.what();
  }
}

// The value field: decimal numbers only, a clear word for each kind of bad value;
// CRLF line ends are read like LF.
TEST(PublishedTable, ValuesAndLineEnds) {
  const std::string header = "sensor,parameter,axis,relative_rms_pct";
  const auto read = [&](const std::string& value, const char* end = "\n") {
    std::istringstream in(header + end + "accelerometer,bias,x," + value + end);
    return ReadPublishedTable(in, "t.csv");
  };
  EXPECT_EQ(read("8.1").front().relative_rms_pct, 8.1);
  EXPECT_EQ(read("8.1e0", "\r\n").front().relative_rms_pct, 8.1);
  const auto error_of = [&](const std::string& value) -> std::string {
    try {
      read(value);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  for (const char* bad : {"0x1p3", "inf", "nan", "-1", "0", "8.1%", ""}) {
    EXPECT_NE(error_of(bad).find("must be a decimal number > 0"), std::string::npos)
        << bad << ": " << error_of(bad);
  }
  for (const char* huge_or_tiny : {"1e400", "1e-400"}) {
    EXPECT_NE(error_of(huge_or_tiny).find("out of the range of a double"),
              std::string::npos)
        << error_of(huge_or_tiny);
  }
}

}  // namespace
}  // namespace mpcal::experiments
