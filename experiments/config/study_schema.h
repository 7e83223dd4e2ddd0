// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The schema of a study file: every key, once. A section lists its keys; a value key
// knows its type, its unit (the conversion between the key's unit and SI), its own
// rule and the field of StudyConfig it sets and gets. The same rows read a study
// file and --set (study_yaml.cc), apply a patch (study_patch.h), check a study
// (Validate, study_rules.cc: the rules between keys), write a study file
// (WriteStudyYaml) and are checked against experiments/configs/README.md by a test.
//
// Adding a key: one row here (or in sensor_schema.cc), its field in StudyConfig, one
// row in the README; a rule between keys, if any, in study_rules.cc.

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/config/config_yaml.h"
#include "experiments/config/study_patch.h"
#include "sim/sensor_truth.h"

namespace mpcal::experiments {

// What a value key holds, as the study file writes it.
enum class ValueType {
  kBool,
  kInteger,      // in [min, max]
  kNumber,       // finite, satisfying rule
  kText,         // a scalar
  kVector3,      // [x, y, z], each satisfying rule
  kIntegerList,  // [a, b, ...], each in [min, max]
  kNumberList,   // each satisfying rule
  kTextList,     // each a scalar
  kPositions,    // a set's name, PATH.csv or a list of [x, y, z]; a list of names
                 // for study: position_sets
  kSampleSizes,  // an integer; a list of them for study: sample_size_sweep
};

// The key's unit against SI: si = to_si(value), and back. Identity when null.
struct Unit {
  double (*to_si)(double) = nullptr;
  double (*from_si)(double) = nullptr;
};

// The value of a key, as StudyConfig holds it, in the key's unit; nullopt when the
// study has none (an absent section or sensor; an optional key whose value means
// "off": a noise process of 0, the ideal rig, no spec).
using KeyValue = std::optional<SettingValue>;

struct ValueSpec {
  ValueType type = ValueType::kNumber;
  Unit unit = {};
  config_yaml::NumberRule rule = config_yaml::kAnyFinite;       // each number, key's unit
  config_yaml::TextRule text_rule = config_yaml::kAnyText;      // each text
  std::int64_t min = std::numeric_limits<std::int64_t>::min();  // each integer
  std::int64_t max = std::numeric_limits<std::int64_t>::max();
  std::string_view list_of = "";  // what a list holds, for messages
  // Sets the field from a value of the key's type and rule (Apply checks both
  // first), converting it to SI; throws KeyError for a value the key's own rule
  // cannot state (an unknown method, a position set that cannot be made).
  void (*set)(StudyConfig&, const SettingValue&) = nullptr;
  KeyValue (*get)(const StudyConfig&) = nullptr;
};

// One key of a section: a section (children) or a value (value.set).
struct KeySchema {
  std::string_view name;
  bool required = true;  // in a study file, where its section is given
  std::span<const KeySchema> children = {};
  ValueSpec value = {};
  bool is_section() const { return !children.empty(); }
};

// The noise keys by role; each sensor names them in its own unit.
enum class NoiseKey {
  kWhiteSigma,
  kWhiteDensity,
  kBiasInstability,
  kBiasInstabilityTau,
  kRandomWalk,
  kQuantization,
  kTurnOn,
};
struct NoiseKeyName {
  NoiseKey key;
  std::string_view accelerometer;
  std::string_view gyroscope;
};
inline constexpr NoiseKeyName kNoiseKeyNames[] = {
    {NoiseKey::kWhiteSigma, "white_sigma_mg", "white_sigma_dps"},
    {NoiseKey::kWhiteDensity, "white_density_mg_per_sqrt_hz",
     "white_density_dps_per_sqrt_hz"},
    {NoiseKey::kBiasInstability, "bias_instability_mg", "bias_instability_dps"},
    {NoiseKey::kBiasInstabilityTau, "bias_instability_tau_s", "bias_instability_tau_s"},
    {NoiseKey::kRandomWalk, "random_walk_mg_per_sqrt_s", "random_walk_dps_per_sqrt_s"},
    {NoiseKey::kQuantization, "quantization_mg", "quantization_dps"},
    {NoiseKey::kTurnOn, "turn_on_bias_mg", "turn_on_bias_dps"},
};
// The key of `key` in the noise section of `sensor`.
constexpr std::string_view NoiseKeyOf(sim::SensorKind sensor, NoiseKey key) {
  for (const NoiseKeyName& n : kNoiseKeyNames) {
    if (n.key == key) {
      return sensor == sim::SensorKind::kAccelerometer ? n.accelerometer : n.gyroscope;
    }
  }
  return {};
}

// The keys of the top level of a study file (and, through children, of every section).
std::span<const KeySchema> StudyKeys();
// The sections of each sensor (sensor_schema.cc).
std::span<const KeySchema> SensorKeys(sim::SensorKind sensor);

// Every value key of the schema as a dotted path ("accelerometer.noise.white_sigma_mg"),
// in the schema's order.
std::vector<std::string> SchemaKeyPaths();

// The row of a dotted value key and its index in SchemaKeyPaths() (the order Apply
// applies in); nullopt for a section or an unknown key.
struct ValueKey {
  const KeySchema* row = nullptr;
  std::size_t order = 0;
};
std::optional<ValueKey> FindValueKey(std::string_view path);

// Why `path` is no value key, in words: "unknown key 'x.y'; did you mean 'x.z'?",
// "key 'x' is a value, not a section", "empty key in the path", "key 'x' is a
// section, not a value".
std::string NotAValueKey(std::string_view path);

// The value of `value` in SI, and back to the key's unit exactly: the double whose
// SI value is `si`, where one is (every value read from a file), so that a study
// written and read again is the same bits.
double ToSi(const Unit& unit, double value);
double FromSi(const Unit& unit, double si);

}  // namespace mpcal::experiments
