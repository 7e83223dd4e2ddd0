// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/config/config_yaml.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include "estimators/base/config_error.h"
#include "estimators/base/decimal_number.h"

namespace mpcal::experiments::config_yaml {
namespace {

// True when `path` is `prefix` or lies inside it ("a.b" is inside "a", "a[2]" too).
bool IsWithin(const std::string& path, const std::string& prefix) {
  if (path.size() < prefix.size() || path.compare(0, prefix.size(), prefix) != 0) {
    return false;
  }
  return path.size() == prefix.size() || path[prefix.size()] == '.' ||
         path[prefix.size()] == '[';
}

std::string JoinPath(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string Join(std::span<const std::string_view> names) {
  std::string out;
  for (std::string_view name : names)
    out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

// A plain scalar: not a quoted string (yaml-cpp tags those "!"), not a null.
bool IsPlainScalar(const YAML::Node& node) {
  return node.IsScalar() && node.Tag() != "!";
}

// A node in flow style, as one line: "-1", "[1, 2]", "{a: 1}".
std::string FlowText(const YAML::Node& node) {
  YAML::Emitter emitter;
  emitter << YAML::Flow << node;
  return emitter.c_str();
}

}  // namespace

// ----------------------------------------------------------------------------------
// Document and Field

Document::Document(std::string source, YAML::Node root, std::vector<Override> overrides)
    : source_(std::move(source)), root_(root), overrides_(std::move(overrides)) {}

Field Document::Root() const {
  return Field(this, root_, "", YAML::Mark::null_mark(), YAML::Mark::null_mark());
}

std::string Document::Where(const std::string& path, const YAML::Mark& mark) const {
  for (const Override& o : overrides_) {
    if (!path.empty() && IsWithin(path, o.path))
      return source_ + ": override '" + o.text + "'";
  }
  if (!mark.is_null()) return source_ + ":" + std::to_string(mark.line + 1);
  // A section an override created: no line; name the override that created it.
  const std::string top = path.substr(0, path.find_first_of(".["));
  for (const Override& o : overrides_) {
    if (!top.empty() && IsWithin(o.path, top))
      return source_ + ": override '" + o.text + "'";
  }
  return source_;
}

void Document::Fail(const std::string& path, const YAML::Mark& mark,
                    std::string_view message) const {
  const std::string where = Where(path, mark);
  throw ConfigError(where.empty() ? std::string(message)
                                  : where + ": " + std::string(message));
}

Field::Field(const Document* doc, YAML::Node node, std::string path, YAML::Mark key_mark,
             YAML::Mark value_mark)
    : doc_(doc),
      node_(node),
      path_(std::move(path)),
      key_mark_(key_mark),
      value_mark_(value_mark) {}

Field Field::Entry(const YAML::Node& key, const YAML::Node& value) const {
  const std::string name = key.IsScalar() ? key.Scalar() : FlowText(key);
  const YAML::Mark value_mark = value.IsNull() ? YAML::Mark::null_mark() : value.Mark();
  return Field(doc_, value, JoinPath(path_, name), key.Mark(), value_mark);
}

Field Field::Child(std::string_view key) const {
  if (node_.IsMap()) {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == key)
        return Entry(it->first, it->second);
    }
  }
  return Field(doc_, YAML::Node(YAML::NodeType::Undefined), JoinPath(path_, key),
               key_mark_, YAML::Mark::null_mark());
}

Field Field::Item(std::size_t index) const {
  const YAML::Node item = node_[index];
  return Field(doc_, item, path_ + "[" + std::to_string(index) + "]", item.Mark(),
               item.Mark());
}

std::string Field::ValueText() const {
  if (!node_.IsDefined() || node_.IsNull()) return "";
  // A quoted scalar keeps its quotes (it is a string, which is why it is wrong where a
  // number or a bool is expected); a long value is cut so that the message stays one
  // readable line.
  constexpr std::size_t kMaxShown = 60;
  std::string text = node_.IsScalar() && node_.Tag() == "!" ? "\"" + node_.Scalar() + "\""
                                                            : FlowText(node_);
  if (text.size() > kMaxShown) text = text.substr(0, kMaxShown - 3) + "...";
  return text;
}

void Field::Fail(std::string_view what) const {
  doc_->Fail(path_, value_mark_.is_null() ? key_mark_ : value_mark_,
             "key '" + path_ + "': " + std::string(what));
}

void Field::FailValue(std::string_view constraint) const {
  Fail("value '" + ValueText() + "' " + std::string(constraint));
}

void Field::FailAtKey(std::string_view what) const {
  doc_->Fail(path_, key_mark_, "key '" + path_ + "': " + std::string(what));
}

void Field::FailRaw(std::string_view message) const {
  doc_->Fail(path_, key_mark_, message);
}

// ----------------------------------------------------------------------------------
// Suggestions

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
    }
  }
  return row[b.size()];
}

std::string SuggestName(std::string_view name, std::span<const std::string_view> names) {
  std::string_view best;
  std::size_t best_distance = std::string_view::npos;
  for (std::string_view candidate : names) {
    const std::size_t d = EditDistance(name, candidate);
    if (d < best_distance) best = candidate, best_distance = d;
  }
  // Close: a typo, a wrong unit suffix ("_dps" for "_mg"): up to a third of the name.
  const std::size_t close = std::max<std::size_t>(2, name.size() / 3);
  if (!best.empty() && best_distance <= close) {
    return "; did you mean '" + std::string(best) + "'?";
  }
  return "; expected one of: " + Join(names);
}

std::string ChoiceMessage(std::string_view text,
                          std::span<const std::string_view> names) {
  std::string message = "must be one of " + Join(names);
  const std::string suggestion = SuggestName(text, names);
  if (suggestion.starts_with("; did you mean")) message += suggestion;
  return message;
}

std::string IntegerRangeText(std::int64_t min, std::int64_t max) {
  return max == std::numeric_limits<std::int64_t>::max()
             ? "must be an integer >= " + std::to_string(min)
             : "must be an integer in [" + std::to_string(min) + ", " +
                   std::to_string(max) + "]";
}

// ----------------------------------------------------------------------------------
// Typed readers

namespace {

// A scalar with an explicit YAML tag ("!!int 5"): the tag would be ignored, so it is
// an error.
void RejectTag(const Field& field) {
  const YAML::Node& node = field.node();
  if (node.IsScalar() && node.Tag() != "?" && node.Tag() != "!") {
    field.FailValue("has a YAML tag ('" + node.Tag() + "'): write the value without it");
  }
}

}  // namespace

double ReadNumber(const Field& field, NumberRule rule) {
  if (!field.present()) field.FailAtKey("missing (required)");
  RejectTag(field);
  if (!IsPlainScalar(field.node())) {
    field.Fail("value '" + field.ValueText() + "': expected a number");
  }
  const DecimalNumber number = ParseDecimal(field.node().Scalar());
  if (!number.value) {
    if (number.problem == "is not a decimal number") {
      field.Fail("value '" + field.ValueText() + "': expected a number");
    }
    field.FailValue(number.problem);
  }
  if (!rule.ok(*number.value)) field.FailValue(rule.text);
  return *number.value;
}

std::int64_t ReadInteger(const Field& field, std::int64_t min, std::int64_t max) {
  if (!field.present()) field.FailAtKey("missing (required)");
  const std::string range = IntegerRangeText(min, max);
  RejectTag(field);
  if (!IsPlainScalar(field.node())) field.FailValue(range);
  const DecimalInteger number = ParseDecimalInteger(field.node().Scalar());
  if (!number.value) {
    const bool syntax = number.problem != "is not a decimal number" &&
                        number.problem != "is not an integer" &&
                        !number.problem.starts_with("is out of the range");
    field.FailValue(syntax ? number.problem : range);
  }
  if (*number.value < min || *number.value > max) field.FailValue(range);
  return *number.value;
}

bool ReadBool(const Field& field) {
  bool value = false;
  RejectTag(field);
  if (!IsPlainScalar(field.node()) || !YAML::convert<bool>::decode(field.node(), value)) {
    field.FailValue("must be true or false");
  }
  return value;
}

std::string ReadString(const Field& field) {
  if (!field.present()) field.FailAtKey("missing (required)");
  if (!field.node().IsScalar())
    field.Fail("value '" + field.ValueText() + "': expected a string");
  return field.node().Scalar();
}

Eigen::Vector3d ReadVector3(const Field& field, NumberRule rule) {
  if (!field.present()) field.FailAtKey("missing (required)");
  const YAML::Node& node = field.node();
  if (!node.IsSequence() || node.size() != 3) {
    const std::string got =
        node.IsSequence() ? ", got " + std::to_string(node.size()) + " items" : "";
    field.Fail("value '" + field.ValueText() + "': expected a list of 3 numbers" + got);
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i)
    v[i] = ReadNumber(field.Item(static_cast<std::size_t>(i)), rule);
  return v;
}

void FailChoice(const Field& field, std::span<const std::string_view> names) {
  field.FailValue(ChoiceMessage(field.ValueText(), names));
}

}  // namespace mpcal::experiments::config_yaml
