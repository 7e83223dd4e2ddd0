// SPDX-License-Identifier: BSD-3-Clause
// Validate: every rule of a study, each stated once. A key's own rule (its range)
// is its schema row's (study_schema.h), checked here on every key the study holds;
// the rules between keys follow, in the order of the file's sections.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "estimators/base/number_text.h"
#include "experiments/config/internal/schema_access.h"
#include "experiments/config/key_error.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_schema.h"
#include "experiments/config/sweep_points.h"

namespace mpcal::experiments {
namespace {

using Place = KeyError::Place;
using sim::SensorKind;

std::string Item(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

// Every key's value has its row's type and satisfies its own rule; the sensors are
// one of each kind, the accelerometer first.
void CheckEveryKey(const StudyConfig& study) {
  for (const std::string& path : SchemaKeyPaths()) {
    const ValueSpec& spec = FindValueKey(path)->row->value;
    if (const KeyValue value = spec.get(study)) {
      schema::CheckValue(path, spec, *value, study.kind());
    }
  }
  for (std::size_t i = 1; i < study.sensors.size(); ++i) {
    if (!(study.sensors[i - 1].kind < study.sensors[i].kind)) {
      throw KeyError("", Place::kRaw,
                     "the sensors: at most one of each kind, the accelerometer first");
    }
  }
}

// ---------------------------------------------------------------------------------
// The design point

// Whether every position set of the study gives its positions' own sample counts
// (a PATH.csv with the samples column).
bool EverySetCounted(const StudyConfig& study) {
  if (const auto* sets = std::get_if<PositionSetsStudy>(&study.variant)) {
    return std::all_of(sets->sets.begin(), sets->sets.end(),
                       [](const sim::PositionSet& s) { return !s.samples.empty(); });
  }
  return !study.positions.samples.empty();
}

void CheckIncreasing(const std::vector<int>& sizes, const std::string& path) {
  for (std::size_t i = 1; i < sizes.size(); ++i) {
    if (sizes[i] <= sizes[i - 1]) {
      throw KeyError(Item(path, i), Place::kValue, "must exceed the one before",
                     std::to_string(sizes[i]));
    }
  }
}

// samples_per_position: needed unless every set gives its positions' counts or
// position_sets' total_samples gives them (the key's reader then sets the design
// point's: SharedSamples), and refused (it would be ignored) when every set gives
// them; a sweep sets every position's count, so its positions cannot have the
// column.
void CheckSampleSizes(const StudyConfig& study) {
  const bool counted = EverySetCounted(study);
  const auto* sweep = std::get_if<SampleSizeSweepStudy>(&study.variant);
  if (sweep == nullptr) {
    if (study.samples_per_position == 0 && !counted) {
      throw KeyError("samples_per_position", Place::kRaw,
                     "key 'samples_per_position': missing (required)");
    }
    if (study.samples_per_position != 0 && counted) {
      const bool sets = study.kind() == StudyKind::kPositionSets;
      throw KeyError("samples_per_position", Place::kKey,
                     "would be ignored: " +
                         (sets ? std::string("every set of positions")
                               : "the positions file '" + study.positions.name + "'") +
                         " gives each position's count (column samples); give one or the "
                         "other");
    }
    return;
  }
  if (counted) {
    throw KeyError("positions", Place::kValue,
                   "gives each position's count (column samples), but sample_size_sweep "
                   "sets every count from samples_per_position: use a file without that "
                   "column",
                   study.positions.name);
  }
  if (sweep->samples_per_position.empty()) {
    throw KeyError("samples_per_position", Place::kKey,
                   "missing (required): a list of integers >= 1");
  }
  if (study.samples_per_position != sweep->samples_per_position.front()) {
    throw KeyError("samples_per_position", Place::kKey,
                   "the design point is not the grid's first size");
  }
  CheckIncreasing(sweep->samples_per_position, "samples_per_position");
  const std::vector<int> at = TrialsAtSamplesPerPosition(*sweep);
  CheckIncreasing(at, "trials_at_samples_per_position");
  const std::vector<int>& grid = sweep->samples_per_position;
  for (std::size_t i = 0; i < at.size(); ++i) {
    if (std::find(grid.begin(), grid.end(), at[i]) == grid.end()) {
      throw KeyError(Item("trials_at_samples_per_position", i), Place::kValue,
                     "is not one of samples_per_position", std::to_string(at[i]));
    }
  }
}

// positions: given; for position_sets a list of sets, total_samples not with a set
// that counts its positions itself.
void CheckPositions(const StudyConfig& study) {
  const auto* sets = std::get_if<PositionSetsStudy>(&study.variant);
  if (sets != nullptr && (sets->sets.empty() || sets->sets.front() != study.positions)) {
    throw KeyError("positions", Place::kKey,
                   "position_sets needs a list of sets, e.g. [cube26, cube14, "
                   "fibonacci:14], the first of which is the design point");
  }
  if (study.positions.directions.empty()) {
    throw KeyError("positions", Place::kKey, "missing (required)");
  }
  if (sets == nullptr || !sets->total_samples) return;
  for (const sim::PositionSet& set : sets->sets) {
    if (set.samples.empty()) continue;
    throw KeyError("total_samples", Place::kKey,
                   "cannot be combined with a set that gives each position's count: '" +
                       set.name + "' has the column samples");
  }
}

// ---------------------------------------------------------------------------------
// The sweep

// The keys: any value key but those that define the sweep (and a method key when
// sweep.methods sets the methods); every point a valid study.
void CheckSweep(const StudyConfig& study) {
  const auto* sweep = std::get_if<ParameterSweepStudy>(&study.variant);
  if (sweep == nullptr) return;
  if (sweep->keys.empty()) {
    throw KeyError("sweep", Place::kRaw,
                   "key 'sweep': missing (required for study: parameter_sweep)");
  }
  if (sweep->values.empty()) {
    throw KeyError("sweep.values", Place::kKey, "missing (required): a list of values");
  }
  for (std::size_t i = 0; i < sweep->keys.size(); ++i) {
    const std::string& key = sweep->keys[i];
    const bool method_key = key.ends_with(".method");
    if (key == "study" || key.starts_with("sweep") ||
        (method_key && !sweep->methods.empty())) {
      throw KeyError(Item("sweep.keys", i), Place::kValue,
                     method_key ? "is set by sweep.methods"
                                : "cannot be swept (it defines the sweep)",
                     key);
    }
    if (!FindValueKey(key)) {
      throw KeyError(Item("sweep.keys", i), Place::kValue,
                     "is not a key of the study: " + NotAValueKey(key), key);
    }
    // A point sets the key in the study: its sensor or navigation section must be
    // there (the point would have only that key of it).
    const std::string section = key.substr(0, key.find('.'));
    const bool absent =
        section == "navigation"
            ? !study.navigation
            : (ParseSensorName(section) && !FindSensor(study, *ParseSensorName(section)));
    if (absent) {
      throw KeyError(Item("sweep.keys", i), Place::kValue,
                     "is a key of the " + section + ", which the study has no section of",
                     key);
    }
  }
  ParameterSweepPoints(study);  // throws at the value that makes a point invalid
}

// ---------------------------------------------------------------------------------
// The log of simulate-log

void CheckLog(const LogSettings& log) {
  if (!log.adc_offset_counts) {
    if (log.accelerometer_counts_per_mps2 != 0.0) {
      throw KeyError("log.accelerometer_counts_per_mps2", Place::kKey,
                     "needs log.adc_offset_counts (a log in counts)");
    }
    if (log.gyroscope_counts_per_dps != 0.0) {
      throw KeyError("log.gyroscope_counts_per_dps", Place::kKey,
                     "needs log.adc_offset_counts (a log in counts)");
    }
    return;
  }
  if (log.accelerometer_counts_per_mps2 == 0.0 || log.gyroscope_counts_per_dps == 0.0) {
    throw KeyError("log.adc_offset_counts", Place::kKey,
                   "needs log.accelerometer_counts_per_mps2 and "
                   "log.gyroscope_counts_per_dps");
  }
}

// ---------------------------------------------------------------------------------
// A sensor

// The largest |z| of the population's draws (sim/normal.h, PreciseNormals): a
// truth mean + z sd is always within the rules of the truth keys when
// |mean| + kMaxDrawnZ sd is.
constexpr double kMaxDrawnZ = 8.57;

struct SensorPaths {
  const SensorStudyConfig& sensor;
  std::string section;  // "accelerometer"
  std::string Key(std::string_view key) const { return section + "." + std::string(key); }
  std::string Noise(NoiseKey key) const {
    return section + ".noise." + std::string(NoiseKeyOf(sensor.kind, key));
  }
  std::string_view BiasKey() const {
    return sensor.kind == SensorKind::kAccelerometer ? "bias_mg" : "bias_dps";
  }
  double PerSi() const {  // the sensor's unit (mg | deg/s) per SI unit
    return sensor.kind == SensorKind::kAccelerometer ? MpsToMilliG(1.0) : RadToDeg(1.0);
  }
};

// A magnitude in SI within [min, max] times |K| (the reference), or the key fails
// with both ends in the key's own unit.
void CheckWithinReference(const SensorPaths& p, const std::string& path, double si,
                          double min, double max, std::string_view what = "") {
  const double k = std::abs(p.sensor.reference);
  if (si >= min * k && si <= max * k) return;
  throw KeyError(path, Place::kKey,
                 std::string(what) + schema::WithinReferenceMessage(p.sensor, min, max));
}

// The white noise: one of its forms, within the reference's range.
void CheckWhiteNoise(const SensorPaths& p, double sample_rate_hz) {
  const sim::NoiseModel& n = p.sensor.noise;
  std::string both = "'";  // (appends: GCC 12 warns falsely on "'" + std::string)
  both.append(NoiseKeyOf(p.sensor.kind, NoiseKey::kWhiteSigma))
      .append("' (per sample) or '");
  both.append(NoiseKeyOf(p.sensor.kind, NoiseKey::kWhiteDensity)).append("'");
  if (n.white_sigma > 0.0 && n.white_density_per_sqrt_hz > 0.0) {
    throw KeyError(p.Noise(NoiseKey::kWhiteDensity), Place::kKey,
                   "give either " + both + ", not both");
  }
  if (!(n.white_sigma > 0.0) && !(n.white_density_per_sqrt_hz > 0.0)) {
    throw KeyError(p.Noise(NoiseKey::kWhiteSigma), Place::kKey,
                   "missing (required): give " + both);
  }
  const bool density = n.white_density_per_sqrt_hz > 0.0;
  CheckWithinReference(p,
                       p.Noise(density ? NoiseKey::kWhiteDensity : NoiseKey::kWhiteSigma),
                       sim::WhiteSigmaPerSample(n, sample_rate_hz),
                       schema::kMinWhiteOfReference, schema::kMaxMagnitudeOfReference);
}

void CheckNoise(const SensorPaths& p, const StudyConfig& study) {
  CheckWhiteNoise(p, study.sample_rate_hz);
  const sim::NoiseModel& n = p.sensor.noise;
  if (n.bias_instability_sigma > 0.0 && !(n.bias_instability_tau_s > 0.0)) {
    throw KeyError(
        p.Noise(NoiseKey::kBiasInstabilityTau), Place::kKey,
        "missing: give '" +
            std::string(NoiseKeyOf(p.sensor.kind, NoiseKey::kBiasInstability)) +
            "' and '" +
            std::string(NoiseKeyOf(p.sensor.kind, NoiseKey::kBiasInstabilityTau)) +
            "' together (or neither)");
  }
  const std::pair<NoiseKey, double> magnitudes[] = {
      {NoiseKey::kBiasInstability, n.bias_instability_sigma},
      {NoiseKey::kRandomWalk, n.random_walk_per_sqrt_s},
      {NoiseKey::kTurnOn, n.turn_on_sigma},
      {NoiseKey::kQuantization, n.quantization_step}};
  for (const auto& [key, si] : magnitudes) {
    CheckWithinReference(p, p.Noise(key), si, 0.0, schema::kMaxMagnitudeOfReference);
  }
  if (n.quantization_step > 0.0 && study.noise_generation != sim::NoiseGeneration::kRaw) {
    throw KeyError(
        p.Noise(NoiseKey::kQuantization), Place::kValue,
        "needs noise_generation: raw (aggregate mode draws the position means, "
        "never the samples to quantize)",
        NumberText(n.quantization_step * p.PerSi()));
  }
}

// The three groups of the paper's nine as a sensor section names them.
struct ParameterGroup {
  std::string_view key;
  int first;
  double limit;  // of |mean| + 8.57 sd [SI]
};

void CheckPopulationAndSpec(const SensorPaths& p) {
  const SensorStudyConfig& s = p.sensor;
  const ParameterGroup groups[] = {
      {"scale_factor", estimators::kSfX, 0.5},
      {p.BiasKey(), estimators::kBiasX,
       schema::kMaxMagnitudeOfReference * std::abs(s.reference)},
      {"nonorthogonality_deg", estimators::kThetaYz, DegToRad(10.0)}};
  for (const ParameterGroup& g : groups) {
    const Eigen::Vector3d mean = s.truth.xi().segment<3>(g.first).cwiseAbs();
    const Eigen::Vector3d sd = s.population_sd.segment<3>(g.first);
    if (((mean + kMaxDrawnZ * sd).array() >= g.limit).any()) {
      throw KeyError(p.section + ".population_sd." + std::string(g.key), Place::kKey,
                     "the mean +- 8.57 sd (the widest draw) must stay within the truth "
                     "key's range: a sensor drawn there would break the model (1 + SF > "
                     "0, small angles)");
    }
    int limits = 0;
    for (int a = 0; a < 3; ++a)
      limits += s.spec[static_cast<std::size_t>(g.first + a)] ? 1 : 0;
    if (limits != 0 && limits != 3) {
      throw KeyError(p.section + ".spec." + std::string(g.key), Place::kKey,
                     "needs a limit for each of the three axes (or none)");
    }
  }
}

void CheckSensor(const SensorPaths& p, const StudyConfig& study) {
  const SensorStudyConfig& s = p.sensor;
  if (s.weighting == Weighting::kFull && s.method != estimators::Method::kNorm) {
    throw KeyError(
        p.Key("weighting"), Place::kValue,
        "needs method: " + std::string(MethodLabel(s.kind, estimators::Method::kNorm)) +
            " (the full weight is the Gauss-Helmert fit's; " +
            std::string(MethodLabel(s.kind, s.method)) + " has none)",
        "full");
  }
  CheckWithinReference(p, p.Key(p.BiasKey()), s.truth.bias().cwiseAbs().maxCoeff(), 0.0,
                       schema::kMaxMagnitudeOfReference, "each |value| ");
  CheckNoise(p, study);
  if (s.rig.latitude_rad &&
      !(std::abs(s.reference) / study.sample_rate_hz < std::numbers::pi)) {
    throw KeyError(p.Key("rig.site_latitude_deg"), Place::kKey,
                   "needs the table to turn less than half a turn per sample "
                   "(|turntable_rate_dps| < 180 * sample_rate_hz)");
  }
  CheckPopulationAndSpec(p);
  if (s.kind == SensorKind::kAccelerometer &&
      (s.from_log() || !s.frame_rotation_rad.isZero(0.0))) {
    throw KeyError(p.section, Place::kKey,
                   "the accelerometer's frame is the reference: no integration, no known "
                   "angles, no frame rotation");
  }
}

// The gyroscope by integration integrates a whole log's samples, of the poses the
// accelerometer calibrates by MPM: one design point (monte_carlo), raw noise, an MPM
// accelerometer, the paper's diagonal weight and the ideal rig (no rig in a log); its
// design and bound are made once from one truth, so no population.
void CheckIntegration(const StudyConfig& study) {
  const SensorStudyConfig* gyroscope = FindSensor(study, SensorKind::kGyroscope);
  if (gyroscope == nullptr || !gyroscope->integration) return;
  const SensorStudyConfig* accelerometer = FindSensor(study, SensorKind::kAccelerometer);
  const auto fail = [](const std::string& why) {
    throw KeyError("gyroscope.method", Place::kValue, why, "integration");
  };
  if (study.kind() != StudyKind::kMonteCarlo) {
    fail("is for study: monte_carlo only (one design: its log's motion)");
  }
  if (study.noise_generation != sim::NoiseGeneration::kRaw) {
    fail("needs noise_generation: raw (it integrates the samples)");
  }
  if (accelerometer == nullptr || accelerometer->method != estimators::Method::kNorm) {
    fail(
        "needs an accelerometer section with method: mpm (its calibrated gravity "
        "directions are the reference)");
  }
  if (gyroscope->weighting != Weighting::kDiagonal) fail("has no weighting: full");
  if (gyroscope->rig != sim::RigErrors{} || accelerometer->rig != sim::RigErrors{}) {
    fail("takes the ideal rig: a log has no rig section");
  }
  if (gyroscope->drawn()) {
    throw KeyError("gyroscope.population_sd", Place::kKey,
                   "is not for method: integration (one truth per design)");
  }
}

// The gyroscope by known angles fits a whole log's turns and rests (a six-face
// session): one design point (monte_carlo), raw noise, the log's turns, the paper's
// diagonal weight and the ideal rig (no rig in a log); its design and bound are made
// once from one truth, so no population. The accelerometer is the study's own, by
// its own method on the positions.
void CheckKnownAngle(const StudyConfig& study) {
  const SensorStudyConfig* gyroscope = FindSensor(study, SensorKind::kGyroscope);
  if (gyroscope == nullptr || !gyroscope->known_angle) return;
  const auto fail = [](const std::string& why) {
    throw KeyError("gyroscope.method", Place::kValue, why, "known_angle");
  };
  if (study.kind() != StudyKind::kMonteCarlo) {
    fail("is for study: monte_carlo only (one design: its log's turns)");
  }
  if (study.noise_generation != sim::NoiseGeneration::kRaw) {
    fail("needs noise_generation: raw (it integrates the samples of each turn)");
  }
  if (!study.log.known_angle_turn_rad) {
    throw KeyError("log.known_angle_turn_deg", Place::kKey,
                   "is needed by gyroscope.method: known_angle (the angle of the turns "
                   "about the fixture's axes, e.g. 360)");
  }
  if (gyroscope->weighting != Weighting::kDiagonal) fail("has no weighting: full");
  if (gyroscope->rig != sim::RigErrors{}) {
    fail("takes the ideal rig: a log has no rig section");
  }
  if (gyroscope->drawn()) {
    throw KeyError("gyroscope.population_sd", Place::kKey,
                   "is not for method: known_angle (one truth per design)");
  }
}

// A recorded motion, the motions left out and where the bias is observed are the
// gyroscope's by integration; nothing else reads them. A left-out motion is one of
// the log's: motion k from pose k to pose k + 1, the poses the motion file's rests
// or the positions.
void CheckIntegrationLog(const StudyConfig& study) {
  const SensorStudyConfig* gyroscope = FindSensor(study, SensorKind::kGyroscope);
  const bool integration = gyroscope != nullptr && gyroscope->integration;
  const auto needs_integration = [&](const std::string& key) {
    if (integration) return;
    throw KeyError(key, Place::kKey,
                   "is for the gyroscope's method: integration, which this study does "
                   "not have");
  };
  if (study.log.motion) needs_integration("log.motion");
  if (gyroscope != nullptr &&
      gyroscope->integration_bias != estimators::GyroBiasSource::kInitialRestObserved) {
    needs_integration("gyroscope.bias_from");
  }
  const std::vector<int>& left_out = study.log.motions_left_out;
  if (left_out.empty()) return;
  needs_integration("log.motions_left_out");
  const std::size_t poses = study.log.motion ? study.log.motion->motion->rests.size()
                                             : study.positions.directions.size();
  const int motions = static_cast<int>(poses) - 1;
  for (std::size_t i = 0; i < left_out.size(); ++i) {
    const std::string key = "log.motions_left_out[" + std::to_string(i) + "]";
    if (left_out[i] >= motions) {
      throw KeyError(key, Place::kValue,
                     "must be a motion of the log: 0 .. " + std::to_string(motions - 1) +
                         " (" + std::to_string(poses) + " poses)",
                     std::to_string(left_out[i]));
    }
    if (i > 0 && left_out[i] <= left_out[i - 1]) {
      throw KeyError(key, Place::kValue, "must be after the one before it (ascending)",
                     std::to_string(left_out[i]));
    }
  }
}

// ---------------------------------------------------------------------------------
// The navigation error

// It needs both sensors' residuals in the same frame: an accelerometer and a
// gyroscope, neither by integration nor by known angles (their frame rotation is a
// twelfth parameter the budget does not take).
void CheckNavigation(const StudyConfig& study) {
  if (!study.navigation) return;
  const std::vector<double>& durations = study.navigation->durations_s;
  if (durations.empty() || durations.size() > kMaxNavigationDurations) {
    throw KeyError("navigation.durations_s", Place::kKey,
                   "expected a list of 1 to " + std::to_string(kMaxNavigationDurations) +
                       " durations [s]");
  }
  for (std::size_t i = 1; i < durations.size(); ++i) {
    if (durations[i] <= durations[i - 1]) {
      throw KeyError(Item("navigation.durations_s", i), Place::kValue,
                     "must exceed the one before", NumberText(durations[i]));
    }
  }
  if (study.kind() != StudyKind::kMonteCarlo) {
    throw KeyError("navigation", Place::kKey,
                   "is for study: monte_carlo only (one design point)");
  }
  if (study.sensors.size() != 2) {
    throw KeyError("navigation", Place::kKey,
                   "needs both an accelerometer and a gyroscope section");
  }
  if (study.sensors[1].from_log()) {
    throw KeyError("navigation", Place::kKey,
                   "is not for the gyroscope's method: " +
                       std::string(MethodLabelOf(study.sensors[1])));
  }
}

}  // namespace

void Validate(const StudyConfig& study) {
  CheckEveryKey(study);
  CheckPositions(study);
  CheckSampleSizes(study);
  CheckLog(study.log);
  if (study.sensors.empty()) {
    throw KeyError(
        "", Place::kRaw,
        "no sensor: give an 'accelerometer' or a 'gyroscope' section (or both)");
  }
  for (const SensorStudyConfig& s : study.sensors) {
    CheckSensor({s, std::string(SensorName(s.kind))}, study);
  }
  CheckIntegration(study);
  CheckKnownAngle(study);
  CheckIntegrationLog(study);
  CheckNavigation(study);
  CheckSweep(study);
}

}  // namespace mpcal::experiments
