#pragma once
// What recorded_log_fuzz does with one input, shared with the test that replays its
// corpus and regressions (tests/experiments/logs/recorded_log_fuzz_inputs_test.cc),
// so both run the same code on the same bytes.
//
// An input with a NUL byte carries column specs before the first NUL, separated by
// ';' ("time,ax,ay,az;time,gx,gy,gz\0<log>"); without one the whole input is the log,
// read with the default spec. The answer must be a valid log or a ConfigError.

#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/logs/recorded_log.h"

namespace mpcal::experiments::fuzzing {

struct RecordedLogInput {
  std::vector<std::string> specs;
  std::string_view log;
};

inline RecordedLogInput SplitRecordedLogInput(std::string_view bytes) {
  RecordedLogInput input;
  input.log = bytes;
  const std::size_t nul = bytes.find('\0');
  if (nul == std::string_view::npos) return input;
  input.log = bytes.substr(nul + 1);
  std::string_view specs = bytes.substr(0, nul);
  while (true) {
    const std::size_t semicolon = specs.find(';');
    input.specs.emplace_back(specs.substr(0, semicolon));
    if (semicolon == std::string_view::npos) break;
    specs.remove_prefix(semicolon + 1);
  }
  return input;
}

// What is wrong with a log the reader returned ("" when nothing): the promises of
// recorded_log.h.
inline std::string RecordedLogProblem(const RecordedLog& log,
                                      const RecordedLogInput& input) {
  const std::size_t specs = input.specs.empty() ? 1 : input.specs.size();
  if (log.t.empty()) return "no rows";
  if (log.columns.size() != specs || log.series.size() != specs) return "series per spec";
  if (log.line.size() != log.t.size()) return "a line per row";
  if (log.bytes != input.log.size() || log.sha256.size() != 64) return "size or digest";
  for (const auto& series : log.series) {
    if (series.size() != log.t.size()) return "a reading per row";
    for (const Eigen::Vector3d& x : series) {
      if (!x.allFinite()) return "a reading not finite";
    }
  }
  for (std::size_t i = 0; i < log.t.size(); ++i) {
    if (!std::isfinite(log.t[i])) return "a time not finite";
    if (i > 0 && !(log.t[i] > log.t[i - 1])) return "time not increasing";
    if (i > 0 && !(log.line[i] > log.line[i - 1])) return "lines not increasing";
  }
  return "";
}

}  // namespace mpcal::experiments::fuzzing
