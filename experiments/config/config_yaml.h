// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Reading a YAML study file: the place (file:line, or the --set override) of every
// key for messages, and typed readers of a node. Nothing here knows the study's
// keys; study_schema.h holds them.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mpcal::experiments::config_yaml {

// A setting given outside the file (a --set override "a.b.c=value", --trials): its
// messages name it instead of a line.
struct Override {
  std::string text;  // as given, for messages: "trials=10"
  std::string path;  // "a.b.c"
};

class Field;

// The tree being validated and the names of places in it.
class Document {
 public:
  Document(std::string source, YAML::Node root, std::vector<Override> overrides);

  Field Root() const;
  // "<source>:<line>" for a node of the file, "<source>: override '<text>'" for a
  // node an override wrote or created, "<source>" when neither is known.
  std::string Where(const std::string& path, const YAML::Mark& mark) const;
  [[noreturn]] void Fail(const std::string& path, const YAML::Mark& mark,
                         std::string_view message) const;

 private:
  std::string source_;
  YAML::Node root_;
  std::vector<Override> overrides_;
};

// A node of the tree with its dotted path ("accelerometer.bias_mg[2]") and where its
// key and its value are written. A missing key gives an undefined node that keeps
// the enclosing key's place.
class Field {
 public:
  Field(const Document* doc, YAML::Node node, std::string path, YAML::Mark key_mark,
        YAML::Mark value_mark);

  Field Child(std::string_view key) const;
  // The entry (key, value) of this map, as met when iterating it.
  Field Entry(const YAML::Node& key, const YAML::Node& value) const;
  Field Item(std::size_t index) const;

  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }
  bool present() const { return node_.IsDefined(); }
  // The value as written, in flow style ("-1", "[1, 2]"); "" for a null.
  std::string ValueText() const;

  // "<where>: key '<path>': <what>", placed at the value (or the key if none).
  [[noreturn]] void Fail(std::string_view what) const;
  // "<where>: key '<path>': value '<text>' <constraint>".
  [[noreturn]] void FailValue(std::string_view constraint) const;
  // Placed at the key: for messages about a section as a whole.
  [[noreturn]] void FailAtKey(std::string_view what) const;
  // "<where of the key>: <message>", no "key '...'" prefix (unknown keys).
  [[noreturn]] void FailRaw(std::string_view message) const;

 private:
  const Document* doc_;
  YAML::Node node_;
  std::string path_;
  YAML::Mark key_mark_;
  YAML::Mark value_mark_;
};

// Levenshtein distance; "; did you mean 'x'?" when a candidate is close, else
// "; expected one of: ...".
std::size_t EditDistance(std::string_view a, std::string_view b);
std::string SuggestName(std::string_view name, std::span<const std::string_view> names);
// "must be one of a, b, c", with "; did you mean 'b'?" when `text` is close to one.
std::string ChoiceMessage(std::string_view text, std::span<const std::string_view> names);
// "must be an integer in [min, max]" (">= min" when max is the largest int64).
std::string IntegerRangeText(std::int64_t min, std::int64_t max);

// A constraint on a number, with the words that state it ("must be > 0").
struct NumberRule {
  bool (*ok)(double);
  std::string_view text;
};
inline constexpr NumberRule kAnyFinite{[](double) { return true; }, "must be finite"};
// A constraint on a text.
struct TextRule {
  bool (*ok)(std::string_view);
  std::string_view text;
};
inline constexpr TextRule kAnyText{[](std::string_view) { return true; }, ""};

// A plain (unquoted) number that is finite and satisfies `rule`.
double ReadNumber(const Field& field, NumberRule rule);
// A plain integer in [min, max].
std::int64_t ReadInteger(const Field& field, std::int64_t min, std::int64_t max);
bool ReadBool(const Field& field);
// A scalar, as written.
std::string ReadString(const Field& field);
// A list of exactly 3 numbers, each satisfying `rule`.
Eigen::Vector3d ReadVector3(const Field& field, NumberRule rule);

template <class T>
struct Choice {
  std::string_view name;
  T value;
};
[[noreturn]] void FailChoice(const Field& field, std::span<const std::string_view> names);
// One of the names in `choices`, else "must be one of ...; did you mean ...?".
template <class T>
T ReadChoice(const Field& field, std::span<const Choice<T>> choices) {
  const std::string text = ReadString(field);
  std::vector<std::string_view> names;
  for (const Choice<T>& choice : choices) {
    if (choice.name == text) return choice.value;
    names.push_back(choice.name);
  }
  FailChoice(field, names);
}

}  // namespace mpcal::experiments::config_yaml
