// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What recorded_log_fuzz does with one input, shared with the test that replays its
// corpus and regressions (tests/experiments/logs/recorded_log_fuzz_inputs_test.cc),
// so both run the same code on the same bytes.
//
// An input with a NUL byte carries column specs before the first NUL, separated by
// ';' ("time,ax,ay,az;time,gx,gy,gz\0<log>"); without one the whole input is the log,
// read with the default spec. Each input is read twice: with its time column, and at
// kFuzzSampleRateHz (its time column a sample index, or, with specs of three entries,
// none: logs/sample_index.h). The answer must be a valid log or a ConfigError.

#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/base/text_file.h"
#include "experiments/logs/recorded_log.h"

namespace mpcal::experiments::fuzzing {

// The rate of the second reading (that of imucal's six-face sessions).
inline constexpr double kFuzzSampleRateHz = 204.8;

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
  if (input.log.find('\0') != std::string_view::npos) return "a NUL byte accepted";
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

// The reader's text checks (estimators/base/text_file.h) under limits small enough
// for the fuzzer to reach each, against a plain recount: TextCheck must refuse exactly
// the texts with a NUL byte, a line of more than 16 bytes, more than 8 lines (LF, CRLF
// or CR each end one) or more than 256 bytes, fed whole or in pieces of 7 bytes (a
// CRLF split between two).
inline std::string TextCheckProblem(std::string_view text) {
  constexpr TextLimits kSmall{
      .max_bytes = 256, .max_lines = 8, .max_line_bytes = 16, .lines_advice = {}};
  bool fits =
      text.size() <= kSmall.max_bytes && text.find('\0') == std::string_view::npos;
  std::size_t lines = 0, length = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n' && i > 0 && text[i - 1] == '\r') continue;
    if (text[i] == '\n' || text[i] == '\r') {
      ++lines;
      length = 0;
    } else if (++length > kSmall.max_line_bytes) {
      fits = false;
    }
  }
  if (length > 0) ++lines;
  if (lines > kSmall.max_lines) fits = false;
  for (const std::size_t piece : {text.size(), std::size_t{7}}) {
    bool refused = false;
    try {
      TextCheck check(kSmall, "<fuzz>", "log");
      for (std::size_t at = 0; at < text.size(); at += piece) {
        check.Feed(text.substr(at, piece));
      }
      check.Finish();
    } catch (const ConfigError&) {
      refused = true;
    }
    if (refused == fits) {
      return std::string(fits ? "refused a text within" : "accepted a text beyond") +
             " its limits (pieces of " + std::to_string(piece) + " bytes)";
    }
  }
  return "";
}

}  // namespace mpcal::experiments::fuzzing
