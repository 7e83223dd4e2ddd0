// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/config/study_schema.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "estimators/base/activity.h"
#include "estimators/base/number_text.h"
#include "experiments/config/internal/schema_access.h"

namespace mpcal::experiments {
namespace {

using config_yaml::Choice;
using config_yaml::NumberRule;
using config_yaml::TextRule;
using schema::KindPart;
using schema::Number;
using schema::UnlessDefault;

constexpr Choice<StudyKind> kStudyKinds[] = {
    {"monte_carlo", StudyKind::kMonteCarlo},
    {"sample_size_sweep", StudyKind::kSampleSizeSweep},
    {"position_sets", StudyKind::kPositionSets},
    {"parameter_sweep", StudyKind::kParameterSweep},
};

constexpr Choice<sim::NoiseGeneration> kNoiseGenerations[] = {
    {"aggregate", sim::NoiseGeneration::kAggregate},
    {"raw", sim::NoiseGeneration::kRaw},
};

constexpr NumberRule kFraction{[](double x) { return x >= 0.0 && x <= 1.0; },
                               "must be in [0, 1]"};

// The output folder's name: no separators, not "." or "..".
constexpr TextRule kFolderName{
    [](std::string_view name) {
      return !name.empty() &&
             name.find_first_not_of(
                 "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmn"
                 "opqrstuvwxyz0123456789_.-") == std::string::npos &&
             name.find_first_not_of('.') != std::string::npos;
    },
    "must match [A-Za-z0-9_.-]+ and not be '.' or '..' (it names the output folder)"};
// A sweep value becomes a CSV cell.
constexpr TextRule kCsvCell{[](std::string_view text) {
                              return text.find_first_of(",\"\n") == std::string::npos;
                            },
                            "cannot hold a comma, quote or line end (it is a CSV cell)"};

// The random key is {seed, trial}, 32 bits each (sim/normal.h, MakeRandomKey): the
// seed and every trial index 0 .. trials-1 must fit.
constexpr std::int64_t kMaxSeed = (std::int64_t{1} << 32) - 1;
constexpr std::int64_t kMaxTrials = std::int64_t{1} << 32;
constexpr std::int64_t kMaxInt = std::numeric_limits<int>::max();

// The variant of `kind`, default-constructed (a sample_size_sweep has the default
// grid).
StudyVariant EmptyVariant(StudyKind kind) {
  switch (kind) {
    case StudyKind::kSampleSizeSweep:
      return SampleSizeSweepStudy{};
    case StudyKind::kPositionSets:
      return PositionSetsStudy{};
    case StudyKind::kParameterSweep:
      return ParameterSweepStudy{};
    case StudyKind::kMonteCarlo:
      break;
  }
  return MonteCarloStudy{};
}

// ---------------------------------------------------------------------------------
// positions

// A named set (sim::MakePositionSet: a name, fibonacci:N, cap:N:DEG, random:N,
// PATH.csv).
sim::PositionSet MakeNamedSet(const std::string& spec, const std::string& path) {
  const Activity activity("making the position set '" + spec + "' (key " + path + ")");
  try {
    return sim::MakePositionSet(spec);
  } catch (const std::invalid_argument& e) {
    throw KeyError(path, KeyError::Place::kValue,
                   std::string("is not a position set: ") + e.what(), spec);
  }
}

// A list of [x, y, z]; the message placed at the first item that is rejected on its
// own, when there is one.
sim::PositionSet MakeListedSet(const std::vector<Eigen::Vector3d>& directions) {
  try {
    return sim::MakePositionSet(directions);
  } catch (const std::invalid_argument& e) {
    for (std::size_t i = 0; i < directions.size(); ++i) {
      try {
        sim::MakePositionSet(std::vector<Eigen::Vector3d>{directions[i]});
      } catch (const std::invalid_argument&) {
        throw KeyError("positions[" + std::to_string(i) + "]", KeyError::Place::kValue,
                       std::string("is rejected: ") + e.what(), ValueText(directions[i]));
      }
    }
    throw KeyError("positions", KeyError::Place::kKey, e.what());
  }
}

// positions: one set, or for position_sets a list of names (the design point is
// the first).
void SetPositions(StudyConfig& study, const SettingValue& value) {
  if (auto* part = std::get_if<PositionSetsStudy>(&study.variant)) {
    part->sets.clear();
    const std::vector<std::string>& names = schema::Texts(value);
    for (std::size_t i = 0; i < names.size(); ++i) {
      part->sets.push_back(
          MakeNamedSet(names[i], "positions[" + std::to_string(i) + "]"));
    }
    study.positions = part->sets.front();
  } else if (const auto* spec = std::get_if<std::string>(&value)) {
    study.positions = MakeNamedSet(*spec, "positions");
  } else {
    study.positions = MakeListedSet(std::get<std::vector<Eigen::Vector3d>>(value));
  }
}

KeyValue GetPositions(const StudyConfig& study) {
  if (const auto* part = std::get_if<PositionSetsStudy>(&study.variant)) {
    std::vector<std::string> names;
    for (const sim::PositionSet& set : part->sets) names.push_back(set.name);
    return names;
  }
  if (study.positions.name == "list") return study.positions.directions;
  return study.positions.name;
}

// ---------------------------------------------------------------------------------
// samples

void SetSampleSizes(StudyConfig& study, const SettingValue& value) {
  if (auto* sweep = std::get_if<SampleSizeSweepStudy>(&study.variant)) {
    sweep->samples_per_position = schema::Sizes(value);
    study.samples_per_position = sweep->samples_per_position.front();
  } else {
    study.samples_per_position = static_cast<int>(schema::Integer(value));
  }
}

KeyValue GetSampleSizes(const StudyConfig& study) {
  if (const auto* sweep = std::get_if<SampleSizeSweepStudy>(&study.variant)) {
    return std::vector<std::int64_t>(sweep->samples_per_position.begin(),
                                     sweep->samples_per_position.end());
  }
  if (study.samples_per_position == 0) return std::nullopt;  // counted sets
  return std::int64_t{study.samples_per_position};
}

KeyValue GetTrialsAt(const StudyConfig& study) {
  const auto* sweep = std::get_if<SampleSizeSweepStudy>(&study.variant);
  if (sweep == nullptr || !sweep->trials_at_samples_per_position) return std::nullopt;
  return std::vector<std::int64_t>(sweep->trials_at_samples_per_position->begin(),
                                   sweep->trials_at_samples_per_position->end());
}

// ---------------------------------------------------------------------------------
// sweep

ParameterSweepStudy& Sweep(StudyConfig& study) {
  return KindPart<ParameterSweepStudy>(study, "sweep", "parameter_sweep");
}
const ParameterSweepStudy* FindSweep(const StudyConfig& study) {
  return std::get_if<ParameterSweepStudy>(&study.variant);
}

// sweep.methods: each sensor's method of that name, the norm method as "mpm" or
// "mmpm" (the same solver; each sensor gets its own name of it).
void SetSweepMethods(StudyConfig& study, const SettingValue& value) {
  std::vector<estimators::Method> methods;
  const std::vector<std::string>& names = schema::Texts(value);
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto method = estimators::ParseMethodName(names[i], estimators::Reference::kGravity);
    if (!method) {
      method =
          estimators::ParseMethodName(names[i], estimators::Reference::kTurntableRate);
    }
    if (!method) {
      const std::string_view choices[] = {"spm", "mspm", "mpm"};
      throw KeyError("sweep.methods[" + std::to_string(i) + "]", KeyError::Place::kValue,
                     config_yaml::ChoiceMessage(names[i], choices), names[i]);
    }
    methods.push_back(*method);
  }
  Sweep(study).methods = methods;
}

KeyValue GetSweepMethods(const StudyConfig& study) {
  const ParameterSweepStudy* sweep = FindSweep(study);
  if (sweep == nullptr || sweep->methods.empty()) return std::nullopt;
  std::vector<std::string> names;
  for (const estimators::Method m : sweep->methods) {
    names.emplace_back(estimators::MethodName(m, estimators::Reference::kGravity));
  }
  return names;
}

constexpr KeySchema kSweepKeys[] = {
    {.name = "keys",
     .value = {.type = ValueType::kTextList,
               .list_of = "study keys, e.g. [gyroscope.rig.pose_error_deg]",
               .set = [](StudyConfig& s,
                         const SettingValue& v) { Sweep(s).keys = schema::Texts(v); },
               .get = [](const StudyConfig& s) -> KeyValue {
                 if (const ParameterSweepStudy* sweep = FindSweep(s)) return sweep->keys;
                 return std::nullopt;
               }}},
    {.name = "values",
     .value = {.type = ValueType::kTextList,
               .text_rule = kCsvCell,
               .list_of = "values, e.g. [0, 0.01, 0.1]",
               .set = [](StudyConfig& s,
                         const SettingValue& v) { Sweep(s).values = schema::Texts(v); },
               .get = [](const StudyConfig& s) -> KeyValue {
                 if (const ParameterSweepStudy* sweep = FindSweep(s))
                   return sweep->values;
                 return std::nullopt;
               }}},
    {.name = "methods",
     .required = false,
     .value = {.type = ValueType::kTextList,
               .list_of = "methods: spm, mspm, mpm",
               .set = SetSweepMethods,
               .get = GetSweepMethods}},
};

// ---------------------------------------------------------------------------------
// log: `mpcal simulate-log` (config/log_settings.h)

constexpr NumberRule kJitter{[](double x) { return x >= 0.0 && x <= 0.45; },
                             "must be in [0, 0.45] (a fraction of the sample period)"};

constexpr NumberRule kLate{[](double x) { return std::abs(x) <= 1.0; },
                           "must be in [-1, 1] s"};
constexpr NumberRule kLogLatitude{[](double x) { return std::abs(x) <= 90.0; },
                                  "must be in [-90, 90] deg"};
constexpr NumberRule kTurnAngle{
    [](double x) { return x != 0.0 && std::abs(x) <= 3600.0; },
    "must be non-zero and within [-3600, 3600] deg"};

// log.motion: a recorded motion's CSV (sim/recorded_motion.h), read once.
void SetMotionFile(StudyConfig& study, const SettingValue& value) {
  const std::string& path = schema::Text(value);
  const Activity activity("reading the motion file '" + path + "' (key log.motion)");
  try {
    study.log.motion = MotionFile{
        std::make_shared<const sim::RecordedMotion>(sim::ReadRecordedMotionCsv(path))};
  } catch (const std::invalid_argument& e) {
    throw KeyError("log.motion", KeyError::Place::kValue,
                   std::string("is not a motion file: ") + e.what(), path);
  }
}

constexpr KeySchema kLogKeys[] = {
    {.name = "initial_static_s",
     .required = false,
     .value = {
         .rule = schema::kNonNegative,
         .set = [](StudyConfig& s,
                   const SettingValue& v) { s.log.initial_static_s = Number(v); },
         .get = [](const StudyConfig& s) { return KeyValue(s.log.initial_static_s); }}},
    {.name = "motion_s",
     .required = false,
     .value = {
         .rule = schema::kPositive,
         .set = [](StudyConfig& s, const SettingValue& v) { s.log.motion_s = Number(v); },
         .get = [](const StudyConfig& s) { return KeyValue(s.log.motion_s); }}},
    {.name = "handheld_deg",
     .required = false,
     .value = {
         .unit = schema::kDegrees,
         .rule = schema::kNonNegative,
         .set = [](StudyConfig& s,
                   const SettingValue& v) { s.log.handheld_rad = DegToRad(Number(v)); },
         .get =
             [](const StudyConfig& s) {
               return KeyValue(FromSi(schema::kDegrees, s.log.handheld_rad));
             }}},
    {.name = "twist_deg",
     .required = false,
     .value = {
         .unit = schema::kDegrees,
         .rule = schema::kNonNegative,
         .set = [](StudyConfig& s,
                   const SettingValue& v) { s.log.twist_rad = DegToRad(Number(v)); },
         .get =
             [](const StudyConfig& s) {
               return KeyValue(FromSi(schema::kDegrees, s.log.twist_rad));
             }}},
    {.name = "timestamp_jitter",
     .required = false,
     .value = {
         .rule = kJitter,
         .set = [](StudyConfig& s,
                   const SettingValue& v) { s.log.timestamp_jitter = Number(v); },
         .get = [](const StudyConfig& s) { return KeyValue(s.log.timestamp_jitter); }}},
    {.name = "gyroscope_late_s",
     .required = false,
     .value = {.rule = kLate,
               .set = [](StudyConfig& s,
                         const SettingValue& v) { s.log.gyroscope_late_s = Number(v); },
               .get =
                   [](const StudyConfig& s) {
                     return UnlessDefault(s.log.gyroscope_late_s, 0.0);
                   }}},
    {.name = "site_latitude_deg",
     .required = false,
     .value = {
         .unit = schema::kDegrees,
         .rule = kLogLatitude,
         .set = [](StudyConfig& s,
                   const SettingValue& v) { s.log.latitude_rad = DegToRad(Number(v)); },
         .get = [](const StudyConfig& s) -> KeyValue {
           if (!s.log.latitude_rad) return std::nullopt;
           return FromSi(schema::kDegrees, *s.log.latitude_rad);
         }}},
    {.name = "gyroscope_full_scale_dps",
     .required = false,
     .value = {.unit = schema::kDegrees,
               .rule = schema::kPositive,
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     s.log.gyroscope_full_scale_radps = DegToRad(Number(v));
                   },
               .get = [](const StudyConfig& s) -> KeyValue {
                 if (!s.log.gyroscope_full_scale_radps) return std::nullopt;
                 return FromSi(schema::kDegrees, *s.log.gyroscope_full_scale_radps);
               }}},
    {.name = "known_angle_turn_deg",
     .required = false,
     .value = {.unit = schema::kDegrees,
               .rule = kTurnAngle,
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     s.log.known_angle_turn_rad = DegToRad(Number(v));
                   },
               .get = [](const StudyConfig& s) -> KeyValue {
                 if (!s.log.known_angle_turn_rad) return std::nullopt;
                 return FromSi(schema::kDegrees, *s.log.known_angle_turn_rad);
               }}},
    {.name = "known_angle_turn_s",
     .required = false,
     .value = {.rule = schema::kPositive,
               .set = [](StudyConfig& s,
                         const SettingValue& v) { s.log.known_angle_turn_s = Number(v); },
               // Written with the turns or away from its default only: a study without
               // turns keeps the log section it had.
               .get = [](const StudyConfig& s) -> KeyValue {
                 if (!s.log.known_angle_turn_rad)
                   return UnlessDefault(s.log.known_angle_turn_s,
                                        LogSettings{}.known_angle_turn_s);
                 return s.log.known_angle_turn_s;
               }}},
    {.name = "known_angle_both_senses",
     .required = false,
     .value = {.type = ValueType::kBool,
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     s.log.known_angle_both_senses = schema::Bool(v);
                   },
               .get = [](const StudyConfig& s) -> KeyValue {
                 if (!s.log.known_angle_turn_rad) {
                   return UnlessDefault(s.log.known_angle_both_senses, false);
                 }
                 return s.log.known_angle_both_senses;
               }}},
    {.name = "adc_offset_counts",
     .required = false,
     .value = {.set = [](StudyConfig& s,
                         const SettingValue& v) { s.log.adc_offset_counts = Number(v); },
               .get = [](const StudyConfig& s) -> KeyValue {
                 if (!s.log.adc_offset_counts) return std::nullopt;
                 return *s.log.adc_offset_counts;
               }}},
    {.name = "accelerometer_counts_per_mps2",
     .required = false,
     .value = {.rule = schema::kPositive,
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     s.log.accelerometer_counts_per_mps2 = Number(v);
                   },
               .get =
                   [](const StudyConfig& s) {
                     return UnlessDefault(s.log.accelerometer_counts_per_mps2, 0.0);
                   }}},
    {.name = "gyroscope_counts_per_dps",
     .required = false,
     .value = {
         .rule = schema::kPositive,
         .set = [](StudyConfig& s,
                   const SettingValue& v) { s.log.gyroscope_counts_per_dps = Number(v); },
         .get =
             [](const StudyConfig& s) {
               return UnlessDefault(s.log.gyroscope_counts_per_dps, 0.0);
             }}},
    {.name = "motion",
     .required = false,
     .value = {.type = ValueType::kText,
               .set = SetMotionFile,
               .get = [](const StudyConfig& s) -> KeyValue {
                 if (!s.log.motion) return std::nullopt;
                 return s.log.motion->motion->name;
               }}},
    {.name = "motions_left_out",
     .required = false,
     .value = {
         .type = ValueType::kIntegerList,
         .min = 0,
         .max = kMaxInt,
         .set = [](StudyConfig& s,
                   const SettingValue& v) { s.log.motions_left_out = schema::Sizes(v); },
         .get = [](const StudyConfig& s) -> KeyValue {
           if (s.log.motions_left_out.empty()) return std::nullopt;
           return std::vector<std::int64_t>(s.log.motions_left_out.begin(),
                                            s.log.motions_left_out.end());
         }}},
};

// ---------------------------------------------------------------------------------
// navigation (config/navigation_settings.h)

NavigationSettings& Navigation(StudyConfig& study) {
  if (!study.navigation) study.navigation.emplace();
  return *study.navigation;
}

constexpr NumberRule kDuration{[](double x) { return x > 0.0 && x <= 3600.0; },
                               "must be in (0, 3600] s"};
constexpr NumberRule kSpeed{[](double x) { return x >= 0.0 && x <= 1000.0; },
                            "must be in [0, 1000] m/s"};
constexpr NumberRule kTurn{[](double x) { return std::abs(x) <= 360.0; },
                           "must be in [-360, 360] deg"};
constexpr NumberRule kTurnRate{[](double x) { return x > 0.0 && x <= 1000.0; },
                               "must be in (0, 1000] deg/s"};
constexpr NumberRule kTilt{[](double x) { return std::abs(x) < 90.0; },
                           "must be within (-90, 90) deg"};

// An angle of the navigation section in degrees: the setting, and none at its
// default.
template <double NavigationSettings::*kField>
constexpr ValueSpec NavigationAngle(NumberRule rule) {
  return {
      .unit = schema::kDegrees,
      .rule = rule,
      .set = [](StudyConfig& s,
                const SettingValue& v) { Navigation(s).*kField = DegToRad(Number(v)); },
      .get = [](const StudyConfig& s) -> KeyValue {
        if (!s.navigation) return std::nullopt;
        return FromSi(schema::kDegrees, *s.navigation.*kField);
      }};
}

constexpr KeySchema kNavigationKeys[] = {
    {.name = "durations_s",
     .value = {.type = ValueType::kNumberList,
               .rule = kDuration,
               .list_of = "durations [s]",
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     Navigation(s).durations_s = schema::Numbers(v);
                   },
               .get = [](const StudyConfig& s) -> KeyValue {
                 if (!s.navigation) return std::nullopt;
                 return s.navigation->durations_s;
               }}},
    {.name = "speed_mps",
     .required = false,
     .value = {.rule = kSpeed,
               .set = [](StudyConfig& s,
                         const SettingValue& v) { Navigation(s).speed_mps = Number(v); },
               .get = [](const StudyConfig& s) -> KeyValue {
                 if (!s.navigation) return std::nullopt;
                 return KeyValue(s.navigation->speed_mps);
               }}},
    {.name = "turn_deg",
     .required = false,
     .value = NavigationAngle<&NavigationSettings::turn_rad>(kTurn)},
    {.name = "turn_rate_dps",
     .required = false,
     .value = NavigationAngle<&NavigationSettings::turn_rate_radps>(kTurnRate)},
    {.name = "mount_roll_deg",
     .required = false,
     .value = NavigationAngle<&NavigationSettings::mount_roll_rad>(kTilt)},
    {.name = "mount_pitch_deg",
     .required = false,
     .value = NavigationAngle<&NavigationSettings::mount_pitch_rad>(kTilt)},
};

// ---------------------------------------------------------------------------------
// the top level

constexpr KeySchema kStudyKeys[] = {
    {.name = "study",
     .value = {.type = ValueType::kText,
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     const auto kind = schema::ChoiceOf<StudyKind>(
                         "study", schema::Text(v), kStudyKinds);
                     if (s.kind() == kind) return;
                     s.variant = EmptyVariant(kind);
                     // A sweep's design point is its grid's first size.
                     if (const auto* sweep =
                             std::get_if<SampleSizeSweepStudy>(&s.variant)) {
                       s.samples_per_position = sweep->samples_per_position.front();
                     }
                   },
               .get = [](const StudyConfig& s) -> KeyValue {
                 return std::string(StudyKindName(s.kind()));
               }}},
    {.name = "name",
     .value = {
         .type = ValueType::kText,
         .text_rule = kFolderName,
         .set = [](StudyConfig& s, const SettingValue& v) { s.name = schema::Text(v); },
         .get = [](const StudyConfig& s) -> KeyValue { return s.name; }}},
    {.name = "trials",
     .value = {.type = ValueType::kInteger,
               .min = 1,
               .max = kMaxTrials,
               .set = [](StudyConfig& s,
                         const SettingValue& v) { s.trials = schema::Integer(v); },
               .get = [](const StudyConfig& s) -> KeyValue { return s.trials; }}},
    {.name = "seed",
     .value = {.type = ValueType::kInteger,
               .min = 0,
               .max = kMaxSeed,
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     s.seed = static_cast<std::uint64_t>(schema::Integer(v));
                   },
               .get = [](const StudyConfig& s) -> KeyValue {
                 return static_cast<std::int64_t>(s.seed);
               }}},
    {.name = "noise_generation",
     .value = {.type = ValueType::kText,
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     s.noise_generation = schema::ChoiceOf<sim::NoiseGeneration>(
                         "noise_generation", schema::Text(v), kNoiseGenerations);
                   },
               .get = [](const StudyConfig& s) -> KeyValue {
                 return std::string(schema::NameOf(
                     s.noise_generation,
                     std::span<const Choice<sim::NoiseGeneration>>(kNoiseGenerations)));
               }}},
    {.name = "positions",
     .value = {.type = ValueType::kPositions, .set = SetPositions, .get = GetPositions}},
    {.name = "samples_per_position",
     .required = false,
     .value = {.type = ValueType::kSampleSizes,
               .min = 1,
               .max = kMaxInt,
               .set = SetSampleSizes,
               .get = GetSampleSizes}},
    {.name = "trials_at_samples_per_position",
     .required = false,
     .value = {.type = ValueType::kIntegerList,
               .min = 1,
               .max = kMaxInt,
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     KindPart<SampleSizeSweepStudy>(s, "trials_at_samples_per_position",
                                                    "sample_size_sweep")
                         .trials_at_samples_per_position = schema::Sizes(v);
                   },
               .get = GetTrialsAt}},
    {.name = "total_samples",
     .required = false,
     .value = {.type = ValueType::kInteger,
               .min = 1,
               .max = kMaxInt,
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     auto& sets =
                         KindPart<PositionSetsStudy>(s, "total_samples", "position_sets");
                     sets.total_samples = schema::Integer(v);
                     // After positions and samples_per_position (the rows' order):
                     // without the latter the design point is the first set at
                     // its share of the total, as the study's points are.
                     if (s.samples_per_position == 0 && !sets.sets.empty()) {
                       s.samples_per_position =
                           SharedSamples(*sets.total_samples, sets.sets.front());
                     }
                   },
               .get = [](const StudyConfig& s) -> KeyValue {
                 const auto* sets = std::get_if<PositionSetsStudy>(&s.variant);
                 if (sets == nullptr || !sets->total_samples) return std::nullopt;
                 return *sets->total_samples;
               }}},
    {.name = "sample_rate_hz",
     .value = {.rule = schema::kPositive,
               .set = [](StudyConfig& s,
                         const SettingValue& v) { s.sample_rate_hz = Number(v); },
               .get = [](const StudyConfig& s) -> KeyValue { return s.sample_rate_hz; }}},
    {.name = "transition_s",
     .required = false,
     .value = {
         .rule = schema::kNonNegative,
         .set = [](StudyConfig& s, const SettingValue& v) { s.transition_s = Number(v); },
         .get = [](const StudyConfig& s) { return KeyValue(s.transition_s); }}},
    {.name = "write_trials",
     .required = false,
     .value = {.type = ValueType::kBool,
               .set = [](StudyConfig& s,
                         const SettingValue& v) { s.write_trials = schema::Bool(v); },
               .get = [](const StudyConfig& s) { return KeyValue(s.write_trials); }}},
    {.name = "allow_unidentifiable",
     .required = false,
     .value = {
         .type = ValueType::kBool,
         .set = [](StudyConfig& s,
                   const SettingValue& v) { s.allow_unidentifiable = schema::Bool(v); },
         .get = [](const StudyConfig& s) { return KeyValue(s.allow_unidentifiable); }}},
    {.name = "max_failure_fraction",
     .required = false,
     .value = {
         .rule = kFraction,
         .set = [](StudyConfig& s,
                   const SettingValue& v) { s.max_failure_fraction = Number(v); },
         .get = [](const StudyConfig& s) { return KeyValue(s.max_failure_fraction); }}},
    {.name = "sweep", .required = false, .children = kSweepKeys},
    {.name = "log", .required = false, .children = kLogKeys},
    {.name = "navigation", .required = false, .children = kNavigationKeys},
    {.name = "accelerometer",
     .required = false,
     .children = {}},  // SensorKeys, filled in StudyKeys()
    {.name = "gyroscope", .required = false, .children = {}},
};

// The top level with the sensors' sections (which sensor_schema.cc defines).
std::vector<KeySchema> MakeStudyKeys() {
  std::vector<KeySchema> keys(std::begin(kStudyKeys), std::end(kStudyKeys));
  for (KeySchema& k : keys) {
    if (k.name == "accelerometer")
      k.children = SensorKeys(sim::SensorKind::kAccelerometer);
    if (k.name == "gyroscope") k.children = SensorKeys(sim::SensorKind::kGyroscope);
  }
  return keys;
}

void AppendPaths(std::span<const KeySchema> schema, const std::string& prefix,
                 std::vector<std::string>& out) {
  for (const KeySchema& k : schema) {
    const std::string path =
        prefix.empty() ? std::string(k.name) : prefix + "." + std::string(k.name);
    if (k.is_section()) {
      AppendPaths(k.children, path, out);
    } else {
      out.push_back(path);
    }
  }
}

// The rows of every value key, in the schema's order.
struct ValueKeyTable {
  std::vector<std::string> paths;
  std::vector<const KeySchema*> rows;
};

void AppendRows(std::span<const KeySchema> schema, const std::string& prefix,
                ValueKeyTable& table) {
  for (const KeySchema& k : schema) {
    const std::string path =
        prefix.empty() ? std::string(k.name) : prefix + "." + std::string(k.name);
    if (k.is_section()) {
      AppendRows(k.children, path, table);
    } else {
      table.paths.push_back(path);
      table.rows.push_back(&k);
    }
  }
}

const ValueKeyTable& Table() {
  static const ValueKeyTable table = [] {
    ValueKeyTable t;
    AppendRows(StudyKeys(), "", t);
    return t;
  }();
  return table;
}

std::vector<std::string> SplitPath(std::string_view path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    parts.emplace_back(path.substr(start, dot - start));
    if (dot == std::string_view::npos) return parts;
    start = dot + 1;
  }
}

}  // namespace

std::span<const KeySchema> StudyKeys() {
  static const std::vector<KeySchema> keys = MakeStudyKeys();
  return keys;
}

std::vector<std::string> SchemaKeyPaths() {
  std::vector<std::string> paths;
  AppendPaths(StudyKeys(), "", paths);
  return paths;
}

std::optional<ValueKey> FindValueKey(std::string_view path) {
  const ValueKeyTable& table = Table();
  const auto at = std::find(table.paths.begin(), table.paths.end(), path);
  if (at == table.paths.end()) return std::nullopt;
  const auto order = static_cast<std::size_t>(at - table.paths.begin());
  return ValueKey{table.rows[order], order};
}

std::string NotAValueKey(std::string_view path) {
  std::span<const KeySchema> schema = StudyKeys();
  std::string prefix;
  const std::vector<std::string> parts = SplitPath(path);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    prefix = prefix.empty() ? parts[i] : prefix + "." + parts[i];
    if (parts[i].empty()) return "empty key in the path";
    const auto known =
        std::find_if(schema.begin(), schema.end(),
                     [&](const KeySchema& k) { return k.name == parts[i]; });
    if (known == schema.end()) {
      std::vector<std::string_view> names;
      for (const KeySchema& k : schema) names.push_back(k.name);
      return "unknown key '" + prefix + "'" + config_yaml::SuggestName(parts[i], names);
    }
    if (i + 1 < parts.size() && !known->is_section()) {
      return "key '" + prefix + "' is a value, not a section";
    }
    if (i + 1 == parts.size() && known->is_section()) {
      return "key '" + prefix + "' is a section, not a value";
    }
    schema = known->children;
  }
  return "";
}

double ToSi(const Unit& unit, double value) {
  return unit.to_si == nullptr ? value : unit.to_si(value);
}

double FromSi(const Unit& unit, double si) {
  if (unit.from_si == nullptr) return si;
  const double guess = unit.from_si(si);
  if (!std::isfinite(guess)) return guess;
  // The conversion rounds: the values of the key whose SI value is `si` lie within a
  // few ulps of the quotient, on either side; of those, the one a person writes with
  // the fewest digits (30, not 29.999999999999996), the quotient's side on a tie.
  double best = guess;
  std::size_t best_digits = std::numeric_limits<std::size_t>::max();
  double down = guess, up = guess;
  for (int step = 0; step <= 8; ++step) {
    for (const double y : {down, up}) {
      if (unit.to_si(y) != si) continue;
      const std::size_t digits = NumberText(y).size();
      if (digits < best_digits) best = y, best_digits = digits;
    }
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
  }
  return best;
}

}  // namespace mpcal::experiments
