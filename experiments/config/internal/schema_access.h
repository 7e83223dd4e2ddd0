// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What the schema's rows are made of (study_schema.cc, sensor_schema.cc): values of
// the type a row states (Apply has checked it), the units of the keys, and the
// sections and sensors a setting reaches, made when it is the first. Internal to
// experiments/config/.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "estimators/base/units.h"
#include "experiments/config/config_yaml.h"
#include "experiments/config/key_error.h"
#include "experiments/config/study_schema.h"

namespace mpcal::experiments::schema {

// The units of the keys.
inline constexpr Unit kNoUnit{};
inline constexpr Unit kMilliG{&MilliGToMps2, &MpsToMilliG};
inline constexpr Unit kDegrees{&DegToRad, &RadToDeg};  // deg, deg/s
inline constexpr Unit kPartsPerMillion{[](double ppm) { return kPpm * ppm; },
                                       [](double relative) { return relative / kPpm; }};

// The rules of the keys' own values.
inline constexpr config_yaml::NumberRule kPositive{[](double x) { return x > 0.0; },
                                                   "must be > 0"};
inline constexpr config_yaml::NumberRule kNonNegative{[](double x) { return x >= 0.0; },
                                                      "must be >= 0"};

// Whether `value` has the type of `spec` (for positions and sample sizes: of a study
// of `kind`) and satisfies its own rule; KeyError at `path` (an item's path for a
// list's item) otherwise. What Apply checks before it sets, and Validate on every
// key a study holds.
void CheckValue(const std::string& path, const ValueSpec& spec, const SettingValue& value,
                StudyKind kind);

// The value as a YAML node: numbers as the shortest text that reads back as the same
// double, lists as sequences.
YAML::Node ValueNode(const SettingValue& value);

// A value of the row's type (checked by Apply before any setter runs).
double Number(const SettingValue& value);  // a double or an integer
std::int64_t Integer(const SettingValue& value);
bool Bool(const SettingValue& value);
const std::string& Text(const SettingValue& value);
const Eigen::Vector3d& Vector3(const SettingValue& value);
std::vector<double> Numbers(const SettingValue& value);
std::vector<int> Sizes(const SettingValue& value);  // integers within int
const std::vector<std::string>& Texts(const SettingValue& value);

// A number in SI and back in the key's unit (ToSi, FromSi), component-wise.
Eigen::Vector3d ToSi3(const Unit& unit, const Eigen::Vector3d& value);
Eigen::Vector3d FromSi3(const Unit& unit, const Eigen::Vector3d& si);

// An optional key's value: none at its default (a written study leaves it out).
template <class T>
KeyValue UnlessDefault(const T& value, const T& default_value) {
  if (value == default_value) return std::nullopt;
  return SettingValue(value);
}
inline KeyValue UnlessZero(const Eigen::Vector3d& value) {
  if (value.isZero(0.0)) return std::nullopt;
  return SettingValue(value);
}

// The noise and bias magnitudes, relative to |K|, that the bound and the fits
// resolve in double precision: the white sigma in [1e-12, 1e3] |K| (below, the
// information N K^2 / sigma^2 leaves the range where its inverse is exact; a
// sigma of 5e-324 mg is 0 m/s^2), every other magnitude at most 1e3 |K|.
inline constexpr double kMinWhiteOfReference = 1e-12;
inline constexpr double kMaxMagnitudeOfReference = 1e3;
// "must be within [lo, hi] (min to max times <the reference key>): beyond, ...": the
// range of a magnitude of `sensor`, in its bias's unit.
std::string WithinReferenceMessage(const SensorStudyConfig& sensor, double min,
                                   double max);

// The sensor of `kind`, added (accelerometer first) when the study has none.
SensorStudyConfig& SensorFor(StudyConfig& study, sim::SensorKind kind);

// The kind-specific part of the study, or a KeyError at `path` ("is for study:
// <kind> only") when the study is of another kind.
template <class Kind>
Kind& KindPart(StudyConfig& study, std::string_view path, std::string_view kind) {
  if (auto* part = std::get_if<Kind>(&study.variant)) return *part;
  throw KeyError(std::string(path), KeyError::Place::kKey,
                 "is for study: " + std::string(kind) + " only");
}

// The value of `choices` named `text`, or a KeyError at `path`: "must be one of
// ...; did you mean ...?".
template <class T>
T ChoiceOf(std::string_view path, const std::string& text,
           std::span<const config_yaml::Choice<T>> choices) {
  std::vector<std::string_view> names;
  for (const config_yaml::Choice<T>& choice : choices) {
    if (choice.name == text) return choice.value;
    names.push_back(choice.name);
  }
  throw KeyError(std::string(path), KeyError::Place::kValue,
                 config_yaml::ChoiceMessage(text, names), text);
}
template <class T>
std::string_view NameOf(T value, std::span<const config_yaml::Choice<T>> choices) {
  for (const config_yaml::Choice<T>& choice : choices) {
    if (choice.value == value) return choice.name;
  }
  return "";
}

}  // namespace mpcal::experiments::schema
