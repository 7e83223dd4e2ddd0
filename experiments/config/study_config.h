// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A study as a value: what a study file says, in SI, built from YAML
// (study_yaml.h) or in code, changed by typed patches (study_patch.h), checked by one
// Validate and written back by WriteStudyYaml. Keys carry their units in a file
// (_mg, _dps, _deg, _hz, _mps2); every key is in the schema (study_schema.h) and
// documented in experiments/configs/README.md.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "estimators/gyro/gyro_integration.h"
#include "estimators/model/calibration_model.h"
#include "estimators/solvers/method.h"
#include "experiments/config/log_settings.h"
#include "experiments/config/navigation_settings.h"
#include "sim/generator.h"
#include "sim/position_set.h"
#include "sim/rig.h"
#include "sim/sensor_truth.h"

namespace mpcal::experiments {

// The weight of the norm method's fit: the paper's diagonal G (white noise), or
// the full covariance of the position means under the sensor's whole noise model
// (sim/mean_covariance.h), which is efficient when drift correlates the positions.
enum class Weighting { kDiagonal, kFull };

struct SensorStudyConfig {
  sim::SensorKind kind = sim::SensorKind::kAccelerometer;
  estimators::Method method = estimators::Method::kNorm;
  Weighting weighting = Weighting::kDiagonal;  // kFull: the norm method only
  // Signed reference [SI]: gravity [m/s^2] (accelerometer) or turntable rate [rad/s]
  // (gyroscope; negative = the table turns the other way).
  double reference = 0.0;
  estimators::CalibrationModel truth;  // SF [1], bias [m/s^2 | rad/s], th [rad]
  // The gyroscope by the rotations between the accelerometer's static poses
  // (method: integration, estimators/gyro/gyro_integration.h), from a whole log of
  // the study's poses and `log` motion (experiments/engine/integration_trial.h);
  // `method` is then kNorm and read by nothing, `reference` not used. Validate
  // states where it applies (monte_carlo, raw noise, an MPM accelerometer, no rig).
  bool integration = false;
  // Where the integration's fit observes the bias (`bias_from`): the first rest
  // only, the integration study's efficient default, or every rest, as calibrate
  // does by default (estimators::GyroBiasSource); integration only.
  estimators::GyroBiasSource integration_bias =
      estimators::GyroBiasSource::kInitialRestObserved;
  // The gyroscope by turns of known angle about the fixture's axes between rests of
  // a six-face session (method: known_angle, estimators/gyro/known_angle.h), from a
  // whole log of the study's poses, `log` motion and turns
  // (experiments/engine/known_angle_trial.h); `method` is then kNorm and read by
  // nothing, `reference` not used. Validate states where it applies (monte_carlo,
  // raw noise, the log's turns, no rig).
  bool known_angle = false;
  // The gyroscope's axes relative to the accelerometer's frame (rho of
  // estimators/gyro/gyro_frame_model.h) [rad]; zero for the accelerometer. The logs
  // of simulate-log and the integration method see it; MMPM cannot.
  Eigen::Vector3d frame_rotation_rad = Eigen::Vector3d::Zero();
  // The accelerometer's axes (and with them the gyroscope's) relative to the
  // fixture's frame of the poses (phi of estimators/model/mounting_rotation.h) [rad];
  // zero for the gyroscope. The logs of simulate-log carry it.
  Eigen::Vector3d mounting_rotation_rad = Eigen::Vector3d::Zero();
  // [m/s^2 | rad/s]. The white noise as stated: a per-sample sigma or a density (one
  // of them), so that a change of sample_rate_hz changes the per-sample sigma of a
  // density; PerSampleNoise resolves it.
  sim::NoiseModel noise;
  sim::RigErrors rig;  // [rad], relative, latitude [rad]
  // A population of sensors (`population_sd`): each trial's true xi drawn from
  // N(truth.xi(), diag(population_sd^2)) (experiments/engine/population.h) [SI];
  // zero entries are fixed at truth. All zero: one fixed sensor, as the paper's.
  estimators::ParamVector population_sd = estimators::ParamVector::Zero();
  // The largest acceptable |xi_hat - xi| of each parameter (`spec`) [SI]; absent:
  // no limit on that parameter. The yield counts the trials within.
  std::array<std::optional<double>, estimators::kNumParams> spec{};

  bool drawn() const { return (population_sd.array() > 0.0).any(); }
  // The gyroscope from a whole log of its own (integration or known angles), not
  // from the positions' generator and a turntable.
  bool from_log() const { return integration || known_angle; }
  bool has_spec() const {
    for (const auto& s : spec) {
      if (s) return true;
    }
    return false;
  }
  bool operator==(const SensorStudyConfig&) const = default;
};

// The noise of `sensor` with its white noise as a per-sample sigma at
// `sample_rate_hz` (sim::WhiteSigmaPerSample): what the bounds and the generators
// take.
sim::NoiseModel PerSampleNoise(const SensorStudyConfig& sensor, double sample_rate_hz);

// The method as the study file names it: "integration", "known_angle", or
// MethodLabel's name.
std::string_view MethodLabelOf(const SensorStudyConfig& sensor);

// The kinds of study, in the order of StudyVariant's alternatives.
enum class StudyKind { kMonteCarlo, kSampleSizeSweep, kPositionSets, kParameterSweep };
// "monte_carlo", "sample_size_sweep", "position_sets", "parameter_sweep", and back.
std::string_view StudyKindName(StudyKind kind);
std::optional<StudyKind> ParseStudyKind(std::string_view name);

// What each kind adds to the design point every study has (StudyConfig). A
// multi-point study varies that design point: its first point is the design point.

// monte_carlo: one design point.
struct MonteCarloStudy {
  bool operator==(const MonteCarloStudy&) const = default;
};

// sample_size_sweep: the design point at every samples_per_position of a grid
// (increasing), and the sizes at which every trial's estimate goes to trials.csv
// (absent: TrialsAtSamplesPerPosition's default).
struct SampleSizeSweepStudy {
  // The default grid: octaves from 16 to 20000 through 500, 4100 (the paper's size)
  // and 7000 (where the paper sees no further improvement).
  std::vector<int> samples_per_position = {16,   32,   64,   128,  256,   500,
                                           1000, 2000, 4100, 7000, 10000, 20000};
  std::optional<std::vector<int>> trials_at_samples_per_position;
  bool operator==(const SampleSizeSweepStudy&) const = default;
};
// The sizes of the grid whose fits go to trials.csv: the study's, or the grid's
// members among 500 and 7000 (Fig. 2b's).
std::vector<int> TrialsAtSamplesPerPosition(const SampleSizeSweepStudy& sweep);

// position_sets: the sets compared, and (optional) the total samples over all
// positions that every set gets (samples_per_position = total / positions; not with
// a set that gives its positions' own counts).
struct PositionSetsStudy {
  std::vector<sim::PositionSet> sets;
  std::optional<std::int64_t> total_samples;
  bool operator==(const PositionSetsStudy&) const = default;
};
// A set's samples per position at an equal total: total / its positions, rounded,
// at least 1. Without samples_per_position it is the design point's too (the first
// set's).
int SharedSamples(std::int64_t total_samples, const sim::PositionSet& set);

// parameter_sweep: the monte_carlo study run once for every value of `values` (and
// every method of `methods`), each value written to every key of `keys`
// (sweep_points.h).
struct ParameterSweepStudy {
  std::vector<std::string> keys;  // dotted value keys, e.g. gyroscope.rig.pose_error_deg
  std::vector<std::string> values;  // as written: each is read as every key reads it
  // The norm method is named "mpm" here, whatever the sensor calls it (MMPM for the
  // gyroscope); empty: each sensor's own method.
  std::vector<estimators::Method> methods;
  bool operator==(const ParameterSweepStudy&) const = default;
};

using StudyVariant = std::variant<MonteCarloStudy, SampleSizeSweepStudy,
                                  PositionSetsStudy, ParameterSweepStudy>;

struct StudyConfig {
  std::string name;
  std::int64_t trials = 0;
  std::uint64_t seed = 0;
  sim::NoiseGeneration noise_generation = sim::NoiseGeneration::kAggregate;
  // The design point: positions and samples per position (a multi-point study's
  // first point), the sample rate and the time between positions.
  sim::PositionSet positions;
  // N of every position without a count of its own; 0 when every position set
  // gives its positions' counts (positions.samples: a CSV's samples column).
  int samples_per_position = 0;
  double sample_rate_hz = 0.0;
  // Seconds between the last sample of a position and the first of the next,
  // beyond one sample period (sim::GeneratorOptions::transition_s), >= 0.
  double transition_s = 0.0;
  bool write_trials = false;
  // Run a design the bound calls not identifiable (a parameter the method estimates
  // is unobservable) instead of refusing it before the first trial; its report
  // marks every row.
  bool allow_unidentifiable = false;
  // A sensor whose share of failed fits at a design point exceeds this is reported
  // loudly (report.md, stderr); the statistics always use the converged fits only.
  double max_failure_fraction = 0.01;
  std::vector<SensorStudyConfig> sensors;  // accelerometer first, then gyroscope
  StudyVariant variant;                    // what the kind adds
  LogSettings log;                         // `mpcal simulate-log` only
  // The position error of the residuals after an outage (`navigation`): needs
  // both sensors; absent: not computed.
  std::optional<NavigationSettings> navigation;

  StudyKind kind() const { return static_cast<StudyKind>(variant.index()); }
  template <class Kind>
  const Kind& As() const {
    return std::get<Kind>(variant);
  }
  bool operator==(const StudyConfig&) const = default;
};

// The sensor of `kind`, or nullptr.
const SensorStudyConfig* FindSensor(const StudyConfig& study, sim::SensorKind kind);

// Checks every rule of a study: each key's own (its type's range, in the key's unit;
// study_schema.h) and every rule between keys (study_rules.cc) — the sensors, the
// study kinds, the sweep's points (each validated as a study of its own), the
// designs a method can or cannot fit; none is left for setup time. Throws KeyError
// naming the key, the value and the rule.
void Validate(const StudyConfig& study);

// Every file the study reads (positions CSVs, also those of a sweep's points, and
// the log's motion file), with
// the SHA-256 of the content it read: a resume refuses a run whose inputs have
// changed.
std::vector<std::pair<std::string, std::string>> StudyInputs(const StudyConfig& study);
// The files a study reads: `study_file` (unless empty) and the files of StudyInputs.
std::vector<std::filesystem::path> StudyInputFiles(
    const StudyConfig& study, const std::filesystem::path& study_file);

// The seed of point k of a multi-point study: seed + k * 0x9E3779B9 (mod 2^32), so
// that the Monte Carlo errors of the points are independent.
std::uint64_t PointSeed(std::uint64_t seed, std::size_t point);

}  // namespace mpcal::experiments
