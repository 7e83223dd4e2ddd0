#pragma once
// The study file (YAML): parsed, validated and converted to SI once, here, before any
// trial runs. Keys carry their units (_mg, _dps, _deg, _hz, _mps2); every key is
// documented in experiments/configs/README.md (the schema is study_schema.h).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/base/units.h"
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
  // (method: integration, estimators/gyro/gyro_integration.h), from a whole log of the
  // study's poses and `log` motion (experiments/engine/integration_trial.h); `method`
  // is then kNorm and read by nothing, `reference` not used. monte_carlo studies
  // only (study_config.cc checks the rest: raw noise, an MPM accelerometer, no rig).
  bool integration = false;
  // The gyroscope's axes relative to the accelerometer's frame (rho of
  // estimators/gyro/gyro_frame_model.h) [rad]; zero for the accelerometer. The logs of
  // simulate-log and the integration method see it; MMPM cannot.
  Eigen::Vector3d frame_rotation_rad = Eigen::Vector3d::Zero();
  sim::NoiseModel noise;  // [m/s^2 | rad/s]
  sim::RigErrors rig;     // [rad], relative, latitude [rad]
  // A population of sensors (`population_sd`): each trial's true xi drawn from
  // N(truth.xi(), diag(population_sd^2)) (experiments/engine/population.h) [SI];
  // zero entries are fixed at truth. All zero: one fixed sensor, as the paper's.
  estimators::ParamVector population_sd = estimators::ParamVector::Zero();
  // The largest acceptable |xi_hat - xi| of each parameter (`spec`) [SI]; absent:
  // no limit on that parameter. The yield counts the trials within.
  std::array<std::optional<double>, estimators::kNumParams> spec{};

  bool drawn() const { return (population_sd.array() > 0.0).any(); }
  bool has_spec() const {
    for (const auto& s : spec) {
      if (s) return true;
    }
    return false;
  }
};

// The method as the study file names it: "integration", or MethodLabel's name.
std::string_view MethodLabelOf(const SensorStudyConfig& sensor);

// The kinds of study, in the order of StudyVariant's alternatives.
enum class StudyKind { kMonteCarlo, kSampleSizeSweep, kPositionSets, kParameterSweep };
// "monte_carlo", "sample_size_sweep", "position_sets", "parameter_sweep".
std::string_view StudyKindName(StudyKind kind);

// What each kind adds to the design point every study has (StudyConfig). A
// multi-point study varies that design point: its first point is the design point.

// monte_carlo: one design point.
struct MonteCarloStudy {};

// sample_size_sweep: the design point at every samples_per_position of a grid
// (increasing), and the sizes at which every trial's estimate goes to trials.csv.
struct SampleSizeSweepStudy {
  std::vector<int> samples_per_position;
  std::vector<int> trials_at_samples_per_position;
};

// position_sets: the sets compared, and (optional) the total samples over all
// positions that every set gets (samples_per_position = total / positions; not with
// a set that gives its positions' own counts).
struct PositionSetsStudy {
  std::vector<sim::PositionSet> sets;
  std::optional<std::int64_t> total_samples;
};

// parameter_sweep: the monte_carlo study run once for every value of `values` (and
// every method of `methods`), each value written to every key of `keys`.
struct ParameterSweepStudy {
  std::vector<std::string> keys;  // dotted value keys, e.g. gyroscope.rig.pose_error_deg
  std::vector<std::string> values;  // YAML scalars, as written
  // The norm method is named "mpm" here, whatever the sensor calls it (MMPM for the
  // gyroscope); empty: each sensor's own method.
  std::vector<estimators::Method> methods;
  std::string column;  // the leading column: the keys' last part, or "value"
  // The study without `sweep` and with study: monte_carlo, as YAML text: what each
  // point overrides.
  std::string point_yaml;
};

using StudyVariant = std::variant<MonteCarloStudy, SampleSizeSweepStudy,
                                  PositionSetsStudy, ParameterSweepStudy>;

struct StudyConfig {
  std::string source;  // the file path (or "<string>")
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
  // Every file the study reads (positions CSVs, also those of a sweep's points), with
  // the SHA-256 of its content: a resume refuses a run whose inputs have changed.
  std::vector<std::pair<std::string, std::string>> inputs;
  // The study file after --set overrides, as YAML text: the manifest records it.
  std::string resolved_yaml;

  StudyKind kind() const { return static_cast<StudyKind>(variant.index()); }
  template <class Kind>
  const Kind& As() const {
    return std::get<Kind>(variant);
  }
};

// Loads `path`, applies each "key.path=value" override (the value is YAML: a scalar
// or a flow sequence such as [1, 0, 0]) and validates. Throws ConfigError.
StudyConfig LoadStudyConfig(const std::string& path,
                            const std::vector<std::string>& overrides = {});
// The same from text; `source` names it in messages.
StudyConfig ParseStudyConfig(const std::string& yaml_text, std::string_view source,
                             const std::vector<std::string>& overrides = {});

// The seed of point k of a multi-point study: seed + k * 0x9E3779B9 (mod 2^32), so
// that the Monte Carlo errors of the points are independent.
std::uint64_t PointSeed(std::uint64_t seed, std::size_t point);

// One point of a parameter_sweep: the value, the method (absent when the sweep has
// none) and the monte_carlo study it runs, with the seed of the value's index
// (PointSeed), so that every method of a value sees the same data.
struct SweepPoint {
  std::string value;
  std::optional<estimators::Method> method;
  StudyConfig config;
};
// The points of a parameter_sweep study, values outer and methods inner, each
// validated as a study of its own. Throws ConfigError naming the key and value.
std::vector<SweepPoint> ParameterSweepPoints(const StudyConfig& study);

}  // namespace mpcal::experiments
