#include "experiments/config/study_config.h"

#include <algorithm>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "estimators/base/activity.h"
#include "estimators/base/digest.h"
#include "experiments/config/config_yaml.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/sensor_config.h"
#include "experiments/config/study_schema.h"
#include "experiments/config/sweep_config.h"

namespace mpcal::experiments {
namespace {

namespace cy = config_yaml;
using cy::Choice;
using cy::Field;
using cy::NumberRule;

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

constexpr NumberRule kPositive{[](double x) { return x > 0.0; }, "must be > 0"};
constexpr NumberRule kNonNegative{[](double x) { return x >= 0.0; }, "must be >= 0"};
constexpr NumberRule kFraction{[](double x) { return x >= 0.0 && x <= 1.0; },
                               "must be in [0, 1]"};

// The random key is {seed, trial}, 32 bits each (sim/normal.h, MakeRandomKey): the
// seed and every trial index 0 .. trials-1 must fit.
constexpr std::int64_t kMaxSeed = (std::int64_t{1} << 32) - 1;
constexpr std::int64_t kMaxTrials = std::int64_t{1} << 32;
constexpr std::int64_t kMaxInt = std::numeric_limits<int>::max();

// The variant of `kind`, default-constructed: its readers fill it.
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

// The output folder's name: no separators, not "." or "..".
std::string ReadName(const Field& field) {
  const std::string name = cy::ReadString(field);
  const bool charset_ok =
      !name.empty() && name.find_first_not_of(
                           "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmn"
                           "opqrstuvwxyz0123456789_.-") == std::string::npos;
  if (!charset_ok || name.find_first_not_of('.') == std::string::npos) {
    field.FailValue(
        "must match [A-Za-z0-9_.-]+ and not be '.' or '..' (it names the "
        "output folder)");
  }
  return name;
}

// The directions of a list of [x, y, z]; the message placed at the first item that
// is rejected on its own, when there is one.
sim::PositionSet ReadPositionList(const Field& field) {
  std::vector<Eigen::Vector3d> directions;
  for (std::size_t i = 0; i < field.node().size(); ++i) {
    directions.push_back(cy::ReadVector3(field.Item(i), cy::kAnyFinite));
  }
  try {
    return sim::MakePositionSet(directions);
  } catch (const std::invalid_argument& e) {
    for (std::size_t i = 0; i < directions.size(); ++i) {
      try {
        sim::MakePositionSet(std::vector<Eigen::Vector3d>{directions[i]});
      } catch (const std::invalid_argument&) {
        field.Item(i).FailValue(std::string("is rejected: ") + e.what());
      }
    }
    field.Fail(e.what());
  }
}

// Records a file the study reads, with the digest of its content.
void RecordInput(const std::string& path, StudyConfig& config) {
  for (const auto& input : config.inputs) {
    if (input.first == path) return;
  }
  config.inputs.emplace_back(path, FileSha256Hex(path));
}

// A named set (sim::MakePositionSet; a PATH.csv is recorded as an input) or a list
// of [x, y, z] unit vectors.
sim::PositionSet ReadPositions(const Field& field, StudyConfig& config) {
  if (field.present() && field.node().IsScalar()) {
    const std::string spec = field.node().Scalar();
    const Activity activity("making the position set '" + spec + "' (key " +
                            field.path() + ")");
    try {
      sim::PositionSet set = sim::MakePositionSet(spec);
      if (spec.ends_with(".csv")) RecordInput(spec, config);
      return set;
    } catch (const std::invalid_argument& e) {
      field.FailValue(std::string("is not a position set: ") + e.what());
    }
  }
  if (!field.present() || !field.node().IsSequence()) {
    field.Fail("value '" + field.ValueText() +
               "': expected a set name (e.g. cube26) or a list of [x, y, z]");
  }
  return ReadPositionList(field);
}

// The sweep's default grid: octaves from 16 to 20000 through 500, 4100 (the
// paper's size) and 7000 (where the paper sees no further improvement).
constexpr int kDefaultSweep[] = {16,   32,   64,   128,  256,   500,
                                 1000, 2000, 4100, 7000, 10000, 20000};
constexpr int kDefaultTrialsAt[] = {500, 7000};

// A list of increasing integers >= 1 (empty only where allow_empty).
std::vector<int> ReadSizeList(const Field& field, bool allow_empty = false) {
  if (!field.node().IsSequence() || (field.node().size() == 0 && !allow_empty)) {
    field.Fail("value '" + field.ValueText() + "': expected a list of integers >= 1");
  }
  std::vector<int> sizes;
  for (std::size_t i = 0; i < field.node().size(); ++i) {
    sizes.push_back(static_cast<int>(cy::ReadInteger(field.Item(i), 1, kMaxInt)));
    if (i > 0 && sizes[i] <= sizes[i - 1])
      field.Item(i).FailValue("must exceed the one before");
  }
  return sizes;
}

// sample_size_sweep: the grid (default kDefaultSweep) and the sizes written to
// trials.csv, members of it (default: those of kDefaultTrialsAt in the grid).
SampleSizeSweepStudy ReadSampleSizeGrid(const Field& n, const Field& at) {
  SampleSizeSweepStudy sweep;
  sweep.samples_per_position =
      n.present() ? ReadSizeList(n)
                  : std::vector<int>(std::begin(kDefaultSweep), std::end(kDefaultSweep));
  const std::vector<int>& grid = sweep.samples_per_position;
  const auto in_grid = [&](int size) {
    return std::find(grid.begin(), grid.end(), size) != grid.end();
  };
  if (!at.present()) {
    std::copy_if(std::begin(kDefaultTrialsAt), std::end(kDefaultTrialsAt),
                 std::back_inserter(sweep.trials_at_samples_per_position), in_grid);
    return sweep;
  }
  sweep.trials_at_samples_per_position = ReadSizeList(at, /*allow_empty=*/true);
  for (std::size_t i = 0; i < sweep.trials_at_samples_per_position.size(); ++i) {
    if (!in_grid(sweep.trials_at_samples_per_position[i])) {
      at.Item(i).FailValue("is not one of samples_per_position");
    }
  }
  return sweep;
}

// Whether every position set of the study gives its positions' own sample counts
// (a PATH.csv with the samples column).
bool EverySetCounted(const StudyConfig& config) {
  if (const auto* sets = std::get_if<PositionSetsStudy>(&config.variant)) {
    return std::all_of(sets->sets.begin(), sets->sets.end(),
                       [](const sim::PositionSet& s) { return !s.samples.empty(); });
  }
  return !config.positions.samples.empty();
}

// samples_per_position: an integer, or for sample_size_sweep a list with
// trials_at_samples_per_position; the design point is the grid's first size. It is
// the count of the positions of every set without a samples column: not needed, and
// refused (it would be ignored), when every set has one; a sweep sets every
// position's count, so its positions cannot have the column.
void ReadSampleSizes(const Field& root, StudyConfig& config) {
  const Field n = root.Child("samples_per_position");
  const Field at = root.Child("trials_at_samples_per_position");
  auto* sweep = std::get_if<SampleSizeSweepStudy>(&config.variant);
  const bool counted = EverySetCounted(config);
  if (sweep == nullptr) {
    if (at.present()) at.FailAtKey("is for study: sample_size_sweep only");
    if (!n.present() && counted) return;  // samples_per_position stays 0
    if (!n.present()) n.FailRaw("key 'samples_per_position': missing (required)");
    if (n.node().IsSequence()) n.Fail("a list of sizes is for study: sample_size_sweep");
    if (counted) {
      const bool sets = std::holds_alternative<PositionSetsStudy>(config.variant);
      n.FailAtKey("would be ignored: " +
                  (sets ? std::string("every set of positions")
                        : "the positions file '" + config.positions.name + "'") +
                  " gives each position's count (column samples); give one or the other");
    }
    config.samples_per_position = static_cast<int>(cy::ReadInteger(n, 1, kMaxInt));
    return;
  }
  if (counted) {
    root.Child("positions")
        .FailValue(
            "gives each position's count (column samples), but sample_size_sweep sets "
            "every count from samples_per_position: use a file without that column");
  }
  *sweep = ReadSampleSizeGrid(n, at);
  config.samples_per_position = sweep->samples_per_position.front();
}

// positions: one set, or for position_sets a list of sets (names, fibonacci:N,
// cap:N:DEG, random:N, PATH.csv); total_samples (position_sets only) gives every set
// the same measuring time. The design point is the first set.
void ReadStudyPositions(const Field& root, StudyConfig& config) {
  const Field f = root.Child("positions");
  const Field total = root.Child("total_samples");
  auto* sets = std::get_if<PositionSetsStudy>(&config.variant);
  if (sets == nullptr) {
    if (total.present()) total.FailAtKey("is for study: position_sets only");
    config.positions = ReadPositions(f, config);
    return;
  }
  if (!f.present() || !f.node().IsSequence() || f.node().size() == 0) {
    f.Fail("value '" + f.ValueText() +
           "': position_sets needs a list of sets, e.g. [cube26, cube14, fibonacci:14]");
  }
  for (std::size_t i = 0; i < f.node().size(); ++i) {
    const Field item = f.Item(i);
    if (!item.node().IsScalar()) {
      item.Fail("value '" + item.ValueText() + "': expected a set name or PATH.csv");
    }
    sets->sets.push_back(ReadPositions(item, config));
  }
  config.positions = sets->sets.front();
  if (!total.present()) return;
  for (const sim::PositionSet& set : sets->sets) {
    if (set.samples.empty()) continue;
    total.FailAtKey("cannot be combined with a set that gives each position's count: '" +
                    set.name + "' has the column samples");
  }
  sets->total_samples = cy::ReadInteger(total, 1, kMaxInt);
}

// The study's own keys, then the sensor sections, in the order of the file's schema.
// The gyroscope by integration integrates a whole log's samples, of the poses the
// accelerometer calibrates by MPM: one design point (monte_carlo), raw noise, an MPM
// accelerometer, the paper's diagonal weight and the ideal rig (no rig in a log).
void CheckIntegration(const Field& root, const StudyConfig& config) {
  const auto gyroscope =
      std::find_if(config.sensors.begin(), config.sensors.end(),
                   [](const SensorStudyConfig& s) { return s.integration; });
  if (gyroscope == config.sensors.end()) return;
  const Field method = root.Child("gyroscope").Child("method");
  const auto accelerometer = std::find_if(
      config.sensors.begin(), config.sensors.end(), [](const SensorStudyConfig& s) {
        return s.kind == sim::SensorKind::kAccelerometer;
      });
  if (config.kind() != StudyKind::kMonteCarlo) {
    method.FailValue("is for study: monte_carlo only (one design: its log's motion)");
  }
  if (config.noise_generation != sim::NoiseGeneration::kRaw) {
    method.FailValue("needs noise_generation: raw (it integrates the samples)");
  }
  if (accelerometer == config.sensors.end() ||
      accelerometer->method != estimators::Method::kNorm) {
    method.FailValue(
        "needs an accelerometer section with method: mpm (its calibrated gravity "
        "directions are the reference)");
  }
  if (gyroscope->weighting != Weighting::kDiagonal) {
    method.FailValue("has no weighting: full");
  }
  if (root.Child("gyroscope").Child("rig").present() ||
      root.Child("accelerometer").Child("rig").present()) {
    method.FailValue("takes the ideal rig: a log has no rig section");
  }
}

// The integration method draws its whole log from one truth (its design's motion
// and bound are made once): a population is for the other methods.
void CheckPopulation(const Field& root, const StudyConfig& config) {
  for (const SensorStudyConfig& s : config.sensors) {
    if (s.drawn() && s.integration) {
      root.Child("gyroscope")
          .Child("population_sd")
          .FailAtKey("is not for method: integration (one truth per design)");
    }
  }
}

// The navigation error needs both sensors' residuals in the same frame: an
// accelerometer and a gyroscope, neither by integration (its frame rotation is a
// twelfth parameter the budget does not take).
void CheckNavigation(const Field& root, const StudyConfig& config) {
  if (!config.navigation) return;
  const Field section = root.Child("navigation");
  if (config.kind() != StudyKind::kMonteCarlo) {
    section.FailAtKey("is for study: monte_carlo only (one design point)");
  }
  if (config.sensors.size() != 2) {
    section.FailAtKey("needs both an accelerometer and a gyroscope section");
  }
  if (config.sensors[1].integration) {
    section.FailAtKey("is not for the gyroscope's method: integration");
  }
}

StudyConfig ReadStudy(const Field& root) {
  StudyConfig config;
  config.variant =
      EmptyVariant(cy::ReadChoice<StudyKind>(root.Child("study"), kStudyKinds));
  config.name = ReadName(root.Child("name"));
  config.trials = cy::ReadInteger(root.Child("trials"), 1, kMaxTrials);
  config.seed =
      static_cast<std::uint64_t>(cy::ReadInteger(root.Child("seed"), 0, kMaxSeed));
  config.noise_generation = cy::ReadChoice<sim::NoiseGeneration>(
      root.Child("noise_generation"), kNoiseGenerations);
  ReadStudyPositions(root, config);
  ReadSampleSizes(root, config);
  config.sample_rate_hz = cy::ReadNumber(root.Child("sample_rate_hz"), kPositive);
  const Field transition = root.Child("transition_s");
  if (transition.present()) {
    config.transition_s = cy::ReadNumber(transition, kNonNegative);
  }
  const Field write_trials = root.Child("write_trials");
  config.write_trials = write_trials.present() && cy::ReadBool(write_trials);
  const Field allow_unidentifiable = root.Child("allow_unidentifiable");
  config.allow_unidentifiable =
      allow_unidentifiable.present() && cy::ReadBool(allow_unidentifiable);
  const Field max_failures = root.Child("max_failure_fraction");
  if (max_failures.present()) {
    config.max_failure_fraction = cy::ReadNumber(max_failures, kFraction);
  }
  ReadSweep(root, config);
  config.log = ReadLogSettings(root);
  config.sensors = ReadSensors(root, {config.sample_rate_hz, config.noise_generation});
  CheckIntegration(root, config);
  CheckPopulation(root, config);
  config.navigation = ReadNavigationSettings(root);
  CheckNavigation(root, config);
  return config;
}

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

YAML::Node ParseYaml(const std::string& yaml_text, std::string_view source) {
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

}  // namespace

std::string_view MethodLabelOf(const SensorStudyConfig& sensor) {
  return sensor.integration ? "integration" : MethodLabel(sensor.kind, sensor.method);
}

std::string_view StudyKindName(StudyKind kind) {
  for (const Choice<StudyKind>& c : kStudyKinds) {
    if (c.value == kind) return c.name;
  }
  return "unknown";
}

StudyConfig ParseStudyConfig(const std::string& yaml_text, std::string_view source,
                             const std::vector<std::string>& overrides) {
  YAML::Node root = ParseYaml(yaml_text, source);
  std::vector<cy::Override> applied =
      cy::ApplyOverrides(root, overrides, StudyKeys(), source);
  const cy::Document document(std::string(source), root, std::move(applied));
  const Field top = document.Root();
  cy::CheckKeys(top, StudyKeys());
  StudyConfig config = ReadStudy(top);
  config.source = std::string(source);
  config.resolved_yaml = YAML::Dump(root);
  if (auto* sweep = std::get_if<ParameterSweepStudy>(&config.variant)) {
    sweep->point_yaml = SweepPointYaml(root);
    // Every point valid before any trial runs; the files they read are the study's.
    for (const SweepPoint& point : ParameterSweepPoints(config)) {
      for (const auto& [path, digest] : point.config.inputs) RecordInput(path, config);
    }
  }
  return config;
}

std::uint64_t PointSeed(std::uint64_t seed, std::size_t point) {
  return (seed + static_cast<std::uint64_t>(point) * 0x9E3779B9u) & 0xFFFFFFFFu;
}

StudyConfig LoadStudyConfig(const std::string& path,
                            const std::vector<std::string>& overrides) {
  const Activity activity("reading the study file '" + path + "'");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the study file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(path + ": cannot read the study file");
  return ParseStudyConfig(text.str(), path, overrides);
}

}  // namespace mpcal::experiments
