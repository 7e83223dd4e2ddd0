// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/output/checkpoint_file.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "estimators/base/digest.h"
#include "estimators/base/json_reader.h"
#include "estimators/base/text_file.h"

namespace mpcal::experiments {
namespace {

using nlohmann::json;

constexpr char kFormat[] = "mpcal checkpoint";
constexpr int kFormatVersion = 3;
constexpr int kRelease01FormatVersion = 2;

RunningMoments MomentsFrom(const JsonReader& r, const json& j) {
  if (!j.is_array() || j.size() != 3) r.Fail("moments must be [count, mean, m2]");
  return {r.Count(j[0], "a moment count"), r.Finite(j[1], "a mean"),
          r.Finite(j[2], "a sum of squares")};
}

RunningMax MaxFrom(const JsonReader& r, const json& j) {
  if (!j.is_array() || j.size() != 2) r.Fail("a maximum must be [count, value]");
  const RunningMax m{r.Count(j[0], "a maximum's count"), r.Finite(j[1], "a maximum")};
  if (!RunningMax::Admits(m.count, m.value)) r.Fail("a maximum is not a magnitude's");
  return m;
}

QuantileSketch SketchFrom(const JsonReader& r, const json& j) {
  const json& exact = r.At(j, "exact");
  const json& bins = r.At(j, "bins");
  if (!exact.is_array() || !bins.is_array())
    r.Fail("a sketch needs exact and bins lists");
  std::vector<double> values;
  for (const json& v : exact) values.push_back(r.Finite(v, "a sketch's value"));
  std::vector<QuantileSketch::Bin> parts;
  for (const json& b : bins) {
    if (!b.is_array() || b.size() != 2) r.Fail("a sketch's bin must be [index, count]");
    parts.push_back({static_cast<std::int32_t>(r.Count(b[0], "a bin index",
                                                       QuantileSketch::kMinBinIndex,
                                                       QuantileSketch::kMaxBinIndex)),
                     r.Count(b[1], "a bin count")});
  }
  try {
    return QuantileSketch::FromParts(
        std::move(values), r.Count(r.At(j, "zeros"), "zeros"), std::move(parts));
  } catch (const std::invalid_argument& e) {
    r.Fail(e.what());
  }
}

// The accumulator's field list (accumulator.h) as JSON: a state is an object of its
// fields by name, an array or a list of cells a list, a count an integer, moments
// [count, mean, m2], a maximum [count, value], a sketch {"exact": [...], "zeros": n,
// "bins": [[index, count],
// ...]}. Every field is written; reading wants every one (a field the list does not
// name is ignored, as the checksum already vouches for the text).
class StateJson {
 public:
  static json Write(std::int64_t n) { return n; }
  static json Write(const RunningMoments& m) { return {m.count, m.mean, m.m2}; }
  static json Write(const RunningMax& m) { return {m.count, m.value}; }
  static json Write(const QuantileSketch& q) {
    json bins = json::array();
    for (const QuantileSketch::Bin& b : q.bins()) bins.push_back({b.index, b.count});
    return {{"exact", q.exact_values()}, {"zeros", q.zero_count()}, {"bins", bins}};
  }
  template <class T, std::size_t N>
  static json Write(const std::array<T, N>& fields) {
    json list = json::array();
    for (const T& f : fields) list.push_back(Write(f));
    return list;
  }
  template <HasFieldList T>
  static json Write(const std::vector<T>& cells) {
    json list = json::array();
    for (const T& c : cells) list.push_back(Write(c));
    return list;
  }
  template <HasFieldList T>
  static json Write(const T& state) {
    json object = json::object();
    const auto field = [&object](const char* name, const auto& f) {
      object[name] = Write(f);
    };
    T::VisitFields(field, state);
    return object;
  }

  explicit StateJson(const JsonReader& r) : r_(r) {}

  void Read(const json& j, const char* name, std::int64_t& n) const {
    n = r_.Count(j, name);
  }
  void Read(const json& j, const char*, RunningMoments& m) const {
    m = MomentsFrom(r_, j);
  }
  void Read(const json& j, const char*, RunningMax& m) const { m = MaxFrom(r_, j); }
  void Read(const json& j, const char*, QuantileSketch& q) const {
    q = SketchFrom(r_, j);
  }
  template <class T, std::size_t N>
  void Read(const json& j, const char* name, std::array<T, N>& fields) const {
    if (!j.is_array() || j.size() != N) {
      r_.Fail(std::string(name) + " must be a list of " + std::to_string(N));
    }
    for (std::size_t k = 0; k < N; ++k) Read(j[k], name, fields[k]);
  }
  template <HasFieldList T>
  void Read(const json& j, const char* name, std::vector<T>& cells) const {
    if (!j.is_array()) r_.Fail(std::string(name) + " must be a list");
    cells.resize(j.size());
    for (std::size_t k = 0; k < j.size(); ++k) Read(j[k], name, cells[k]);
  }
  template <HasFieldList T>
  void Read(const json& j, const char* name, T& state) const {
    if (!j.is_object()) r_.Fail(std::string(name) + " must be an object");
    const auto field = [&](const char* key, auto& f) { Read(r_.At(j, key), key, f); };
    T::VisitFields(field, state);
  }

 private:
  const JsonReader& r_;
};

// The points of release 0.1's checkpoints (format_version 2), as that release read
// them: a key per part, written only when the part held something. Frozen: a field
// added since is never read here, it stays empty.
namespace release_0_1 {

template <std::size_t N>
std::array<std::int64_t, N> CountsFrom(const JsonReader& r, const json& j,
                                       const char* what) {
  if (!j.is_array() || j.size() != N) {
    r.Fail(std::string(what) + " must have " + std::to_string(N) + " entries");
  }
  std::array<std::int64_t, N> counts{};
  for (std::size_t k = 0; k < N; ++k) counts[k] = r.Count(j[k], what);
  return counts;
}

template <std::size_t N>
std::array<QuantileSketch, N> SketchesFrom(const JsonReader& r, const json& j) {
  if (!j.is_array() || j.size() != N) {
    r.Fail("a sensor needs " + std::to_string(N) + " sketches");
  }
  std::array<QuantileSketch, N> out;
  for (std::size_t k = 0; k < N; ++k) out[k] = SketchFrom(r, j[k]);
  return out;
}

// The sketches and the within-spec counts: absent in a checkpoint written before
// they existed (its quantiles are then not reported).
void SketchesFrom(const JsonReader& r, const json& j, SensorAccumulator& a) {
  if (j.contains("abs_error")) {
    a.abs_error = SketchesFrom<estimators::kNumParams>(r, j.at("abs_error"));
  }
  if (j.contains("frame_rotation_abs_error")) {
    a.frame_rotation_abs_error = SketchesFrom<3>(r, j.at("frame_rotation_abs_error"));
  }
  if (j.contains("within_spec")) {
    a.within_spec =
        CountsFrom<estimators::kNumParams>(r, j.at("within_spec"), "a within-spec count");
    a.all_within_spec = r.Count(r.At(j, "all_within_spec"), "all_within_spec");
  }
}

std::vector<MagnitudeStatistics> NavigationFrom(const JsonReader& r, const json& point) {
  std::vector<MagnitudeStatistics> cells;
  if (!point.contains("navigation")) return cells;
  const json& j = point.at("navigation");
  if (!j.is_array()) r.Fail("navigation must be a list of cells");
  for (const json& c : j) {
    if (!c.is_array() || c.size() != 3) {
      r.Fail("a navigation cell is [moments, squared moments, sketch]");
    }
    cells.push_back({MomentsFrom(r, c[0]), MomentsFrom(r, c[1]), SketchFrom(r, c[2])});
  }
  return cells;
}

SensorAccumulator SensorFrom(const JsonReader& r, const json& j) {
  SensorAccumulator a;
  const json& error = r.At(j, "error");
  const json& squared = r.At(j, "squared_error");
  if (!error.is_array() || !squared.is_array() || error.size() != a.error.size() ||
      squared.size() != a.error.size()) {
    r.Fail("a sensor needs 9 error and 9 squared-error moments");
  }
  for (std::size_t k = 0; k < a.error.size(); ++k) {
    a.error[k] = MomentsFrom(r, error[k]);
    a.squared_error[k] = MomentsFrom(r, squared[k]);
  }
  a.status_count =
      CountsFrom<estimators::kNumStatuses>(r, r.At(j, "status_count"), "a status count");
  a.iteration_count = CountsFrom<SensorAccumulator::kMaxIterationsTracked>(
      r, r.At(j, "iteration_count"), "an iteration count");
  SketchesFrom(r, j, a);
  if (!j.contains("frame_rotation_error") &&
      !j.contains("frame_rotation_squared_error")) {
    return a;
  }
  const json& rotation = r.At(j, "frame_rotation_error");
  const json& rotation_squared = r.At(j, "frame_rotation_squared_error");
  if (!rotation.is_array() || !rotation_squared.is_array() || rotation.size() != 3 ||
      rotation_squared.size() != 3) {
    r.Fail("a sensor's frame rotation needs 3 error and 3 squared-error moments");
  }
  for (std::size_t k = 0; k < 3; ++k) {
    a.frame_rotation_error[k] = MomentsFrom(r, rotation[k]);
    a.frame_rotation_squared_error[k] = MomentsFrom(r, rotation_squared[k]);
  }
  return a;
}

StudyAccumulator PointFrom(const JsonReader& r, const json& point) {
  StudyAccumulator a;
  a.trials = r.Count(r.At(point, "trials"), "trials");
  const json& sensors = r.At(point, "sensors");
  if (!sensors.is_array() || sensors.size() != a.sensors.size()) {
    r.Fail("a point needs " + std::to_string(a.sensors.size()) + " sensors");
  }
  for (std::size_t s = 0; s < a.sensors.size(); ++s) {
    a.sensors[s] = SensorFrom(r, sensors[s]);
  }
  a.navigation = NavigationFrom(r, point);
  return a;
}

}  // namespace release_0_1

json Payload(const Checkpoint& c) {
  json points = json::array();
  for (const StudyAccumulator& a : c.state.points) points.push_back(StateJson::Write(a));
  return {{"fingerprint", FingerprintJson(c.fingerprint)},
          {"next_block", c.state.next_block},
          {"points", points},
          {"trials_csv_bytes", c.trials_csv_bytes},
          {"trials_csv_sha256", c.trials_csv_sha256},
          {"invocations", c.invocations},
          {"wall_seconds", c.wall_seconds}};
}

// The accumulator of a point, in the file's format version; its counts checked to
// agree with each other (AccumulatorInconsistency).
StudyAccumulator PointFrom(const JsonReader& r, const json& point, std::int64_t version,
                           std::size_t index) {
  StudyAccumulator a;
  if (version == kFormatVersion) {
    StateJson(r).Read(point, "a point", a);
  } else {
    a = release_0_1::PointFrom(r, point);
  }
  if (const auto why = AccumulatorInconsistency(a)) {
    r.Fail("point " + std::to_string(index) + ": " + *why);
  }
  return a;
}

Checkpoint FromPayload(const JsonReader& r, const json& p, std::int64_t version) {
  Checkpoint c;
  c.fingerprint = FingerprintFromJson(r, r.At(p, "fingerprint"));
  c.state.next_block = r.Count(r.At(p, "next_block"), "next_block");
  const json& points = r.At(p, "points");
  if (!points.is_array() || points.empty()) r.Fail("points must be a non-empty list");
  for (std::size_t k = 0; k < points.size(); ++k) {
    c.state.points.push_back(PointFrom(r, points[k], version, k));
  }
  c.trials_csv_bytes = r.Count(r.At(p, "trials_csv_bytes"), "trials_csv_bytes", -1);
  c.trials_csv_sha256 = r.Text(r.At(p, "trials_csv_sha256"), "trials_csv_sha256");
  c.invocations = static_cast<int>(
      r.Count(r.At(p, "invocations"), "invocations", 1, std::numeric_limits<int>::max()));
  c.wall_seconds = r.Finite(r.At(p, "wall_seconds"), "wall_seconds");
  return c;
}

}  // namespace

json FingerprintJson(const RunFingerprint& f) {
  json inputs = json::array();
  for (const auto& [path, digest] : f.inputs) inputs.push_back({path, digest});
  return {{"study_yaml", f.study_yaml},
          {"block_size", f.block_size},
          {"version", f.version},
          {"revision", f.revision},
          {"inputs", inputs}};
}

RunFingerprint FingerprintFromJson(const JsonReader& r, const json& j) {
  RunFingerprint f;
  f.study_yaml = r.Text(r.At(j, "study_yaml"), "study_yaml");
  f.block_size = r.Count(r.At(j, "block_size"), "block_size", 1);
  f.version = r.Text(r.At(j, "version"), "version");
  f.revision = r.Text(r.At(j, "revision"), "revision");
  const json& inputs = r.At(j, "inputs");
  if (!inputs.is_array()) r.Fail("inputs must be a list");
  for (const json& i : inputs) {
    if (!i.is_array() || i.size() != 2) r.Fail("an input must be [path, sha256]");
    f.inputs.emplace_back(r.Text(i[0], "an input path"), r.Text(i[1], "a digest"));
  }
  return f;
}

std::string CheckpointJson(const Checkpoint& checkpoint) {
  const json payload = Payload(checkpoint);
  const json file = {{"format", kFormat},
                     {"format_version", kFormatVersion},
                     {"payload_sha256", Sha256Hex(payload.dump())},
                     {"payload", payload}};
  return file.dump(1) + "\n";
}

void WriteCheckpoint(const std::filesystem::path& path, const Checkpoint& checkpoint) {
  WriteFileAtomically(path, CheckpointJson(checkpoint));
}

Checkpoint ParseCheckpoint(const std::string& text, const std::string& source) {
  const JsonReader r{"checkpoint '" + source + "'", " (remove it to start afresh)"};
  // The JSON parser stops at a NUL byte: what follows would pass unseen.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    r.Fail("a NUL byte at offset " + std::to_string(nul) + " (padded or damaged?)");
  }
  json file;
  try {
    file = json::parse(text);
  } catch (const json::exception& e) {
    r.Fail(std::string("not JSON (truncated?): ") + e.what());
  }
  if (!file.is_object() || !file.contains("format") || file.at("format") != kFormat) {
    r.Fail("not an mpcal checkpoint");
  }
  const std::int64_t version = r.Count(r.At(file, "format_version"), "format_version");
  if (version != kFormatVersion && version != kRelease01FormatVersion) {
    r.Fail("format_version must be " + std::to_string(kFormatVersion) + " (or " +
           std::to_string(kRelease01FormatVersion) + ", release 0.1's)");
  }
  const json& payload = r.At(file, "payload");
  if (r.Text(r.At(file, "payload_sha256"), "payload_sha256") !=
      Sha256Hex(payload.dump())) {
    r.Fail("its checksum does not match its content (edited or damaged)");
  }
  return FromPayload(r, payload, version);
}

Checkpoint ReadCheckpoint(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) {
    throw ConfigError("no checkpoint '" + path.string() + "' to resume from");
  }
  // mpcal writes it as one line of JSON: a few KB a point, a few MB with large
  // quantile histograms.
  constexpr TextLimits kLimits{.max_bytes = std::uintmax_t{1} << 30,
                               .max_lines = std::uintmax_t{1} << 30,
                               .max_line_bytes = std::size_t{1} << 30,
                               .lines_advice = {}};
  return ParseCheckpoint(ReadTextFile(path, "checkpoint", kLimits), path.string());
}

}  // namespace mpcal::experiments
