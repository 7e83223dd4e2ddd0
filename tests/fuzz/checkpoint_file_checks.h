// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What checkpoint_file_fuzz does with one input, shared with the test that replays its
// corpus and regressions (tests/experiments/output/checkpoint_file_fuzz_inputs_test.cc),
// so both run the same code on the same bytes.
//
// A mutated file almost never carries its payload's checksum, and the reader stops
// there; so each input is read as it is and, when it is a JSON object with a payload,
// once more with the checksum that payload has (WithMatchingChecksum), which takes
// the mutations on to the checks of every field. A checkpoint the reader returns must
// keep the promises of checkpoint_file.h and engine/checkpoint.h (CheckpointProblem).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "estimators/base/config_error.h"
#include "estimators/base/digest.h"
#include "experiments/engine/checkpoint.h"
#include "experiments/output/checkpoint_file.h"

namespace mpcal::experiments::fuzzing {

// `text` with "payload_sha256" set to its payload's digest; none when `text` is not a
// JSON object with a "payload".
inline std::optional<std::string> WithMatchingChecksum(const std::string& text) {
  nlohmann::json file = nlohmann::json::parse(text, nullptr, false);
  if (!file.is_object() || !file.contains("payload")) return std::nullopt;
  file["payload_sha256"] = Sha256Hex(file["payload"].dump());
  return file.dump(1);
}

// "" when the counts of one sensor agree with the point's trials: ok + failed fits
// are the trials or none, the iteration histogram and every moment count the
// converged fits, and every count is >= 0 (summed with an overflow check).
inline std::string SensorProblem(const SensorAccumulator& s, std::int64_t trials) {
  std::int64_t fits = 0, iterations = 0;
  for (const std::int64_t n : s.status_count) {
    if (n < 0) return "a negative status count";
    if (__builtin_add_overflow(fits, n, &fits)) return "status counts that overflow";
  }
  for (const std::int64_t n : s.iteration_count) {
    if (n < 0) return "a negative iteration count";
    if (__builtin_add_overflow(iterations, n, &iterations)) {
      return "iteration counts that overflow";
    }
  }
  const std::int64_t converged = s.ok();
  if (fits != trials && fits != 0) return "fits that are not the point's trials";
  if (iterations != converged) return "an iteration histogram of other fits";
  for (std::size_t k = 0; k < s.error.size(); ++k) {
    for (const RunningMoments& m : {s.error[k], s.squared_error[k]}) {
      if (m.count != converged) return "moments of other fits than the converged";
      if (!std::isfinite(m.mean) || !std::isfinite(m.m2)) return "a moment not finite";
    }
    if (!s.abs_error[k].empty() && s.abs_error[k].count() != converged) {
      return "a sketch of other fits than the converged";
    }
    if (s.within_spec[k] < 0 || s.within_spec[k] > converged) {
      return "a within-spec count outside [0, converged]";
    }
  }
  return "";
}

// True when every field the reader took is the file's value (`read` is the
// checkpoint written back; fields of `file` it does not know are not compared):
// integers digit for digit, other numbers as doubles, strings and lists alike.
inline bool SaysWhatTheFileSays(const nlohmann::json& file, const nlohmann::json& read) {
  if (read.is_object()) {
    if (!file.is_object()) return false;
    for (const auto& [key, value] : read.items()) {
      if (!file.contains(key) || !SaysWhatTheFileSays(file.at(key), value)) return false;
    }
    return true;
  }
  if (read.is_array()) {
    if (!file.is_array() || file.size() != read.size()) return false;
    for (std::size_t k = 0; k < read.size(); ++k) {
      if (!SaysWhatTheFileSays(file[k], read[k])) return false;
    }
    return true;
  }
  if (read.is_number_integer())
    return file.is_number_integer() && file.dump() == read.dump();
  if (read.is_number())
    return file.is_number() && file.get<double>() == read.get<double>();
  return file == read;
}

// A sensor with nothing in it, as this version writes it.
inline nlohmann::json EmptySensorJson() {
  Checkpoint empty;
  empty.fingerprint.block_size = 1;
  empty.state.points.resize(1);
  empty.invocations = 1;
  return nlohmann::json::parse(
      CheckpointJson(empty))["payload"]["points"][0]["sensors"][0];
}

// Whether release 0.1's reader takes `key` from `sensor`, a sensor of a file in its
// format: a key it knew, when the file has it (all_within_spec only beside
// within_spec, as that release wrote them). A key it did not know (one added since,
// such as abs_error_max) is ignored there, as every unknown field is.
inline bool Release01Reads(const nlohmann::json& sensor, const std::string& key) {
  static const char* const kKnown[] = {"error",
                                       "squared_error",
                                       "status_count",
                                       "iteration_count",
                                       "frame_rotation_error",
                                       "frame_rotation_squared_error",
                                       "abs_error",
                                       "frame_rotation_abs_error",
                                       "within_spec",
                                       "all_within_spec"};
  const bool known =
      std::find(std::begin(kKnown), std::end(kKnown), key) != std::end(kKnown);
  return known && sensor.contains(key) &&
         (key != "all_within_spec" || sensor.contains("within_spec"));
}

// `read`, a payload written back in this version, made release 0.1's layout for
// comparing with `file`, a payload of that release (format_version 2) the reader
// accepted: a navigation cell as [moments, squared, sketch], and of each sensor only
// the keys that release's reader takes from the file (it wrote a part only when the
// part held something, and knew fewer). "" when every key left out holds what an
// empty part does, as the reader must leave a part it does not take; else that key.
inline std::string ToRelease01Layout(const nlohmann::json& file, nlohmann::json& read) {
  const nlohmann::json empty = EmptySensorJson();
  for (std::size_t p = 0; p < read.at("points").size(); ++p) {
    nlohmann::json& point = read["points"][p];
    const nlohmann::json& file_point = file.at("points").at(p);
    nlohmann::json cells = nlohmann::json::array();
    for (const nlohmann::json& c : point.at("navigation")) {
      cells.push_back({c.at("moments"), c.at("squared"), c.at("sketch")});
    }
    point["navigation"] = cells;
    if (!file_point.contains("navigation")) {
      if (!cells.empty()) return "navigation";
      point.erase("navigation");
    }
    for (std::size_t s = 0; s < point.at("sensors").size(); ++s) {
      nlohmann::json& sensor = point["sensors"][s];
      const nlohmann::json& file_sensor = file_point.at("sensors").at(s);
      for (auto it = sensor.begin(); it != sensor.end();) {
        if (Release01Reads(file_sensor, it.key())) {
          ++it;
        } else if (*it == empty.at(it.key())) {
          it = sensor.erase(it);
        } else {
          return it.key();
        }
      }
    }
  }
  return "";
}

// "" when `checkpoint`, read from `text`, keeps the promises; else the broken one.
inline std::string CheckpointProblem(const Checkpoint& checkpoint,
                                     const std::string& text) {
  if (checkpoint.fingerprint.block_size < 1) return "a block size < 1";
  if (checkpoint.state.next_block < 0) return "a negative next block";
  if (checkpoint.state.points.empty()) return "no points";
  for (const StudyAccumulator& point : checkpoint.state.points) {
    if (point.trials < 0) return "a negative trial count";
    for (const SensorAccumulator& s : point.sensors) {
      if (const std::string problem = SensorProblem(s, point.trials); !problem.empty()) {
        return problem;
      }
    }
    for (const MagnitudeStatistics& c : point.navigation) {
      if (c.moments.count > point.trials || c.sketch.count() != c.moments.count) {
        return "a navigation cell of other trials";
      }
    }
  }
  if (checkpoint.trials_csv_bytes < -1) return "a trials.csv length < -1";
  if (checkpoint.invocations < 1) return "fewer than one invocation";
  if (!std::isfinite(checkpoint.wall_seconds)) return "a wall time not finite";
  const std::string written = CheckpointJson(checkpoint);
  nlohmann::json read = nlohmann::json::parse(written)["payload"];
  const nlohmann::json file = nlohmann::json::parse(text);
  if (file.at("format_version") == 2) {
    if (const std::string key = ToRelease01Layout(file.at("payload"), read);
        !key.empty()) {
      return "a part the file does not have that is not empty: " + key;
    }
  }
  if (!SaysWhatTheFileSays(file.at("payload"), read)) {
    return "a field that is not the file's value";
  }
  try {
    if (CheckpointJson(ParseCheckpoint(written, "<rewritten>")) != written) {
      return "a checkpoint that reads back as another";
    }
  } catch (const ConfigError& e) {
    return std::string("a checkpoint whose own file is refused: ") + e.what();
  }
  return "";
}

}  // namespace mpcal::experiments::fuzzing
