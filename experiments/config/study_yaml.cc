// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/config/study_yaml.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <optional>
#include <set>
#include <sstream>

#include "estimators/base/activity.h"
#include "estimators/base/config_error.h"
#include "estimators/base/text_file.h"
#include "experiments/config/config_yaml.h"
#include "experiments/config/internal/schema_access.h"
#include "experiments/config/key_error.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/study_schema.h"

namespace mpcal::experiments {
namespace {

namespace cy = config_yaml;
using cy::Field;
using cy::Override;

// ---------------------------------------------------------------------------------
// The text

// Whether `line` begins with a document marker, "---" or "...", followed by a blank
// or its end; `rest` is what follows it.
bool DocumentMarker(std::string_view line, std::string_view& rest) {
  if (line.size() < 3 || (line.substr(0, 3) != "---" && line.substr(0, 3) != "...")) {
    return false;
  }
  if (line.size() > 3 && line[3] != ' ' && line[3] != '\t' && line[3] != '\r') {
    return false;
  }
  rest = line.substr(3);
  return true;
}

// Refuses a document whose root begins with ',' (after blanks, comments, directives,
// markers, anchors and tags): on it yaml-cpp 0.7 (Debian's) never consumes the
// token and LoadAll returns ever more empty documents, without end and without
// bound on memory (found by the study-file fuzzer). A YAML parser rejects it.
void RefuseALeadingFlowEntry(std::string_view text, std::string_view source) {
  bool document_start = true;
  int line_number = 0;
  for (std::size_t begin = 0; begin <= text.size();) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    std::string_view line = text.substr(begin, end - begin);
    begin = end + 1;
    ++line_number;
    std::string_view rest = line;
    if (DocumentMarker(line, rest)) {
      document_start = true;
    } else if (!document_start || (!line.empty() && line[0] == '%')) {
      continue;
    }
    for (;;) {
      const std::size_t at = rest.find_first_not_of(" \t\r");
      if (at == std::string_view::npos || rest[at] == '#') break;
      rest = rest.substr(at);
      if (rest[0] == '&' || rest[0] == '!') {  // an anchor or a tag: the node follows
        // (yaml-cpp ends either at a flow indicator too: "!t," is a tag and a ',')
        rest = rest.substr(std::min(rest.find_first_of(" \t\r,[]{}"), rest.size()));
        continue;
      }
      if (rest[0] == ',') {
        throw ConfigError(std::string(source) + ":" + std::to_string(line_number) +
                          ": invalid YAML: a document cannot begin with ','");
      }
      document_start = false;
      break;
    }
  }
}

// The line where a second document's content begins, if any: content after a
// document marker that follows content. A marker at column 0 ends any block or
// quoted scalar (c-forbidden), so the text alone decides it. (Not LoadAll: yaml-cpp
// 0.7's LoadAll loops without end on some malformed files, a stray ',' at block
// level among them; Load, which reads the first document, does not.)
std::optional<int> SecondDocumentLine(std::string_view text) {
  bool content = false, ended = false;
  int line_number = 0;
  for (std::size_t begin = 0; begin < text.size();) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    const std::string_view line = text.substr(begin, end - begin);
    begin = end + 1;
    ++line_number;
    std::string_view rest = line;
    const bool marker = DocumentMarker(line, rest);
    if (marker && content) ended = true;
    if (!marker && !line.empty() && line[0] == '%') continue;  // a directive
    const std::size_t at = rest.find_first_not_of(" \t\r");
    if (at == std::string_view::npos || rest[at] == '#') continue;
    if (ended) return line_number;
    content = true;
  }
  return std::nullopt;
}

// A study of 10^6 positions written out is ~70 MB; a flow list may be one line.
constexpr TextLimits kStudyFileLimits{.max_bytes = std::uintmax_t{1} << 28,
                                      .max_lines = std::uintmax_t{1} << 28,
                                      .max_line_bytes = std::size_t{1} << 28,
                                      .lines_advice = {}};

YAML::Node ParseYaml(const std::string& yaml_text, std::string_view source) {
  CheckText(yaml_text, kStudyFileLimits, std::string(source), "study file");
  RefuseALeadingFlowEntry(yaml_text, source);
  // A second document would be ignored by a one-document read: that is an error,
  // not a silent loss of what the user wrote.
  if (const auto line = SecondDocumentLine(yaml_text)) {
    throw ConfigError(std::string(source) + ":" + std::to_string(*line) +
                      ": a second YAML document begins here (after '---' or '...'); a "
                      "study is one, and YAML documents after the first would be lost");
  }
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    const std::string line =
        e.mark.is_null() ? "" : ":" + std::to_string(e.mark.line + 1);
    throw ConfigError(std::string(source) + line + ": invalid YAML: " + e.msg);
  }
  if (root.IsNull()) throw ConfigError(std::string(source) + ": the study file is empty");
  if (!root.IsMap()) {
    throw ConfigError(
        std::string(source) + ":" + std::to_string(root.Mark().line + 1) +
        ": expected a map of keys (study: ..., name: ...) at the top level");
  }
  return root;
}

// ---------------------------------------------------------------------------------
// --set: the user's overrides, merged into the tree as the file's own keys

std::vector<std::string> SplitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

[[noreturn]] void FailOverride(std::string_view source, const std::string& text,
                               std::string_view message) {
  throw ConfigError(std::string(source) + ": override '" + text +
                    "': " + std::string(message));
}

// Two settings of one key (`--trials 10 --set trials=20`), or of a section and a key
// in it: the later would silently replace the earlier, unread and unchecked.
void RefuseOverlap(const std::vector<Override>& applied, const std::string& path,
                   std::string_view source, const std::string& text) {
  for (const Override& earlier : applied) {
    const std::string& a = earlier.path;
    if (a == path || path.starts_with(a + ".") || a.starts_with(path + ".")) {
      FailOverride(source, text,
                   "key '" + path + "' is also set by override '" + earlier.text +
                       "' (--trials, --seed and --write-trials are overrides too): "
                       "give each key once");
    }
  }
}

void ApplyOverride(YAML::Node& root, const std::string& text, std::string_view source,
                   std::vector<Override>& applied) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) FailOverride(source, text, "expected key.path=value");
  const std::string path = text.substr(0, eq);
  const std::string not_a_key = NotAValueKey(path);
  if (!not_a_key.empty() && !not_a_key.ends_with("is a section, not a value")) {
    FailOverride(source, text, not_a_key);
  }
  RefuseOverlap(applied, path, source, text);
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    FailOverride(source, text, "the value is not valid YAML: " + e.msg);
  }
  const std::vector<std::string> parts = SplitPath(path);
  YAML::Node cur = root;  // shares; reset() below re-binds (operator= would copy into)
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = cur[parts[i]];
    if (!next.IsDefined() || next.IsNull())
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
    if (!cur[parts[i]].IsMap()) {
      FailOverride(source, text, "'" + parts[i] + "' in the file is not a section");
    }
    cur.reset(cur[parts[i]]);
  }
  cur[parts.back()] = value;
  applied.push_back(Override{text, path});
}

// ---------------------------------------------------------------------------------
// The keys of the tree

std::string FlowText(const YAML::Node& node) {
  YAML::Emitter emitter;
  emitter << YAML::Flow << node;
  return emitter.c_str();
}

// Checks `section` against `schema`, recursively: every key known and given once,
// every required key present (in the tree or among `typed`, the paths the command
// line's typed settings give), every section a non-empty map.
void CheckKeys(const Field& section, std::span<const KeySchema> schema,
               const std::set<std::string>& typed) {
  const YAML::Node& node = section.node();
  // "rig:" and "rig: {}" alike (the top level's own "{}" is missing keys instead).
  const bool top = section.path().empty();
  if (node.IsNull() || (!top && node.IsMap() && node.size() == 0)) {
    section.FailAtKey("the section is empty");
  }
  if (!node.IsMap())
    section.Fail("value '" + section.ValueText() + "': expected a map of keys");
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const Field child = section.Entry(it->first, it->second);
    const std::string key =
        it->first.IsScalar() ? it->first.Scalar() : FlowText(it->first);
    const auto known = std::find_if(schema.begin(), schema.end(),
                                    [&](const KeySchema& k) { return k.name == key; });
    if (known == schema.end()) {
      std::vector<std::string_view> names;
      for (const KeySchema& k : schema) names.push_back(k.name);
      child.FailRaw("unknown key '" + child.path() + "'" + cy::SuggestName(key, names));
    }
    if (!seen.insert(key).second)
      child.FailRaw("key '" + child.path() + "' is given twice");
    if (known->is_section()) CheckKeys(child, known->children, typed);
  }
  for (const KeySchema& k : schema) {
    const Field child = section.Child(k.name);
    if (k.required && !seen.contains(std::string(k.name)) &&
        !typed.contains(child.path())) {
      child.FailAtKey("missing (required)");
    }
  }
}

// Rules of how a file states a value, which the value cannot show: of the white
// noise's two forms, one; a bias instability's sigma with its tau.
void CheckNoiseKeys(const Field& root) {
  for (const sim::SensorKind kind :
       {sim::SensorKind::kAccelerometer, sim::SensorKind::kGyroscope}) {
    const Field noise = root.Child(SensorName(kind)).Child("noise");
    const Field sigma = noise.Child(NoiseKeyOf(kind, NoiseKey::kWhiteSigma));
    const Field density = noise.Child(NoiseKeyOf(kind, NoiseKey::kWhiteDensity));
    if (sigma.present() && density.present()) {
      density.FailAtKey(
          "give either '" + std::string(NoiseKeyOf(kind, NoiseKey::kWhiteSigma)) +
          "' (per sample) or '" + std::string(NoiseKeyOf(kind, NoiseKey::kWhiteDensity)) +
          "', not both");
    }
    const Field bias = noise.Child(NoiseKeyOf(kind, NoiseKey::kBiasInstability));
    const Field tau = noise.Child(NoiseKeyOf(kind, NoiseKey::kBiasInstabilityTau));
    if (bias.present() != tau.present()) {
      (bias.present() ? tau : bias)
          .FailAtKey("missing: give '" +
                     std::string(NoiseKeyOf(kind, NoiseKey::kBiasInstability)) +
                     "' and '" +
                     std::string(NoiseKeyOf(kind, NoiseKey::kBiasInstabilityTau)) +
                     "' together (or neither)");
    }
  }
}

// ---------------------------------------------------------------------------------
// Nodes to values

// A list (empty only where allow_empty), each item read by `read`.
template <class T, class Read>
std::vector<T> ReadList(const Field& field, std::string_view expected, bool allow_empty,
                        Read read) {
  const YAML::Node& node = field.node();
  if (!node.IsSequence() || (node.size() == 0 && !allow_empty)) {
    field.Fail("value '" + field.ValueText() + "': expected " + std::string(expected));
  }
  std::vector<T> items;
  for (std::size_t i = 0; i < node.size(); ++i) items.push_back(read(field.Item(i)));
  return items;
}

std::vector<std::string> ReadTexts(const Field& field, std::string_view list_of) {
  return ReadList<std::string>(
      field, "a list of " + std::string(list_of), false, [&](const Field& item) {
        if (!item.node().IsScalar()) {
          item.Fail("value '" + item.ValueText() + "': expected one of " +
                    std::string(list_of));
        }
        return item.node().Scalar();
      });
}

std::vector<std::int64_t> ReadIntegers(const Field& field, const ValueSpec& spec,
                                       bool allow_empty) {
  return ReadList<std::int64_t>(
      field, "a list of integers >= " + std::to_string(spec.min), allow_empty,
      [&](const Field& item) { return cy::ReadInteger(item, spec.min, spec.max); });
}

SettingValue ReadPositions(const Field& field, StudyKind kind) {
  const YAML::Node& node = field.node();
  if (kind == StudyKind::kPositionSets) {
    if (!node.IsSequence() || node.size() == 0) {
      field.Fail("value '" + field.ValueText() +
                 "': position_sets needs a list of sets, e.g. [cube26, cube14, "
                 "fibonacci:14]");
    }
    return ReadList<std::string>(field, "", false, [](const Field& item) {
      if (!item.node().IsScalar()) {
        item.Fail("value '" + item.ValueText() + "': expected a set name or PATH.csv");
      }
      return item.node().Scalar();
    });
  }
  if (node.IsScalar()) return node.Scalar();
  if (!node.IsSequence()) {
    field.Fail("value '" + field.ValueText() +
               "': expected a set name (e.g. cube26) or a list of [x, y, z]");
  }
  return ReadList<Eigen::Vector3d>(field, "", true, [](const Field& item) {
    return cy::ReadVector3(item, cy::kAnyFinite);
  });
}

SettingValue ReadSampleSizes(const Field& field, const ValueSpec& spec, StudyKind kind) {
  if (kind == StudyKind::kSampleSizeSweep) return ReadIntegers(field, spec, false);
  if (field.node().IsSequence()) {
    field.Fail("a list of sizes is for study: sample_size_sweep");
  }
  return cy::ReadInteger(field, spec.min, spec.max);
}

// The value of `field` as its row takes it (the row's own rule is Apply's to check).
SettingValue ReadValue(const Field& field, const ValueSpec& spec, StudyKind kind) {
  switch (spec.type) {
    case ValueType::kBool:
      return cy::ReadBool(field);
    case ValueType::kInteger:
      return cy::ReadInteger(field, spec.min, spec.max);
    case ValueType::kNumber:
      return cy::ReadNumber(field, cy::kAnyFinite);
    case ValueType::kText:
      return cy::ReadString(field);
    case ValueType::kVector3:
      return cy::ReadVector3(field, cy::kAnyFinite);
    case ValueType::kIntegerList:
      return ReadIntegers(field, spec, true);
    case ValueType::kNumberList:
      return ReadList<double>(
          field, "a list of " + std::string(spec.list_of), false,
          [](const Field& item) { return cy::ReadNumber(item, cy::kAnyFinite); });
    case ValueType::kTextList:
      return ReadTexts(field, spec.list_of);
    case ValueType::kPositions:
      return ReadPositions(field, kind);
    case ValueType::kSampleSizes:
      return ReadSampleSizes(field, spec, kind);
  }
  field.Fail("has a type the schema does not know");
}

// The settings of every value key the tree holds, in the schema's order; `study`
// first, as it decides how positions and samples_per_position read.
void AppendSettings(const Field& section, std::span<const KeySchema> schema,
                    StudyKind& kind, StudyPatch& patch) {
  for (const KeySchema& k : schema) {
    const Field field = section.Child(k.name);
    if (!field.present()) continue;
    if (k.is_section()) {
      AppendSettings(field, k.children, kind, patch);
      continue;
    }
    SettingValue value = ReadValue(field, k.value, kind);
    if (field.path() == "study") {
      if (const auto parsed = ParseStudyKind(schema::Text(value))) kind = *parsed;
    }
    patch.push_back({.key = field.path(), .value = std::move(value)});
  }
}

// ---------------------------------------------------------------------------------
// Messages at their place

// The field of a dotted path with items ("accelerometer.bias_mg[2]"); the deepest
// one the tree has.
Field FieldAt(const cy::Document& document, const std::string& path) {
  Field field = document.Root();
  std::size_t start = 0;
  while (start < path.size()) {
    const std::size_t end = std::min(path.find_first_of(".[", start), path.size());
    if (end > start) field = field.Child(path.substr(start, end - start));
    start = end;
    while (start < path.size() && path[start] == '[') {
      const std::size_t close = path.find(']', start);
      const std::size_t index = std::stoul(path.substr(start + 1, close - start - 1));
      if (!field.node().IsSequence() || index >= field.node().size()) return field;
      field = field.Item(index);
      start = close + 1;
    }
    if (start < path.size() && path[start] == '.') ++start;
  }
  return field;
}

// Throws `error` again, at its key's place: the file's line and the value as
// written, or the typed setting that gave it.
[[noreturn]] void ThrowAtItsPlace(const KeyError& error, const cy::Document& document,
                                  const StudyPatch& typed, std::string_view source) {
  for (const Setting& s : typed) {
    if (error.path() == s.key || error.path().starts_with(s.key + "[")) {
      throw ConfigError(std::string(source) + ": override '" + s.origin +
                        "': " + error.what());
    }
  }
  const Field field = FieldAt(document, error.path());
  const bool here = field.path() == error.path() && field.present();
  switch (error.place()) {
    case KeyError::Place::kValue:
      if (here) field.FailValue(error.message());
      field.FailRaw(error.what());
    case KeyError::Place::kKey:
      if (field.path() == error.path()) field.FailAtKey(error.message());
      field.FailRaw(error.what());
    case KeyError::Place::kRaw:
      break;
  }
  field.FailRaw(error.message());
}

// The study of the tree `root`, checked.
StudyConfig ReadStudy(const YAML::Node& root, std::string_view source,
                      std::vector<Override> applied, const StudyPatch& settings) {
  StudyPatch typed;
  std::set<std::string> typed_paths;
  for (const Setting& s : settings) {
    Setting setting = s;
    if (setting.origin.empty()) setting.origin = SettingText(s);
    RefuseOverlap(applied, setting.key, source, setting.origin);
    applied.push_back(Override{setting.origin, setting.key});
    typed_paths.insert(setting.key);
    typed.push_back(std::move(setting));
  }
  const cy::Document document(std::string(source), root, applied);
  const Field top = document.Root();
  CheckKeys(top, StudyKeys(), typed_paths);
  CheckNoiseKeys(top);
  StudyKind kind = StudyKind::kMonteCarlo;
  StudyPatch patch;
  AppendSettings(top, StudyKeys(), kind, patch);
  std::erase_if(patch, [&](const Setting& s) { return typed_paths.contains(s.key); });
  patch.insert(patch.end(), typed.begin(), typed.end());
  StudyConfig study;
  try {
    Apply(study, patch);
    Validate(study);
  } catch (const KeyError& e) {
    ThrowAtItsPlace(e, document, typed, source);
  }
  return study;
}

// ---------------------------------------------------------------------------------
// Writing

// The section `schema` of `study` as a map; none when it holds nothing.
std::optional<YAML::Node> SectionNode(const StudyConfig& study,
                                      std::span<const KeySchema> schema) {
  YAML::Node map(YAML::NodeType::Map);
  for (const KeySchema& k : schema) {
    if (k.is_section()) {
      if (const auto child = SectionNode(study, k.children))
        map[std::string(k.name)] = *child;
    } else if (const KeyValue value = k.value.get(study)) {
      map[std::string(k.name)] = schema::ValueNode(*value);
    }
  }
  if (map.size() == 0) return std::nullopt;
  return map;
}

}  // namespace

namespace {

// `spec`, a position set file given relative to `folder`, as a path from the
// current folder; any other spec as it is.
std::string FromFolder(const std::string& spec, const std::filesystem::path& folder) {
  const std::filesystem::path path(spec);
  const bool csv = spec.size() > 4 && spec.ends_with(".csv");
  return csv && path.is_relative() ? (folder / path).lexically_normal().string() : spec;
}

// The file's `positions` (a set, or position_sets' list of sets) with its files'
// paths relative to `folder`, the study file's.
void ResolvePositionFiles(YAML::Node& root, const std::filesystem::path& folder) {
  if (folder.empty() || !root.IsMap() || !root["positions"]) return;
  YAML::Node positions = root["positions"];
  if (positions.IsScalar()) {
    positions = FromFolder(positions.Scalar(), folder);
  } else if (positions.IsSequence()) {
    for (YAML::Node item : positions) {
      if (item.IsScalar()) item = FromFolder(item.Scalar(), folder);
    }
  }
}

// The file's `log.motion` (a recorded motion's CSV) as a path from the current
// folder, when it is relative to `folder`, the study file's.
void ResolveMotionFile(YAML::Node& root, const std::filesystem::path& folder) {
  if (folder.empty() || !root.IsMap() || !root["log"] || !root["log"].IsMap()) return;
  YAML::Node motion = root["log"]["motion"];
  if (!motion || !motion.IsScalar()) return;
  const std::filesystem::path path(motion.Scalar());
  if (path.is_relative()) motion = (folder / path).lexically_normal().string();
}

StudyConfig ParseStudyFile(const std::string& yaml_text, std::string_view source,
                           const std::filesystem::path& folder,
                           const std::vector<std::string>& overrides,
                           const StudyPatch& settings) {
  YAML::Node root = ParseYaml(yaml_text, source);
  ResolvePositionFiles(root, folder);
  ResolveMotionFile(root, folder);
  std::vector<Override> applied;
  for (const std::string& text : overrides) ApplyOverride(root, text, source, applied);
  return ReadStudy(root, source, std::move(applied), settings);
}

}  // namespace

StudyConfig ParseStudyConfig(const std::string& yaml_text, std::string_view source,
                             const std::vector<std::string>& overrides,
                             const StudyPatch& settings) {
  YAML::Node root = ParseYaml(yaml_text, source);
  std::vector<Override> applied;
  for (const std::string& text : overrides) ApplyOverride(root, text, source, applied);
  return ReadStudy(root, source, std::move(applied), settings);
}

StudyConfig ReadStudyConfigTree(const YAML::Node& root, std::string_view source) {
  if (!root.IsMap()) {
    throw ConfigError(
        std::string(source) +
        ": expected a map of keys (study: ..., name: ...) at the top level");
  }
  return ReadStudy(root, source, {}, {});
}

StudyConfig LoadStudyConfig(const std::string& path,
                            const std::vector<std::string>& overrides,
                            const StudyPatch& settings) {
  const Activity activity("reading the study file '" + path + "'");
  return ParseStudyFile(ReadTextFile(path, "study file", kStudyFileLimits), path,
                        std::filesystem::path(path).parent_path(), overrides, settings);
}

std::string WriteStudyYaml(const StudyConfig& study, std::string_view comment) {
  YAML::Emitter out;
  out.SetSeqFormat(YAML::Flow);
  std::istringstream lines{std::string(comment)};
  std::string text;
  for (std::string line; std::getline(lines, line);) text += "# " + line + "\n";
  out << SectionNode(study, StudyKeys()).value_or(YAML::Node(YAML::NodeType::Map));
  return text + out.c_str() + "\n";
}

SettingValue ReadValueText(const std::string& key, const std::string& text,
                           StudyKind kind) {
  if (!FindValueKey(key)) throw KeyError(key, KeyError::Place::kRaw, NotAValueKey(key));
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw KeyError(key, KeyError::Place::kKey,
                   "value '" + text + "' is not valid YAML: " + e.msg);
  }
  return ReadValueNode(key, node, kind);
}

SettingValue ReadValueNode(const std::string& key, const YAML::Node& node,
                           StudyKind kind) {
  const std::optional<ValueKey> row = FindValueKey(key);
  if (!row) throw KeyError(key, KeyError::Place::kRaw, NotAValueKey(key));
  const cy::Document document("", node, {});
  const Field field(&document, node, key, YAML::Mark::null_mark(),
                    YAML::Mark::null_mark());
  try {
    return ReadValue(field, row->row->value, kind);
  } catch (const ConfigError& e) {
    throw KeyError(key, KeyError::Place::kRaw, e.what());
  }
}

}  // namespace mpcal::experiments
