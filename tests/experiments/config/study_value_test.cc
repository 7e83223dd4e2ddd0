// SPDX-License-Identifier: BSD-3-Clause
// A study as a value: read -> write -> read is the identity (every shipped study, and
// every key the schema has), a study built and changed in code by typed patches
// validates as a file does, and Validate refuses what a file could not say.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/base/units.h"
#include "experiments/config/key_error.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_patch.h"
#include "experiments/config/study_schema.h"
#include "experiments/config/study_yaml.h"
#include "experiments/config/sweep_points.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

const std::string kHeader = Table1Header("value", 100, 7);

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return "";
}

// Read, write, read: the same study, and the same text written again.
void ExpectRoundTrip(const StudyConfig& study, const std::string& what) {
  const std::string text = WriteStudyYaml(study);
  const StudyConfig again = ParseStudyConfig(text, what + " (written)");
  EXPECT_EQ(again, study) << what << ":\n" << text;
  EXPECT_EQ(WriteStudyYaml(again), text) << what;
}

TEST(StudyValue, EveryShippedStudyReadsBackAsItself) {
  int studies = 0;
  for (const auto& entry :
       fs::directory_iterator(std::string(MPCAL_SOURCE_DIR) + "/experiments/configs")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    ExpectRoundTrip(LoadStudyConfig(entry.path().string()), entry.path().string());
    ++studies;
  }
  EXPECT_GE(studies, 15);
}

// Every optional key away from its default, written and read back: the values in
// each key's unit survive the conversion to SI and back to the bit.
TEST(StudyValue, EveryKeyAwayFromItsDefaultReadsBackAsItself) {
  const std::string text = Concat(
      {"study: monte_carlo\nname: all_keys\ntrials: 4294967296\nseed: 4294967295\n"
       "noise_generation: raw\npositions: [[1, 0, 0], [0, 0.6, 0.8], [0, 0, -1],\n"
       "  [0.57735026918962573, 0.57735026918962573, 0.57735026918962573]]\n"
       "samples_per_position: 123\nsample_rate_hz: 100.3\ntransition_s: 0.7\n"
       "write_trials: true\nallow_unidentifiable: true\nmax_failure_fraction: 0.3\n"
       "log: {initial_static_s: 33.3, motion_s: 1.7, handheld_deg: 4.1, twist_deg: "
       "29.9,\n"
       "  timestamp_jitter: 0.11, adc_offset_counts: 32768.5,\n"
       "  known_angle_turn_deg: -359.5, known_angle_turn_s: 3.3,\n"
       "  known_angle_both_senses: true, gyroscope_late_s: -0.0375,\n"
       "  site_latitude_deg: 47.25, gyroscope_full_scale_dps: 187.5,\n"
       "  accelerometer_counts_per_mps2: 311.1, gyroscope_counts_per_dps: 14.3}\n"
       "navigation: {durations_s: [1.5, 60, 299.9], speed_mps: 7.7, turn_deg: -45.3,\n"
       "  turn_rate_dps: 13.1, mount_roll_deg: 20.2, mount_pitch_deg: -10.1}\n",
       R"(accelerometer:
  method: mpm
  weighting: full
  gravity_mps2: 9.8123
  scale_factor: [5.1e-4, -3.3e-4, 1.0e-3]
  bias_mg: [2.1, -0.7, 13.3]
  nonorthogonality_deg: [0.051, -0.02, 0.3]
  mounting_rotation_deg: [0.48, -0.4, 0.47]
  noise:
    white_sigma_mg: 4.71
    bias_instability_mg: 0.13
    bias_instability_tau_s: 77.7
    random_walk_mg_per_sqrt_s: 0.0031
    quantization_mg: 0.4672
    turn_on_bias_mg: 1.3
  rig: {pose_error_deg: 0.17}
  population_sd: {scale_factor: [1e-4, 2e-4, 3e-4], bias_mg: [1.1, 0, 0.3],
                  nonorthogonality_deg: [0.01, 0.02, 0.03]}
  spec: {scale_factor: [5e-4, 5e-4, 6e-4], bias_mg: [0.57, 0.58, 0.59],
         nonorthogonality_deg: [0.032, 0.033, 0.034]}
gyroscope:
  method: mmpm
  turntable_rate_dps: -33.3
  scale_factor: [3.1e-4, 3.0e-4, -2.9e-4]
  bias_dps: [0.051, -0.049, 0.3]
  nonorthogonality_deg: [0.021, 0.02, -0.019]
  noise:
    white_density_dps_per_sqrt_hz: 0.021
    random_walk_dps_per_sqrt_s: 0.0011
  rig: {pose_error_deg: 0.1, rate_error_ppm: 250.5, rate_jitter_ppm: 31.3,
        both_directions: true, site_latitude_deg: 56.5}
)"});
  const StudyConfig study = ParseStudyConfig(text, "all_keys.yaml");
  ExpectRoundTrip(study, "all keys");
  // Every key this study can hold was away from its default, so each was written
  // and read back: all but those of other kinds, and of the forms it does not use
  // (log.motion, log.motions_left_out and gyroscope.bias_from are the gyroscope's
  // integration's; calibrate_imu_prediction_test reads a design.yaml with them back).
  const std::vector<std::string> elsewhere = {
      "trials_at_samples_per_position",
      "total_samples",
      "sweep.keys",
      "sweep.values",
      "sweep.methods",
      "gyroscope.frame_rotation_deg",
      "accelerometer.noise.white_density_mg_per_sqrt_hz",
      "gyroscope.noise.white_sigma_dps",
      "log.motion",
      "log.motions_left_out",
      "gyroscope.bias_from"};
  for (const std::string& path : SchemaKeyPaths()) {
    const bool held = FindValueKey(path)->row->value.get(study).has_value();
    const bool expected =
        std::find(elsewhere.begin(), elsewhere.end(), path) == elsewhere.end() &&
        !path.starts_with("gyroscope.noise.bias_instability") &&
        !path.starts_with("gyroscope.noise.quantization") &&
        !path.starts_with("gyroscope.noise.turn_on") &&
        !path.starts_with("gyroscope.population_sd") &&
        !path.starts_with("gyroscope.spec");
    EXPECT_EQ(held, expected) << path;
  }
}

constexpr char kKindHeader[] =
    "\nname: kinds\nseed: 3\nnoise_generation: aggregate\nsample_rate_hz: 819.2\n";

TEST(StudyValue, EveryKindReadsBackAsItself) {
  for (const std::string& text : EveryStudyKind(kKindHeader, 8)) {
    ExpectRoundTrip(ParseStudyConfig(text, "kind.yaml"), text.substr(0, 30));
  }
}

// A study made in code from nothing but typed settings is the study its file makes.
TEST(StudyValue, BuiltInCodeByAPatch) {
  const StudyConfig from_file =
      ParseStudyConfig(kHeader + kAccelerometerYaml, "file.yaml");
  const StudyPatch patch = {
      {.key = "study", .value = std::string("monte_carlo")},
      {.key = "name", .value = std::string("value")},
      {.key = "trials", .value = std::int64_t{100}},
      {.key = "seed", .value = std::int64_t{7}},
      {.key = "noise_generation", .value = std::string("aggregate")},
      {.key = "positions", .value = std::string("cube26")},
      {.key = "samples_per_position", .value = std::int64_t{4100}},
      {.key = "sample_rate_hz", .value = 819.2},
      {.key = "accelerometer.method", .value = std::string("mpm")},
      {.key = "accelerometer.scale_factor", .value = Eigen::Vector3d::Constant(5.0e-4)},
      {.key = "accelerometer.bias_mg", .value = Eigen::Vector3d::Constant(2.0)},
      {.key = "accelerometer.nonorthogonality_deg",
       .value = Eigen::Vector3d::Constant(0.05)},
      {.key = "accelerometer.noise.white_sigma_mg", .value = 4.7},
  };
  EXPECT_EQ(Patched(StudyConfig{}, patch), from_file);
  // In any order: Apply applies in the schema's.
  StudyPatch reversed(patch.rbegin(), patch.rend());
  EXPECT_EQ(Patched(StudyConfig{}, reversed), from_file);
}

TEST(StudyValue, APatchChangesOnlyItsKeys) {
  const StudyConfig base =
      ParseStudyConfig(kHeader + kAccelerometerYaml + kGyroscopeYaml, "base.yaml");
  const StudyConfig patched =
      Patched(base, {{.key = "gyroscope.rig.pose_error_deg", .value = 0.25},
                     {.key = "trials", .value = std::int64_t{9}}});
  EXPECT_EQ(patched.trials, 9);
  EXPECT_EQ(patched.sensors[1].rig.pose_sigma_rad, DegToRad(0.25));
  StudyConfig expected = base;
  expected.trials = 9;
  expected.sensors[1].rig.pose_sigma_rad = DegToRad(0.25);
  EXPECT_EQ(patched, expected);
  // The same as the file with those keys.
  EXPECT_EQ(patched,
            ParseStudyConfig(kHeader + kAccelerometerYaml + kGyroscopeYaml, "base.yaml",
                             {"gyroscope.rig.pose_error_deg=0.25", "trials=9"}));
}

// A density is kept as stated: a patched sample rate changes the per-sample sigma,
// as the file with that rate would.
TEST(StudyValue, ADensityFollowsThePatchedSampleRate) {
  const std::string text =
      kHeader + Concat({"accelerometer:\n  method: mpm\n  scale_factor: [0, 0, 0]\n"
                        "  bias_mg: [1, 1, 1]\n  nonorthogonality_deg: [0, 0, 0]\n"
                        "  noise: { white_density_mg_per_sqrt_hz: 0.1 }\n"});
  const StudyConfig at_819 = ParseStudyConfig(text, "d.yaml");
  const StudyConfig at_100 = Patched(at_819, {{.key = "sample_rate_hz", .value = 100.0}});
  EXPECT_EQ(PerSampleNoise(at_100.sensors[0], at_100.sample_rate_hz).white_sigma,
            MilliGToMps2(0.1) * std::sqrt(100.0));
  EXPECT_EQ(at_100, ParseStudyConfig(text, "d.yaml", {"sample_rate_hz=100"}));
  // Setting one form of the white noise replaces the other.
  const StudyConfig sigma =
      Patched(at_819, {{.key = "accelerometer.noise.white_sigma_mg", .value = 4.7}});
  EXPECT_EQ(sigma.sensors[0].noise.white_density_per_sqrt_hz, 0.0);
  EXPECT_EQ(sigma.sensors[0].noise.white_sigma, MilliGToMps2(4.7));
}

TEST(StudyValue, APatchNamesItsBadKeyOrValue) {
  const StudyConfig base = ParseStudyConfig(kHeader + kAccelerometerYaml, "base.yaml");
  EXPECT_EQ(
      ErrorOf([&] { Patched(base, {{.key = "trails", .value = std::int64_t{9}}}); }),
      "unknown key 'trails'; did you mean 'trials'?");
  EXPECT_EQ(ErrorOf([&] { Patched(base, {{.key = "trials", .value = 9.5}}); }),
            "key 'trials': expected an integer, not 9.5");
  EXPECT_EQ(
      ErrorOf([&] { Patched(base, {{.key = "trials", .value = std::int64_t{0}}}); }),
      "key 'trials': value '0' must be an integer in [1, 4294967296]");
  EXPECT_EQ(
      ErrorOf([&] {
        Patched(base, {{.key = "accelerometer.scale_factor",
                        .value = Eigen::Vector3d(0, 0.7, 0)}});
      }),
      "key 'accelerometer.scale_factor[1]': value '0.7' must be within (-0.5, 0.5)");
  EXPECT_EQ(ErrorOf([&] {
              Patched(base, {{.key = "trials", .value = std::int64_t{9}},
                             {.key = "trials", .value = std::int64_t{8}}});
            }),
            "key 'trials': is given twice");
  EXPECT_EQ(ErrorOf([&] {
              Patched(base, {{.key = "total_samples", .value = std::int64_t{9}}});
            }),
            "key 'total_samples': is for study: position_sets only");
}

// Validate checks a study built in SI as it checks a file: a key's own rule in its
// unit, and the rules between keys.
TEST(StudyValue, ValidateRefusesWhatNoFileCouldSay) {
  const StudyConfig base = ParseStudyConfig(kHeader + kAccelerometerYaml, "base.yaml");
  StudyConfig bad = base;
  estimators::ParamVector xi = bad.sensors[0].truth.xi();
  xi[estimators::kSfY] = 0.7;
  bad.sensors[0].truth = estimators::CalibrationModel(xi);
  EXPECT_EQ(
      ErrorOf([&] { Validate(bad); }),
      "key 'accelerometer.scale_factor[1]': value '0.7' must be within (-0.5, 0.5)");
  bad = base;
  bad.sensors[0].noise.white_density_per_sqrt_hz = 1e-4;  // and its sigma
  EXPECT_EQ(ErrorOf([&] { Validate(bad); }),
            "key 'accelerometer.noise.white_density_mg_per_sqrt_hz': give either "
            "'white_sigma_mg' (per sample) or 'white_density_mg_per_sqrt_hz', not both");
  bad = base;
  bad.sensors.push_back(base.sensors[0]);
  EXPECT_EQ(ErrorOf([&] { Validate(bad); }),
            "the sensors: at most one of each kind, the accelerometer first");
  bad = base;
  bad.sensors[0].spec[estimators::kBiasY] = 1e-3;  // one limit of a group of three
  EXPECT_EQ(ErrorOf([&] { Validate(bad); }),
            "key 'accelerometer.spec.bias_mg': needs a limit for each of the three axes "
            "(or none)");
  bad = base;
  bad.samples_per_position = 0;
  EXPECT_EQ(ErrorOf([&] { Validate(bad); }),
            "key 'samples_per_position': missing (required)");
}

// The points of a sweep are the study patched at each value, not a study re-read.
TEST(StudyValue, SweepPointsAreTheStudyPatched) {
  const StudyConfig study =
      ParseStudyConfig(EveryStudyKind(kKindHeader, 8)[3], "sweep.yaml");
  const std::vector<SweepPoint> points = ParameterSweepPoints(study);
  ASSERT_EQ(points.size(), 4u);  // values [0, 0.1] x methods [mspm, mpm]
  StudyConfig expected = study;
  expected.variant = MonteCarloStudy{};
  expected.sensors[0].method = estimators::Method::kKnownOrientationLsq;
  expected.sensors[0].rig.pose_sigma_rad = DegToRad(0.1);
  expected.seed = PointSeed(study.seed, 1);
  EXPECT_EQ(points[2].value, "0.1");
  EXPECT_EQ(points[2].method, estimators::Method::kKnownOrientationLsq);
  EXPECT_EQ(points[2].config, expected);
}

}  // namespace
}  // namespace mpcal::experiments::testing
