// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/config/study_patch.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "estimators/base/number_text.h"
#include "experiments/config/internal/schema_access.h"
#include "experiments/config/key_error.h"
#include "experiments/config/study_schema.h"

namespace mpcal::experiments {
namespace {

using Place = KeyError::Place;

std::string Item(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

[[noreturn]] void FailType(const std::string& path, std::string_view expected,
                           const SettingValue& value) {
  throw KeyError(path, Place::kKey,
                 "expected " + std::string(expected) + ", not " + ValueText(value));
}

void CheckNumber(const std::string& path, const ValueSpec& spec, double x) {
  if (!std::isfinite(x))
    throw KeyError(path, Place::kValue, "must be finite", NumberText(x));
  if (!spec.rule.ok(x)) {
    throw KeyError(path, Place::kValue, std::string(spec.rule.text), NumberText(x));
  }
}

void CheckInteger(const std::string& path, const ValueSpec& spec, std::int64_t n) {
  if (n < spec.min || n > spec.max) {
    throw KeyError(path, Place::kValue, config_yaml::IntegerRangeText(spec.min, spec.max),
                   std::to_string(n));
  }
}

void CheckText(const std::string& path, const ValueSpec& spec, const std::string& text) {
  if (!spec.text_rule.ok(text)) {
    throw KeyError(path, Place::kValue, std::string(spec.text_rule.text), text);
  }
}

template <class T>
const T& Need(const std::string& path, const SettingValue& value,
              std::string_view expected) {
  if (const T* v = std::get_if<T>(&value)) return *v;
  FailType(path, expected, value);
}

// A number: a double, or an integer (what code may give for 100.0).
double NeedNumber(const std::string& path, const SettingValue& value) {
  if (const auto* n = std::get_if<std::int64_t>(&value)) return static_cast<double>(*n);
  return Need<double>(path, value, "a number");
}

void CheckNumbers(const std::string& path, const ValueSpec& spec,
                  const SettingValue& value) {
  if (const auto* integers = std::get_if<std::vector<std::int64_t>>(&value)) {
    for (std::size_t i = 0; i < integers->size(); ++i) {
      CheckNumber(Item(path, i), spec, static_cast<double>((*integers)[i]));
    }
    return;
  }
  const auto& numbers = Need<std::vector<double>>(path, value, "a list of numbers");
  for (std::size_t i = 0; i < numbers.size(); ++i) {
    CheckNumber(Item(path, i), spec, numbers[i]);
  }
}

void CheckIntegers(const std::string& path, const ValueSpec& spec,
                   const SettingValue& value) {
  const auto& integers =
      Need<std::vector<std::int64_t>>(path, value, "a list of integers");
  for (std::size_t i = 0; i < integers.size(); ++i) {
    CheckInteger(Item(path, i), spec, integers[i]);
  }
}

void CheckTexts(const std::string& path, const ValueSpec& spec, const SettingValue& value,
                std::string_view expected) {
  const auto& texts = Need<std::vector<std::string>>(path, value, expected);
  for (std::size_t i = 0; i < texts.size(); ++i) CheckText(Item(path, i), spec, texts[i]);
}

// positions: a name or PATH.csv, a list of finite [x, y, z], or for position_sets a
// non-empty list of names.
void CheckPositions(const std::string& path, const SettingValue& value, StudyKind kind) {
  if (kind == StudyKind::kPositionSets) {
    const auto& names = Need<std::vector<std::string>>(
        path, value, "a list of sets, e.g. [cube26, cube14, fibonacci:14]");
    if (names.empty()) {
      FailType(path, "a list of sets, e.g. [cube26, cube14, fibonacci:14]", value);
    }
    return;
  }
  if (std::holds_alternative<std::string>(value)) return;
  const auto& directions = Need<std::vector<Eigen::Vector3d>>(
      path, value, "a set name (e.g. cube26) or a list of [x, y, z]");
  for (std::size_t i = 0; i < directions.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(directions[i][a])) {
        throw KeyError(Item(Item(path, i), static_cast<std::size_t>(a)), Place::kValue,
                       "must be finite", NumberText(directions[i][a]));
      }
    }
  }
}

// samples_per_position: an integer, or for sample_size_sweep a non-empty list.
void CheckSampleSizes(const std::string& path, const ValueSpec& spec,
                      const SettingValue& value, StudyKind kind) {
  if (kind != StudyKind::kSampleSizeSweep) {
    if (std::holds_alternative<std::vector<std::int64_t>>(value)) {
      throw KeyError(path, Place::kKey,
                     "a list of sizes is for study: sample_size_sweep");
    }
    CheckInteger(path, spec, Need<std::int64_t>(path, value, "an integer"));
    return;
  }
  const auto& sizes =
      Need<std::vector<std::int64_t>>(path, value, "a list of integers >= 1");
  if (sizes.empty()) FailType(path, "a list of integers >= 1", value);
  CheckIntegers(path, spec, value);
}

}  // namespace

void schema::CheckValue(const std::string& path, const ValueSpec& spec,
                        const SettingValue& value, StudyKind kind) {
  switch (spec.type) {
    case ValueType::kBool:
      Need<bool>(path, value, "true or false");
      return;
    case ValueType::kInteger:
      CheckInteger(path, spec, Need<std::int64_t>(path, value, "an integer"));
      return;
    case ValueType::kNumber:
      CheckNumber(path, spec, NeedNumber(path, value));
      return;
    case ValueType::kText:
      CheckText(path, spec, Need<std::string>(path, value, "a text"));
      return;
    case ValueType::kVector3: {
      const auto& v = Need<Eigen::Vector3d>(path, value, "a list of 3 numbers");
      for (int a = 0; a < 3; ++a)
        CheckNumber(Item(path, static_cast<std::size_t>(a)), spec, v[a]);
      return;
    }
    case ValueType::kIntegerList:
      CheckIntegers(path, spec, value);
      return;
    case ValueType::kNumberList:
      CheckNumbers(path, spec, value);
      return;
    case ValueType::kTextList:
      CheckTexts(path, spec, value, spec.list_of);
      return;
    case ValueType::kPositions:
      CheckPositions(path, value, kind);
      return;
    case ValueType::kSampleSizes:
      CheckSampleSizes(path, spec, value, kind);
      return;
  }
}

namespace {

YAML::Node NumberNode(double x) { return YAML::Node(NumberText(x)); }

struct Maker {
  YAML::Node operator()(bool b) const { return YAML::Node(b ? "true" : "false"); }
  YAML::Node operator()(std::int64_t n) const { return YAML::Node(std::to_string(n)); }
  YAML::Node operator()(double x) const { return NumberNode(x); }
  YAML::Node operator()(const std::string& text) const { return YAML::Node(text); }
  YAML::Node operator()(const Eigen::Vector3d& v) const {
    YAML::Node node(YAML::NodeType::Sequence);
    for (int a = 0; a < 3; ++a) node.push_back(NumberNode(v[a]));
    return node;
  }
  template <class T>
  YAML::Node operator()(const std::vector<T>& items) const {
    YAML::Node node(YAML::NodeType::Sequence);
    for (const T& item : items) node.push_back((*this)(item));
    return node;
  }
};

}  // namespace

YAML::Node schema::ValueNode(const SettingValue& value) {
  return std::visit(Maker{}, value);
}

void Apply(StudyConfig& study, const StudyPatch& patch) {
  std::vector<std::pair<ValueKey, const Setting*>> ordered;
  for (const Setting& setting : patch) {
    const std::optional<ValueKey> key = FindValueKey(setting.key);
    if (!key) throw KeyError(setting.key, Place::kRaw, NotAValueKey(setting.key));
    for (const auto& [earlier_key, earlier] : ordered) {
      if (earlier->key == setting.key) {
        throw KeyError(setting.key, Place::kKey, "is given twice");
      }
    }
    ordered.emplace_back(*key, &setting);
  }
  std::stable_sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) {
    return a.first.order < b.first.order;
  });
  for (const auto& [key, setting] : ordered) {
    const ValueSpec& spec = key.row->value;
    schema::CheckValue(setting->key, spec, setting->value, study.kind());
    spec.set(study, setting->value);
  }
}

StudyConfig Patched(StudyConfig study, const StudyPatch& patch) {
  Apply(study, patch);
  Validate(study);
  return study;
}

std::string ValueText(const SettingValue& value) {
  YAML::Emitter emitter;
  emitter << YAML::Flow << schema::ValueNode(value);
  return emitter.c_str();
}

std::string SettingText(const Setting& setting) {
  return setting.key + "=" + ValueText(setting.value);
}

}  // namespace mpcal::experiments
