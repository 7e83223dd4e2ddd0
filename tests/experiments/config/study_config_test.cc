// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/config/study_config.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/config/key_error.h"
#include "experiments/config/study_yaml.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

using estimators::Method;

// A valid study, in three pieces so that tests can leave a sensor out: the header
// and the shared sensor sections of test_files.h.
const std::string kHeader = Table1Header("base", 100, 7);
const std::string kBase = kHeader + kAccelerometerYaml + kGyroscopeYaml;

constexpr double kDegToRad = std::numbers::pi / 180.0;

std::string ConfigsDir() {
  return std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/";
}

// `text` with the first `from` replaced by `to`; fails the test if `from` is absent.
std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// 1-based line of the first occurrence of `needle`, counted independently of the
// parser.
int LineOf(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << "'" << needle << "' not in the text";
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}
std::string At(const std::string& text, const std::string& needle) {
  return "test.yaml:" + std::to_string(LineOf(text, needle)) + ":";
}

std::string ErrorOf(const std::string& text,
                    const std::vector<std::string>& overrides = {}) {
  try {
    ParseStudyConfig(text, "test.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return "";
}

void ExpectHasAll(const std::string& message, const std::vector<std::string>& parts) {
  for (const std::string& part : parts) {
    EXPECT_NE(message.find(part), std::string::npos)
        << "'" << part << "' not in the message: " << message;
  }
}

// A value error: the message names the line (of `line_of`, else of `to`), the key,
// the value and the constraint.
void ExpectValueError(const std::string& from, const std::string& to,
                      const std::string& key, const std::string& value,
                      const std::string& constraint, const std::string& line_of = "") {
  const std::string text = Replace(kBase, from, to);
  ExpectHasAll(ErrorOf(text), {At(text, line_of.empty() ? to : line_of),
                               "key '" + key + "'", "value '" + value + "'", constraint});
}

// ----------------------------------------------------------------------------------
// Values and conversions

TEST(UnitConversion, MatchesTheDefinitions) {
  EXPECT_DOUBLE_EQ(MilliGToMps2(1000.0), 9.80665);
  EXPECT_DOUBLE_EQ(MilliGToMps2(2.0), 2.0 * 9.80665e-3);
  EXPECT_DOUBLE_EQ(MpsToMilliG(9.80665), 1000.0);
  EXPECT_DOUBLE_EQ(DegToRad(180.0), std::numbers::pi);
  EXPECT_DOUBLE_EQ(RadToDeg(std::numbers::pi / 2.0), 90.0);
  EXPECT_DOUBLE_EQ(RadToDeg(DegToRad(0.05)), 0.05);
  EXPECT_DOUBLE_EQ(MpsToMilliG(MilliGToMps2(4.7)), 4.7);
}

// EXPECT_DOUBLE_EQ (4 ulp): the parser and the test may multiply in another order.
TEST(StudyConfig, ExampleFileParsesToSi) {
  const StudyConfig c = LoadStudyConfig(ConfigsDir() + "example.yaml");
  EXPECT_EQ(c.kind(), StudyKind::kMonteCarlo);
  EXPECT_EQ(StudyKindName(c.kind()), "monte_carlo");
  EXPECT_EQ(c.name, "example");
  EXPECT_EQ(c.trials, 2000);
  EXPECT_EQ(c.seed, 1u);
  EXPECT_EQ(c.noise_generation, sim::NoiseGeneration::kAggregate);
  EXPECT_EQ(c.positions.directions.size(), 26u);
  EXPECT_EQ(c.samples_per_position, 4100);
  EXPECT_DOUBLE_EQ(c.sample_rate_hz, 819.2);
  EXPECT_FALSE(c.write_trials);
  ASSERT_EQ(c.sensors.size(), 2u);

  const SensorStudyConfig& a = c.sensors[0];
  EXPECT_EQ(a.kind, sim::SensorKind::kAccelerometer);
  EXPECT_EQ(a.method, Method::kNorm);
  EXPECT_DOUBLE_EQ(a.reference, 9.80665);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(a.truth.scale_factor()[i], 5.0e-4);
    EXPECT_DOUBLE_EQ(a.truth.bias()[i], 2.0 * 9.80665e-3);
    EXPECT_DOUBLE_EQ(a.truth.theta_rad()[i], 0.05 * kDegToRad);
  }
  EXPECT_DOUBLE_EQ(a.noise.white_sigma, 4.7 * 9.80665e-3);

  const SensorStudyConfig& g = c.sensors[1];
  EXPECT_EQ(g.kind, sim::SensorKind::kGyroscope);
  EXPECT_EQ(g.method, Method::kNorm);
  EXPECT_DOUBLE_EQ(g.reference, 30.0 * kDegToRad);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(g.truth.scale_factor()[i], 3.0e-4);
    EXPECT_DOUBLE_EQ(g.truth.bias()[i], 0.05 * kDegToRad);
    EXPECT_DOUBLE_EQ(g.truth.theta_rad()[i], 0.02 * kDegToRad);
  }
  EXPECT_DOUBLE_EQ(g.noise.white_sigma, 0.60 * kDegToRad);
}

// The gyroscope by integration: turntable_or_not.yaml reads it, with its frame
// rotation; what it cannot run with is refused at the method, naming why.
TEST(StudyConfig, IntegrationIsTheGyroscopesAndNeedsItsSetting) {
  const std::string text = ReadFile(ConfigsDir() + "/turntable_or_not.yaml");
  const StudyConfig c = ParseStudyConfig(text, "test.yaml");
  ASSERT_EQ(c.sensors.size(), 2u);
  EXPECT_TRUE(c.sensors[1].integration);
  EXPECT_FALSE(c.sensors[0].integration);
  EXPECT_EQ(MethodLabelOf(c.sensors[1]), "integration");
  EXPECT_NEAR(c.sensors[1].frame_rotation_rad.y(), -0.8 * std::numbers::pi / 180.0,
              1e-15);
  ExpectHasAll(ErrorOf(text, {"noise_generation=aggregate"}),
               {"gyroscope.method", "noise_generation: raw"});
  ExpectHasAll(ErrorOf(text, {"accelerometer.method=mspm"}),
               {"gyroscope.method", "method: mpm"});
  ExpectHasAll(ErrorOf(text, {"gyroscope.rig.pose_error_deg=0.1"}),
               {"gyroscope.method", "ideal rig"});
  ExpectHasAll(ErrorOf(Replace(text, "  method: integration", "  method: integrate")),
               {"gyroscope.method", "integration"});
  ExpectHasAll(ErrorOf(Replace(text, "  method: mpm", "  method: integration")),
               {"accelerometer.method"});
}

// Where the integration observes the bias and which motions it leaves out: read,
// written back, and refused naming the key where they cannot apply (another method,
// a motion the log does not have, out of order, an unknown name), from --set and
// from the file's text.
TEST(StudyConfig, IntegrationBiasAndLeftOutMotionsAreTheIntegrations) {
  const std::string text = ReadFile(ConfigsDir() + "/turntable_or_not.yaml");
  const StudyConfig c =
      ParseStudyConfig(text, "test.yaml",
                       {"gyroscope.bias_from=all_rests", "log.motions_left_out=[3, 34]"});
  EXPECT_EQ(c.sensors[1].integration_bias, estimators::GyroBiasSource::kAllRests);
  EXPECT_EQ(c.log.motions_left_out, (std::vector<int>{3, 34}));
  EXPECT_EQ(ParseStudyConfig(WriteStudyYaml(c), "again.yaml"), c);
  EXPECT_EQ(ParseStudyConfig(text, "test.yaml").sensors[1].integration_bias,
            estimators::GyroBiasSource::kInitialRestObserved);
  // fibonacci:36 has 35 motions: 0 .. 34.
  ExpectHasAll(ErrorOf(text, {"log.motions_left_out=[35]"}),
               {"log.motions_left_out[0]", "'35'", "0 .. 34", "36 poses"});
  ExpectHasAll(ErrorOf(text, {"log.motions_left_out=[4, 2]"}),
               {"log.motions_left_out[1]", "'2'", "ascending"});
  ExpectHasAll(ErrorOf(text, {"log.motions_left_out=[-1]"}), {"log.motions_left_out"});
  ExpectHasAll(ErrorOf(text, {"gyroscope.bias_from=all-rests"}),
               {"gyroscope.bias_from", "all_rests"});
  const std::vector<std::string> turntable = {"gyroscope.method=mmpm",
                                              "accelerometer.method=mpm"};
  const auto with = [&](std::string more) {
    std::vector<std::string> all = turntable;
    all.push_back(std::move(more));
    return all;
  };
  ExpectHasAll(ErrorOf(text, with("log.motions_left_out=[1]")),
               {"log.motions_left_out", "method: integration"});
  ExpectHasAll(ErrorOf(text, with("gyroscope.bias_from=all_rests")),
               {"gyroscope.bias_from", "method: integration"});
  ExpectHasAll(ErrorOf(Replace(text, "  method: integration",
                               "  method: integration\n  bias_from: every_rest")),
               {"gyroscope.bias_from", "every_rest"});
}

// The gyroscope by known angles: turntable_or_not.yaml made a six-face session with
// turns (the overrides of scripts/mpcal_results/equal_time.py) reads it, with any
// accelerometer method; what it cannot run with is refused naming the key and why,
// each rule in another spelling too (--set and the file's text).
TEST(StudyConfig, KnownAngleIsTheGyroscopesAndNeedsTheLogsTurns) {
  const std::string text = ReadFile(ConfigsDir() + "/turntable_or_not.yaml");
  const std::vector<std::string> session = {"gyroscope.method=known_angle",
                                            "accelerometer.method=mspm", "positions=six",
                                            "log.known_angle_turn_deg=360"};
  const auto with = [&](std::vector<std::string> more) {
    more.insert(more.begin(), session.begin(), session.end());
    return more;
  };
  const StudyConfig c = ParseStudyConfig(text, "test.yaml", session);
  ASSERT_EQ(c.sensors.size(), 2u);
  EXPECT_TRUE(c.sensors[1].known_angle);
  EXPECT_FALSE(c.sensors[1].integration);
  EXPECT_TRUE(c.sensors[1].from_log());
  EXPECT_EQ(MethodLabelOf(c.sensors[1]), "known_angle");
  EXPECT_EQ(ParseStudyConfig(WriteStudyYaml(c), "again.yaml"), c);
  // No turns: the key that gives them, from --set and from the file.
  ExpectHasAll(ErrorOf(text, {"gyroscope.method=known_angle", "positions=six"}),
               {"log.known_angle_turn_deg", "gyroscope.method: known_angle"});
  ExpectHasAll(ErrorOf(Replace(text, "  method: integration", "  method: known_angle")),
               {"log.known_angle_turn_deg", "known_angle"});
  ExpectHasAll(ErrorOf(text, with({"noise_generation=aggregate"})),
               {"gyroscope.method", "known_angle", "noise_generation: raw"});
  ExpectHasAll(
      ErrorOf(text, with({"study=sample_size_sweep", "samples_per_position=[100, 200]"})),
      {"gyroscope.method", "monte_carlo"});
  ExpectHasAll(ErrorOf(text, with({"gyroscope.rig.pose_error_deg=0.1"})),
               {"gyroscope.method", "ideal rig"});
  ExpectHasAll(ErrorOf(text, with({"gyroscope.rig.both_directions=true"})),
               {"gyroscope.method", "ideal rig"});
  ExpectHasAll(ErrorOf(text, with({"gyroscope.weighting=full"})),
               {"gyroscope.method", "weighting: full"});
  ExpectHasAll(ErrorOf(text, with({"gyroscope.population_sd.bias_dps=[0.1, 0.1, 0.1]"})),
               {"gyroscope.population_sd", "known_angle"});
  ExpectHasAll(ErrorOf(text, with({"accelerometer.method=known_angle"})),
               {"accelerometer.method", "known_angle"});
  ExpectHasAll(ErrorOf(text, with({"gyroscope.method=known-angle"})),
               {"gyroscope.method", "known_angle"});
}

// adis16354_population.yaml: Table 3's spread in SI, the spec, the navigation
// section; what cannot run with them is refused naming the key and why.
TEST(StudyConfig, PopulationSpecAndNavigationAreReadAndChecked) {
  const std::string text = ReadFile(ConfigsDir() + "/adis16354_population.yaml");
  const StudyConfig c = ParseStudyConfig(text, "test.yaml");
  ASSERT_EQ(c.sensors.size(), 2u);
  EXPECT_TRUE(c.sensors[0].drawn() && c.sensors[1].drawn());
  EXPECT_DOUBLE_EQ(c.sensors[0].population_sd[estimators::kBiasX], 1.0 * 9.80665e-3);
  EXPECT_DOUBLE_EQ(c.sensors[1].population_sd[estimators::kBiasY], 0.25 * kDegToRad);
  EXPECT_DOUBLE_EQ(c.sensors[1].population_sd[estimators::kThetaZx], 0.02 * kDegToRad);
  ASSERT_TRUE(c.sensors[1].spec[estimators::kSfZ]);
  EXPECT_DOUBLE_EQ(*c.sensors[1].spec[estimators::kSfZ], 0.0106);
  ASSERT_TRUE(c.navigation);
  EXPECT_EQ(c.navigation->durations_s.size(), 10u);
  EXPECT_DOUBLE_EQ(RadToDeg(c.navigation->mount_roll_rad), 20.0);
  // A draw that could leave the model's domain (|mean| + 8.57 SD >= 0.5).
  ExpectHasAll(ErrorOf(text, {"accelerometer.population_sd.scale_factor=[0.06, 0, 0]"}),
               {"accelerometer.population_sd.scale_factor", "8.57"});
  ExpectHasAll(ErrorOf(text, {"gyroscope.spec.bias_dps=[0, 1, 1]"}),
               {"gyroscope.spec.bias_dps[0]", "> 0"});
  ExpectHasAll(ErrorOf(text, {"navigation.durations_s=[10, 5]"}),
               {"navigation.durations_s[1]", "exceed"});
  ExpectHasAll(ErrorOf(text, {"navigation.mount_pitch_deg=90"}),
               {"navigation.mount_pitch_deg"});
  ExpectHasAll(
      ErrorOf(text, {"study=sample_size_sweep", "samples_per_position=[100, 200]"}),
      {"navigation", "monte_carlo"});
  const std::string one_sensor = text.substr(0, text.find("gyroscope:"));
  ExpectHasAll(ErrorOf(one_sensor + "navigation:\n  durations_s: [10]\n"),
               {"navigation", "both an accelerometer and a gyroscope"});
  const std::string integration = ReadFile(ConfigsDir() + "/turntable_or_not.yaml");
  ExpectHasAll(ErrorOf(integration, {"gyroscope.population_sd.bias_dps=[0.1, 0.1, 0.1]"}),
               {"gyroscope.population_sd", "integration"});
}

TEST(StudyConfig, Table1FileLoads) {
  const StudyConfig c = LoadStudyConfig(ConfigsDir() + "table1.yaml");
  EXPECT_EQ(c.name, "table1");
  EXPECT_EQ(c.trials, 10000);
  EXPECT_EQ(c.seed, 1u);
  EXPECT_EQ(c.positions.directions.size(), 26u);
  EXPECT_EQ(c.samples_per_position, 4100);
  EXPECT_DOUBLE_EQ(c.sample_rate_hz, 819.2);
  ASSERT_EQ(c.sensors.size(), 2u);
  EXPECT_DOUBLE_EQ(c.sensors[0].truth.scale_factor()[0], 5.0e-4);
  EXPECT_DOUBLE_EQ(c.sensors[0].noise.white_sigma, 4.7 * 9.80665e-3);
  EXPECT_DOUBLE_EQ(c.sensors[1].reference, 30.0 * kDegToRad);
  EXPECT_DOUBLE_EQ(c.sensors[1].noise.white_sigma, 0.60 * kDegToRad);
}

TEST(StudyConfig, OptionalKeysTakeTheirDefaults) {
  const StudyConfig c = ParseStudyConfig(kBase, "test.yaml");
  EXPECT_FALSE(c.write_trials);
  EXPECT_DOUBLE_EQ(c.sensors[0].reference, 9.80665);
  const StudyConfig set = ParseStudyConfig(
      Replace(kBase, "  method: mpm\n", "  method: mpm\n  gravity_mps2: 9.81\n") +
          "write_trials: true\n",
      "test.yaml");
  EXPECT_TRUE(set.write_trials);
  EXPECT_DOUBLE_EQ(set.sensors[0].reference, 9.81);
}

TEST(StudyConfig, MethodsAndModesMap) {
  const std::string text = Replace(Replace(Replace(kBase, "method: mpm", "method: spm"),
                                           "method: mmpm", "method: mspm"),
                                   "aggregate", "raw");
  const StudyConfig c = ParseStudyConfig(text, "test.yaml");
  EXPECT_EQ(c.sensors[0].method, Method::kSixPosition);
  EXPECT_EQ(c.sensors[1].method, Method::kKnownOrientationLsq);
  EXPECT_EQ(c.noise_generation, sim::NoiseGeneration::kRaw);
}

TEST(StudyConfig, WeightingIsDiagonalUnlessFullIsAsked) {
  const StudyConfig plain = ParseStudyConfig(kBase, "test.yaml");
  EXPECT_EQ(plain.sensors[0].weighting, Weighting::kDiagonal);
  EXPECT_EQ(plain.sensors[1].weighting, Weighting::kDiagonal);
  const StudyConfig full = ParseStudyConfig(
      kBase, "test.yaml", {"accelerometer.weighting=full", "gyroscope.weighting=full"});
  EXPECT_EQ(full.sensors[0].weighting, Weighting::kFull);
  EXPECT_EQ(full.sensors[1].weighting, Weighting::kFull);
}

TEST(StudyConfig, NegativeTurntableRateKeepsItsSign) {
  const StudyConfig c = ParseStudyConfig(
      Replace(kBase, "turntable_rate_dps: 30.0", "turntable_rate_dps: -30.0"),
      "test.yaml");
  EXPECT_DOUBLE_EQ(c.sensors[1].reference, -30.0 * kDegToRad);
}

TEST(StudyConfig, EitherSensorAlone) {
  const StudyConfig a = ParseStudyConfig(kHeader + kAccelerometerYaml, "test.yaml");
  ASSERT_EQ(a.sensors.size(), 1u);
  EXPECT_EQ(a.sensors[0].kind, sim::SensorKind::kAccelerometer);
  const StudyConfig g = ParseStudyConfig(kHeader + kGyroscopeYaml, "test.yaml");
  ASSERT_EQ(g.sensors.size(), 1u);
  EXPECT_EQ(g.sensors[0].kind, sim::SensorKind::kGyroscope);
}

TEST(StudyConfig, SeedCoversTheFull32BitRange) {
  EXPECT_EQ(ParseStudyConfig(Replace(kBase, "seed: 7", "seed: 4294967295"), "t").seed,
            4294967295u);
  EXPECT_EQ(ParseStudyConfig(Replace(kBase, "seed: 7", "seed: 0"), "t").seed, 0u);
}

// ----------------------------------------------------------------------------------
// Value errors: key, value, line, constraint

TEST(StudyConfigErrors, ValueOutOfRange) {
  ExpectValueError("white_sigma_mg: 4.7", "white_sigma_mg: -1",
                   "accelerometer.noise.white_sigma_mg", "-1", "must be > 0");
  ExpectValueError("white_sigma_dps: 0.60", "white_sigma_dps: 0",
                   "gyroscope.noise.white_sigma_dps", "0", "must be > 0");
  ExpectValueError("white_sigma_mg: 4.7", "white_sigma_mg: .nan",
                   "accelerometer.noise.white_sigma_mg", ".nan", "must be finite");
  ExpectValueError("turntable_rate_dps: 30.0", "turntable_rate_dps: 0",
                   "gyroscope.turntable_rate_dps", "0",
                   "must be within [0.001, 100000] deg/s in magnitude");
  ExpectValueError("  method: mpm\n", "  method: mpm\n  gravity_mps2: -9.8\n",
                   "accelerometer.gravity_mps2", "-9.8",
                   "must be within [0.001, 1000] m/s^2", "gravity_mps2");
  ExpectValueError("sample_rate_hz: 819.2", "sample_rate_hz: 0", "sample_rate_hz", "0",
                   "must be > 0");
}

// Finite values at scales the bound and the fits cannot resolve in double precision
// (sigma 5e-324 mg is 0 m/s^2; gravity 1e300 overflows the information) are refused
// at their key, from several sides: each reference, the white noise per sample and
// as a density, the bias, and the optional noise magnitudes.
TEST(StudyConfigErrors, ScalesBeyondDoublePrecisionAreRefusedAtTheirKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"accelerometer.gravity_mps2=1e300", "must be within [0.001, 1000] m/s^2"},
      {"accelerometer.gravity_mps2=1e-300", "must be within [0.001, 1000] m/s^2"},
      {"gyroscope.turntable_rate_dps=-1e300", "must be within [0.001, 100000] deg/s"},
      {"gyroscope.turntable_rate_dps=1e-300", "must be within [0.001, 100000] deg/s"},
      {"accelerometer.noise.white_sigma_mg=5e-324",
       "must be within [1e-09, 1e+06] (1e-12 to 1000 times gravity_mps2)"},
      {"accelerometer.noise.white_sigma_mg=1e300", "must be within [1e-09, 1e+06]"},
      {"gyroscope.noise.white_sigma_dps=1e-30",
       "must be within [3e-11, 3e+04] (1e-12 to 1000 times turntable_rate_dps)"},
      {"accelerometer.bias_mg=[0, 1e300, 0]", "each |value| must be within [0, 1e+06]"},
      {"accelerometer.noise.turn_on_bias_mg=1e9", "must be within [0, 1e+06]"},
  };
  for (const auto& [override, constraint] : cases) {
    const std::string key = override.substr(0, override.find('='));
    ExpectHasAll(ErrorOf(kBase, {override}), {"key '" + key + "'", constraint});
  }
  // The density is the white sigma times sqrt(f_s): its limit is the sigma's.
  const std::string density =
      Replace(kBase, "white_sigma_mg: 4.7", "white_density_mg_per_sqrt_hz: 1e-320");
  ExpectHasAll(ErrorOf(density),
               {"key 'accelerometer.noise.white_density_mg_per_sqrt_hz'",
                "1e-12 to 1000 times gravity_mps2"});
}

// A document whose root begins with ',' made yaml-cpp 0.7's LoadAll loop without end
// (the fuzzer's input in tests/fuzz/regressions/study_config/timeout-52cd...): it is
// refused first, naming the line, after blanks, comments, directives, markers,
// anchors and tags, in the first document or a later one. A ',' anywhere else is
// left to the YAML parser.
TEST(StudyConfigErrors, ADocumentBeginningWithACommaIsRefusedNamingTheLine) {
  const std::vector<std::pair<std::string, int>> cases = {
      {",\n", 1},
      {"# a comment\n\n  , x\n", 3},
      {"---\n,\n", 2},
      {"%YAML 1.2\n---\n, x\n", 3},
      {"a: 1\n---\n,\n", 3},
      {"a: 1\n...\n,\n", 3},
      {"&anchor !tag ,\n", 1},
      {"--- !t, MSPM, MMPM)\n", 1},
      {"&a, x\n", 1},
      {"a: 1\n--- ,\n", 2},
  };
  for (const auto& [text, line] : cases) {
    ExpectHasAll(ErrorOf(text), {"test.yaml:" + std::to_string(line) +
                                 ": invalid YAML: a document cannot begin with ','"});
  }
  EXPECT_EQ(ErrorOf("a: [1,\n, 2]\n").find("cannot begin with ','"), std::string::npos);
  ExpectHasAll(ErrorOf(kBase + "---\nb: 2\n"), {"YAML documents"});
}

TEST(StudyConfigErrors, VectorElementOutOfRangeNamesTheElement) {
  ExpectValueError("scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]",
                   "scale_factor: [5.0e-4, 0.7, 5.0e-4]", "accelerometer.scale_factor[1]",
                   "0.7", "must be within (-0.5, 0.5)");
  ExpectValueError("nonorthogonality_deg: [0.02, 0.02, 0.02]",
                   "nonorthogonality_deg: [0.02, 0.02, -12]",
                   "gyroscope.nonorthogonality_deg[2]", "-12",
                   "must be within (-10, 10) deg");
  ExpectValueError("bias_mg: [2.0, 2.0, 2.0]", "bias_mg: [2.0, .inf, 2.0]",
                   "accelerometer.bias_mg[1]", ".inf", "must be finite");
}

TEST(StudyConfigErrors, IntegersAndTheirRanges) {
  ExpectValueError("trials: 100", "trials: 0", "trials", "0",
                   "must be an integer in [1, 4294967296]");
  // Trial indices are 32-bit random keys (sim/normal.h).
  ExpectValueError("trials: 100", "trials: 4294967297", "trials", "4294967297",
                   "must be an integer in [1, 4294967296]");
  ExpectValueError("trials: 100", "trials: 2.5", "trials", "2.5", "must be an integer");
  ExpectValueError("seed: 7", "seed: 4294967296", "seed", "4294967296",
                   "must be an integer in [0, 4294967295]");
  ExpectValueError("seed: 7", "seed: -1", "seed", "-1", "must be an integer in [0, ");
  ExpectValueError("samples_per_position: 4100", "samples_per_position: 0",
                   "samples_per_position", "0", "must be an integer in [1, ");
}

TEST(StudyConfigErrors, WrongTypes) {
  ExpectValueError("bias_mg: [2.0, 2.0, 2.0]", "bias_mg: [2.0, abc, 2.0]",
                   "accelerometer.bias_mg[1]", "abc", "expected a number");
  ExpectValueError("white_sigma_mg: 4.7", "white_sigma_mg: \"4.7\"",
                   "accelerometer.noise.white_sigma_mg", "\"4.7\"", "expected a number");
  ExpectValueError("bias_dps: [0.05, 0.05, 0.05]", "bias_dps: [0.05, 0.05]",
                   "gyroscope.bias_dps", "[0.05, 0.05]",
                   "expected a list of 3 numbers, got 2 items");
  ExpectValueError("scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]", "scale_factor: 5.0e-4",
                   "accelerometer.scale_factor", "5.0e-4",
                   "expected a list of 3 numbers");
  ExpectValueError("sample_rate_hz: 819.2", "sample_rate_hz: [819.2]", "sample_rate_hz",
                   "[819.2]", "expected a number");
  const std::string text = kBase + "write_trials: maybe\n";
  ExpectHasAll(ErrorOf(text), {At(text, "write_trials"), "key 'write_trials'",
                               "value 'maybe'", "must be true or false"});
}

TEST(StudyConfigErrors, NamesAndChoices) {
  ExpectValueError("name: base", "name: a/b", "name", "a/b",
                   "must match [A-Za-z0-9_.-]+");
  ExpectValueError("name: base", "name: ..", "name", "..", "not be '.' or '..'");
  ExpectValueError("noise_generation: aggregate", "noise_generation: agregate",
                   "noise_generation", "agregate",
                   "must be one of aggregate, raw; did you mean 'aggregate'?");
  ExpectValueError("method: mpm", "method: mmpm", "accelerometer.method", "mmpm",
                   "use 'mpm' for the accelerometer");
  ExpectValueError("method: mmpm\n", "method: mpm\n", "gyroscope.method", "mpm",
                   "use 'mmpm' for the gyroscope", "mpm\n  turntable");
  ExpectValueError("method: mpm", "method: lsq", "accelerometer.method", "lsq",
                   "must be one of spm, mspm, mpm");
  ExpectValueError("method: mpm\n", "method: mpm\n  weighting: ful\n",
                   "accelerometer.weighting", "ful",
                   "must be one of diagonal, full; did you mean 'full'?", "weighting");
  ExpectValueError("method: mmpm\n", "method: mspm\n  weighting: full\n",
                   "gyroscope.weighting", "full", "needs method: mmpm", "weighting");
}

TEST(StudyConfigErrors, UnknownStudyKind) {
  ExpectValueError("study: monte_carlo", "study: montecarlo", "study", "montecarlo",
                   "did you mean 'monte_carlo'?");
}

// ----------------------------------------------------------------------------------
// Key errors

TEST(StudyConfigErrors, UnknownKeySuggestsTheNearest) {
  std::string text = Replace(kBase, "bias_mg:", "bias_m:");
  std::string message = ErrorOf(text);
  ExpectHasAll(message, {At(text, "bias_m:"), "unknown key 'accelerometer.bias_m'",
                         "did you mean 'bias_mg'?"});
  // The other sensor's unit: the suffix differs, the suggestion still finds it.
  text = Replace(kBase, "white_sigma_mg", "white_sigma_dps");
  ExpectHasAll(ErrorOf(text), {At(text, "white_sigma_dps"),
                               "unknown key 'accelerometer.noise.white_sigma_dps'",
                               "did you mean 'white_sigma_mg'?"});
  text = Replace(kBase, "trials:", "trails:");
  ExpectHasAll(ErrorOf(text), {At(text, "trails"), "did you mean 'trials'?"});
  // Nothing close: the valid keys are listed.
  text = kBase + "colour: blue\n";
  ExpectHasAll(ErrorOf(text), {At(text, "colour"), "unknown key 'colour'",
                               "expected one of: study, name, trials"});
}

TEST(StudyConfigErrors, DuplicateKey) {
  const std::string text = Replace(kBase, "seed: 7\n", "seed: 7\nseed: 8\n");
  ExpectHasAll(ErrorOf(text), {At(text, "seed: 8"), "key 'seed' is given twice"});
}

TEST(StudyConfigErrors, MissingKeys) {
  std::string text = Replace(kBase, "  bias_dps: [0.05, 0.05, 0.05]\n", "");
  ExpectHasAll(ErrorOf(text), {At(text, "gyroscope:"), "key 'gyroscope.bias_dps'",
                               "missing (required)"});
  text = Replace(kBase, "  noise: { white_sigma_mg: 4.7 }\n",
                 "  noise: { turn_on_bias_mg: 1 }\n");
  ExpectHasAll(ErrorOf(text), {"key 'accelerometer.noise.white_sigma_mg'", "missing"});
  text = Replace(kBase, "trials: 100\n", "");
  ExpectHasAll(ErrorOf(text), {"test.yaml: key 'trials': missing (required)"});
}

TEST(StudyConfigErrors, EmptyOrMistypedSection) {
  std::string text = kHeader + kAccelerometerYaml + "gyroscope:\n";
  ExpectHasAll(ErrorOf(text),
               {At(text, "gyroscope:"), "key 'gyroscope'", "the section is empty"});
  // A section documented as non-empty, given as {}: refused like the empty one, in
  // the file (flow or block style) and as an override.
  const std::string accelerometer_line = "  noise: { white_sigma_mg: 4.7 }\n";
  for (const std::string section : {"noise", "rig", "population_sd", "spec"}) {
    SCOPED_TRACE(section);
    for (const std::string& form : {section + ": {}", section + ":   {   }"}) {
      text = Replace(kBase, accelerometer_line,
                     section == "noise" ? "  " + form + "\n"
                                        : accelerometer_line + "  " + form + "\n");
      ExpectHasAll(ErrorOf(text),
                   {At(text, "  " + form), "key 'accelerometer." + section + "'",
                    "the section is empty"});
    }
    for (const std::string sensor : {"accelerometer", "gyroscope"}) {
      const std::string key = sensor + "." + section;
      ExpectHasAll(
          ErrorOf(kBase, {key + "={}"}),
          {"override '" + key + "={}'", "key '" + key + "'", "the section is empty"});
    }
  }
  for (const std::string section : {"log", "navigation"}) {
    text = kBase + section + ": {}\n";
    ExpectHasAll(ErrorOf(text), {At(text, section + ": {}"), "key '" + section + "'",
                                 "the section is empty"});
  }
  text = kHeader + kAccelerometerYaml + "gyroscope: 3\n";
  ExpectHasAll(ErrorOf(text), {At(text, "gyroscope:"), "key 'gyroscope'", "value '3'",
                               "expected a map of keys"});
}

TEST(StudyConfigErrors, NoSensorAtAll) {
  ExpectHasAll(ErrorOf(kHeader),
               {"test.yaml: no sensor", "'accelerometer'", "'gyroscope'"});
}

TEST(StudyConfigErrors, UnparsableYamlEmptyFileMissingFile) {
  const std::string text =
      Replace(kBase, "bias_mg: [2.0, 2.0, 2.0]", "bias_mg: [2.0, 2.0");
  const std::string message = ErrorOf(text);
  ExpectHasAll(message, {"test.yaml:", "invalid YAML"});
  EXPECT_EQ(message.find("test.yaml:1:"), std::string::npos) << message;
  ExpectHasAll(ErrorOf(""), {"test.yaml: the study file is empty"});
  ExpectHasAll(ErrorOf("- 1\n- 2\n"), {"test.yaml:1:", "expected a map of keys"});
  try {
    LoadStudyConfig("/nonexistent/study.yaml");
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    ExpectHasAll(e.what(), {"/nonexistent/study.yaml", "cannot read the study file"});
  }
}

// ----------------------------------------------------------------------------------
// Positions

TEST(StudyConfigPositions, NamedSet) {
  const StudyConfig c = ParseStudyConfig(Replace(kBase, "cube26", "six"), "test.yaml");
  EXPECT_EQ(c.positions.directions.size(), 6u);
  EXPECT_EQ(c.positions.directions, sim::MakePositionSet("six").directions);
  ExpectValueError("positions: cube26", "positions: cube27", "positions", "cube27",
                   "is not a position set");
}

TEST(StudyConfigPositions, ExplicitList) {
  const StudyConfig c = ParseStudyConfig(
      Replace(kBase, "positions: cube26",
              "positions:\n  - [1, 0, 0]\n  - [0, -1, 0]\n  - [0, 0, 1]"),
      "test.yaml");
  ASSERT_EQ(c.positions.directions.size(), 3u);
  EXPECT_EQ(c.positions.directions[0], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(c.positions.directions[1], Eigen::Vector3d(0, -1, 0));
  EXPECT_EQ(c.positions.directions[2], Eigen::Vector3d(0, 0, 1));
}

TEST(StudyConfigPositions, BadItemIsPlaced) {
  const std::string list = "positions:\n  - [1, 0, 0]\n  - [1, 1, 0]\n  - [0, 0, 1]";
  std::string text = Replace(kBase, "positions: cube26", list);
  ExpectHasAll(ErrorOf(text),
               {At(text, "[1, 1, 0]"), "key 'positions[1]'", "value '[1, 1, 0]'"});
  text = Replace(kBase, "positions: cube26", "positions:\n  - [1, 0, 0]\n  - 3");
  ExpectHasAll(ErrorOf(text), {At(text, "- 3"), "key 'positions[1]'", "value '3'",
                               "expected a list of 3 numbers"});
  text = Replace(kBase, "positions: cube26", "positions: {x: 1}");
  ExpectHasAll(ErrorOf(text),
               {At(text, "positions"), "key 'positions'", "expected a set name"});
}

// ----------------------------------------------------------------------------------
// Overrides

TEST(StudyConfigOverrides, ScalarListAndNested) {
  const StudyConfig c =
      ParseStudyConfig(kBase, "test.yaml",
                       {"trials=10", "positions=[[1,0,0],[0,1,0],[0,0,1]]",
                        "accelerometer.noise.white_sigma_mg=1", "gyroscope.method=spm"});
  EXPECT_EQ(c.trials, 10);
  EXPECT_EQ(c.positions.directions.size(), 3u);
  EXPECT_DOUBLE_EQ(c.sensors[0].noise.white_sigma, 1.0 * 9.80665e-3);
  EXPECT_EQ(c.sensors[1].method, Method::kSixPosition);
  // The study written records the overrides and reads back as the same study.
  EXPECT_EQ(ParseStudyConfig(WriteStudyYaml(c), "written"), c);
}

// `mpcal run --trials 10 --set trials=0x10` ran 10 trials and never read 0x10.
TEST(StudyConfigOverrides, AKeyOverriddenTwiceIsAnError) {
  EXPECT_THROW(ParseStudyConfig(kBase, "t", {"trials=0x10", "trials=10"}), ConfigError);
  EXPECT_THROW(ParseStudyConfig(kBase, "t", {"trials=10", "trials=20"}), ConfigError);
}

TEST(StudyConfigOverrides, CreateASection) {
  // A new section from overrides alone: complete, it parses...
  const StudyConfig c = ParseStudyConfig(
      kHeader + kAccelerometerYaml, "test.yaml",
      {"gyroscope.method=mmpm", "gyroscope.turntable_rate_dps=10",
       "gyroscope.scale_factor=[0, 0, 0]", "gyroscope.bias_dps=[0.1, 0.2, 0.3]",
       "gyroscope.nonorthogonality_deg=[0, 0, 0]",
       "gyroscope.noise.white_sigma_dps=0.5"});
  ASSERT_EQ(c.sensors.size(), 2u);
  EXPECT_DOUBLE_EQ(c.sensors[1].truth.bias()[2], 0.3 * kDegToRad);
  EXPECT_DOUBLE_EQ(c.sensors[1].noise.white_sigma, 0.5 * kDegToRad);
  // ...incomplete, validation names the missing key and the override.
  ExpectHasAll(
      ErrorOf(kHeader + kAccelerometerYaml, {"gyroscope.noise.white_sigma_dps=0.5"}),
      {"test.yaml: override 'gyroscope.noise.white_sigma_dps=0.5'",
       "key 'gyroscope.method': missing (required)"});
}

TEST(StudyConfigOverrides, BadValueNamesTheOverride) {
  ExpectHasAll(ErrorOf(kBase, {"accelerometer.noise.white_sigma_mg=-1"}),
               {"test.yaml: override 'accelerometer.noise.white_sigma_mg=-1'",
                "key 'accelerometer.noise.white_sigma_mg'", "value '-1'", "must be > 0"});
  ExpectHasAll(ErrorOf(kBase, {"positions=[[1,0,0],[0,1]]"}),
               {"override 'positions=[[1,0,0],[0,1]]'", "key 'positions[1]'",
                "expected a list of 3 numbers"});
}

TEST(StudyConfigOverrides, BadPath) {
  ExpectHasAll(ErrorOf(kBase, {"accelerometer.nois.white_sigma_mg=1"}),
               {"test.yaml: override 'accelerometer.nois.white_sigma_mg=1'",
                "unknown key 'accelerometer.nois'", "did you mean 'noise'?"});
  ExpectHasAll(ErrorOf(kBase, {"trials.max=1"}),
               {"override 'trials.max=1'", "key 'trials' is a value, not a section"});
  ExpectHasAll(ErrorOf(kBase, {"accelerometer..method=mpm"}), {"empty key"});
}

TEST(StudyConfigOverrides, MissingEqualsOrBadYaml) {
  ExpectHasAll(ErrorOf(kBase, {"trials10"}),
               {"test.yaml: override 'trials10'", "expected key.path=value"});
  ExpectHasAll(ErrorOf(kBase, {"positions=[[1,0,0"}),
               {"override 'positions=[[1,0,0'", "not valid YAML"});
}

// ----------------------------------------------------------------------------------
// Noise processes and transition_s

TEST(StudyConfigNoise, ProcessesAreOffByDefault) {
  const StudyConfig c = ParseStudyConfig(kBase, "test.yaml");
  EXPECT_EQ(c.transition_s, 0.0);
  for (const SensorStudyConfig& s : c.sensors) {
    EXPECT_EQ(s.noise.white_density_per_sqrt_hz, 0.0);
    EXPECT_EQ(s.noise.bias_instability_sigma, 0.0);
    EXPECT_EQ(s.noise.bias_instability_tau_s, 0.0);
    EXPECT_EQ(s.noise.random_walk_per_sqrt_s, 0.0);
    EXPECT_EQ(s.noise.quantization_step, 0.0);
    EXPECT_EQ(s.noise.turn_on_sigma, 0.0);
  }
}

// The density becomes the per-sample sigma density * sqrt(sample_rate_hz) at load
// time (the model keeps no density); every other key converts with the sensor unit.
TEST(StudyConfigNoise, EveryKeyConvertsToSi) {
  std::string text =
      Replace(kBase, "noise_generation: aggregate", "noise_generation: raw");
  text = Replace(text, "  noise: { white_sigma_mg: 4.7 }\n",
                 "  noise:\n"
                 "    white_density_mg_per_sqrt_hz: 0.15\n"
                 "    bias_instability_mg: 0.05\n"
                 "    bias_instability_tau_s: 100\n"
                 "    random_walk_mg_per_sqrt_s: 0.002\n"
                 "    quantization_mg: 0.4672\n"
                 "    turn_on_bias_mg: 1.5\n");
  text = Replace(text, "  noise: { white_sigma_dps: 0.60 }\n",
                 "  noise:\n"
                 "    white_sigma_dps: 0.60\n"
                 "    bias_instability_dps: 0.015\n"
                 "    bias_instability_tau_s: 40\n"
                 "    random_walk_dps_per_sqrt_s: 0.001\n"
                 "    quantization_dps: 0.07326\n"
                 "    turn_on_bias_dps: 0.25\n");
  text += "transition_s: 2.5\n";
  const StudyConfig c = ParseStudyConfig(text, "test.yaml");
  EXPECT_EQ(c.transition_s, 2.5);
  // The density as stated (a change of sample_rate_hz changes the per-sample sigma),
  // and its per-sample sigma where the bounds and generators take it.
  const sim::NoiseModel& a = c.sensors[0].noise;
  EXPECT_EQ(a.white_sigma, 0.0);
  EXPECT_DOUBLE_EQ(a.white_density_per_sqrt_hz, 0.15 * 9.80665e-3);
  EXPECT_DOUBLE_EQ(PerSampleNoise(c.sensors[0], c.sample_rate_hz).white_sigma,
                   0.15 * 9.80665e-3 * std::sqrt(819.2));
  EXPECT_EQ(PerSampleNoise(c.sensors[0], c.sample_rate_hz).white_density_per_sqrt_hz,
            0.0);
  EXPECT_DOUBLE_EQ(a.bias_instability_sigma, 0.05 * 9.80665e-3);
  EXPECT_EQ(a.bias_instability_tau_s, 100.0);
  EXPECT_DOUBLE_EQ(a.random_walk_per_sqrt_s, 0.002 * 9.80665e-3);
  EXPECT_DOUBLE_EQ(a.quantization_step, 0.4672 * 9.80665e-3);
  EXPECT_DOUBLE_EQ(a.turn_on_sigma, 1.5 * 9.80665e-3);
  const sim::NoiseModel& g = c.sensors[1].noise;
  EXPECT_DOUBLE_EQ(g.white_sigma, 0.60 * kDegToRad);
  EXPECT_DOUBLE_EQ(g.bias_instability_sigma, 0.015 * kDegToRad);
  EXPECT_EQ(g.bias_instability_tau_s, 40.0);
  EXPECT_DOUBLE_EQ(g.random_walk_per_sqrt_s, 0.001 * kDegToRad);
  EXPECT_DOUBLE_EQ(g.quantization_step, 0.07326 * kDegToRad);
  EXPECT_DOUBLE_EQ(g.turn_on_sigma, 0.25 * kDegToRad);
  // A zero magnitude is allowed and means off.
  const StudyConfig off =
      ParseStudyConfig(Replace(kBase, "white_sigma_mg: 4.7",
                               "white_sigma_mg: 4.7, random_walk_mg_per_sqrt_s: 0"),
                       "test.yaml");
  EXPECT_EQ(off.sensors[0].noise.random_walk_per_sqrt_s, 0.0);
}

TEST(StudyConfigNoise, ExactlyOneWhiteNoiseKey) {
  std::string text = Replace(kBase, "white_sigma_mg: 4.7",
                             "white_sigma_mg: 4.7, white_density_mg_per_sqrt_hz: 0.1");
  ExpectHasAll(ErrorOf(text), {"key 'accelerometer.noise.white_density_mg_per_sqrt_hz'",
                               "give either 'white_sigma_mg' (per sample) or "
                               "'white_density_mg_per_sqrt_hz', not both"});
  text = Replace(kBase, "white_sigma_dps: 0.60", "turn_on_bias_dps: 0.1");
  ExpectHasAll(ErrorOf(text),
               {At(text, "turn_on_bias_dps"),
                "key 'gyroscope.noise.white_sigma_dps': missing (required): "
                "give 'white_sigma_dps' (per sample) or "
                "'white_density_dps_per_sqrt_hz'"});
  ExpectValueError("white_sigma_mg: 4.7", "white_density_mg_per_sqrt_hz: 0",
                   "accelerometer.noise.white_density_mg_per_sqrt_hz", "0",
                   "must be > 0");
}

TEST(StudyConfigNoise, BiasInstabilityNeedsBothKeys) {
  std::string text = Replace(kBase, "white_sigma_mg: 4.7",
                             "white_sigma_mg: 4.7, bias_instability_mg: 0.05");
  ExpectHasAll(ErrorOf(text),
               {"key 'accelerometer.noise.bias_instability_tau_s': missing",
                "give 'bias_instability_mg' and 'bias_instability_tau_s' "
                "together (or neither)"});
  text = Replace(kBase, "white_sigma_dps: 0.60",
                 "white_sigma_dps: 0.60, bias_instability_tau_s: 30");
  ExpectHasAll(ErrorOf(text), {"key 'gyroscope.noise.bias_instability_dps': missing"});
  ExpectValueError(
      "white_sigma_mg: 4.7",
      "white_sigma_mg: 4.7, bias_instability_mg: 0.05, bias_instability_tau_s: 0",
      "accelerometer.noise.bias_instability_tau_s", "0", "must be > 0");
}

TEST(StudyConfigNoise, MagnitudesMustBeNonNegative) {
  ExpectValueError("white_sigma_mg: 4.7",
                   "white_sigma_mg: 4.7, random_walk_mg_per_sqrt_s: -1",
                   "accelerometer.noise.random_walk_mg_per_sqrt_s", "-1", "must be >= 0");
  ExpectValueError("white_sigma_dps: 0.60",
                   "white_sigma_dps: 0.60, turn_on_bias_dps: .nan",
                   "gyroscope.noise.turn_on_bias_dps", ".nan", "must be finite");
  ExpectValueError(
      "white_sigma_dps: 0.60",
      "white_sigma_dps: 0.60, bias_instability_dps: -0.1, bias_instability_tau_s: 5",
      "gyroscope.noise.bias_instability_dps", "-0.1", "must be >= 0");
}

TEST(StudyConfigNoise, QuantizationNeedsRawGeneration) {
  const std::string text = Replace(kBase, "white_sigma_dps: 0.60",
                                   "white_sigma_dps: 0.60, quantization_dps: 0.07326");
  ExpectHasAll(ErrorOf(text),
               {At(text, "quantization_dps"), "key 'gyroscope.noise.quantization_dps'",
                "value '0.07326'", "needs noise_generation: raw"});
  const StudyConfig raw = ParseStudyConfig(text, "test.yaml", {"noise_generation=raw"});
  EXPECT_DOUBLE_EQ(raw.sensors[1].noise.quantization_step, 0.07326 * kDegToRad);
  // 0 is off, and allowed in aggregate mode.
  EXPECT_EQ(ParseStudyConfig(kBase, "test.yaml", {"gyroscope.noise.quantization_dps=0"})
                .sensors[1]
                .noise.quantization_step,
            0.0);
}

TEST(StudyConfigNoise, TransitionSeconds) {
  EXPECT_EQ(ParseStudyConfig(kBase, "test.yaml", {"transition_s=0"}).transition_s, 0.0);
  EXPECT_EQ(ParseStudyConfig(kBase, "test.yaml", {"transition_s=12.5"}).transition_s,
            12.5);
  ExpectHasAll(ErrorOf(kBase + "transition_s: -1\n"),
               {"key 'transition_s'", "value '-1'", "must be >= 0"});
}

TEST(StudyConfigNoise, UnknownNoiseKeySuggestsTheNearest) {
  const std::string text = Replace(kBase, "white_sigma_mg: 4.7",
                                   "white_sigma_mg: 4.7, bias_instability_tau: 3");
  ExpectHasAll(ErrorOf(text), {"unknown key 'accelerometer.noise.bias_instability_tau'",
                               "did you mean 'bias_instability_tau_s'?"});
}

// ----------------------------------------------------------------------------------
// The rig

TEST(StudyConfigRig, AbsentIsTheIdealRig) {
  for (const SensorStudyConfig& s : ParseStudyConfig(kBase, "test.yaml").sensors) {
    EXPECT_EQ(s.rig.pose_sigma_rad, 0.0);
    EXPECT_FALSE(s.rig.both_directions);
    EXPECT_EQ(s.rig.rate_error, 0.0);
    EXPECT_EQ(s.rig.rate_jitter_sigma, 0.0);
    EXPECT_FALSE(s.rig.latitude_rad.has_value());
  }
}

// EXPECT_DOUBLE_EQ: the parser and the test may multiply in another order.
TEST(StudyConfigRig, EveryKeyConvertsToSi) {
  const StudyConfig c = ParseStudyConfig(
      kBase, "test.yaml",
      {"accelerometer.rig.pose_error_deg=0.2", "gyroscope.rig.pose_error_deg=0.5",
       "gyroscope.rig.rate_error_ppm=-150", "gyroscope.rig.rate_jitter_ppm=20",
       "gyroscope.rig.both_directions=true", "gyroscope.rig.site_latitude_deg=56.5"});
  EXPECT_DOUBLE_EQ(c.sensors[0].rig.pose_sigma_rad, 0.2 * kDegToRad);
  const sim::RigErrors& g = c.sensors[1].rig;
  EXPECT_DOUBLE_EQ(g.pose_sigma_rad, 0.5 * kDegToRad);
  EXPECT_DOUBLE_EQ(g.rate_error, -150e-6);
  EXPECT_DOUBLE_EQ(g.rate_jitter_sigma, 20e-6);
  EXPECT_TRUE(g.both_directions);
  ASSERT_TRUE(g.latitude_rad.has_value());
  EXPECT_DOUBLE_EQ(*g.latitude_rad, 56.5 * kDegToRad);
}

TEST(StudyConfigRig, BadValuesNameTheKey) {
  ExpectHasAll(ErrorOf(kBase, {"accelerometer.rig.pose_error_deg=-0.1"}),
               {"key 'accelerometer.rig.pose_error_deg'", "value '-0.1'", ">= 0"});
  ExpectHasAll(ErrorOf(kBase, {"gyroscope.rig.site_latitude_deg=91"}),
               {"key 'gyroscope.rig.site_latitude_deg'", "[-90, 90]"});
  ExpectHasAll(ErrorOf(kBase, {"gyroscope.rig.rate_error_ppm=-1e6"}),
               {"key 'gyroscope.rig.rate_error_ppm'", "> -1000000"});
  ExpectHasAll(ErrorOf(kBase, {"gyroscope.rig.rate_jitter_ppm=-1"}),
               {"key 'gyroscope.rig.rate_jitter_ppm'", ">= 0"});
  ExpectHasAll(ErrorOf(kBase, {"gyroscope.rig.both_directions=2"}),
               {"key 'gyroscope.rig.both_directions'"});
  // 30 deg/s at 0.1 Hz is 300 deg a sample: the window mean is not defined.
  ExpectHasAll(
      ErrorOf(kBase, {"sample_rate_hz=0.1", "gyroscope.rig.site_latitude_deg=0"}),
      {"key 'gyroscope.rig.site_latitude_deg'", "half a turn per sample"});
}

// The turntable keys are not in the accelerometer's schema.
TEST(StudyConfigRig, TurntableKeysAreForTheGyroscope) {
  ExpectHasAll(ErrorOf(kBase, {"accelerometer.rig.site_latitude_deg=45"}),
               {"unknown key 'accelerometer.rig.site_latitude_deg'", "pose_error_deg"});
}

// A copy of `node` built in code, as the Python module builds a dict's: no place in
// a file (null marks), the tags of plain ("?") and quoted ("!") scalars kept.
YAML::Node Unplaced(const YAML::Node& node) {
  if (node.IsMap()) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& entry : node) map[entry.first.Scalar()] = Unplaced(entry.second);
    return map;
  }
  if (node.IsSequence()) {
    YAML::Node sequence(YAML::NodeType::Sequence);
    for (const YAML::Node& item : node) sequence.push_back(Unplaced(item));
    return sequence;
  }
  YAML::Node scalar(node.Scalar());
  scalar.SetTag(node.Tag());
  return scalar;
}

TEST(StudyConfigTree, ATreeBuiltInCodeIsTheStudyOfItsFile) {
  EXPECT_EQ(ReadStudyConfigTree(Unplaced(YAML::Load(kBase)), "tree"),
            ParseStudyConfig(kBase, "base.yaml"));
}

// Its messages name the source and the key, as a file's do, without a line.
TEST(StudyConfigTree, ItsMessagesNameTheKeyWithoutALine) {
  const auto message = [](const std::string& text) {
    try {
      ReadStudyConfigTree(Unplaced(YAML::Load(text)), "tree");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(
      message(Replace(kBase, "trials: 100", "trials: 0")).rfind("tree: key 'trials'", 0),
      0u)
      << message(Replace(kBase, "trials: 100", "trials: 0"));
  EXPECT_EQ(message(Replace(kBase, "trials: 100", "trialz: 100"))
                .rfind("tree: unknown key 'trialz'", 0),
            0u);
  // a quoted number is a text, not the number a key takes
  EXPECT_NE(
      message(Replace(kBase, "trials: 100", "trials: \"100\"")).find("key 'trials'"),
      std::string::npos);
  EXPECT_NE(message("[1, 2]").find("tree: expected a map of keys"), std::string::npos);
}

// The value of one key from a node built in code: what Study.set reads.
TEST(StudyConfigTree, AValueNodeReadsAsItsText) {
  const StudyKind kind = StudyKind::kMonteCarlo;
  EXPECT_EQ(
      ReadValueNode("accelerometer.bias_mg", Unplaced(YAML::Load("[1, 2.5, -3]")), kind),
      ReadValueText("accelerometer.bias_mg", "[1, 2.5, -3]", kind));
  EXPECT_THROW(ReadValueNode("accelerometer.bias_mgg", YAML::Load("1"), kind), KeyError);
  EXPECT_THROW(ReadValueNode("trials", Unplaced(YAML::Load("\"12\"")), kind), KeyError);
}

}  // namespace
}  // namespace mpcal::experiments::testing
