// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the two small CSV readers of hand-written files, the positions CSV
// (ParsePositionSetCsv) and the user intervals (ParseUserIntervals), each on every
// input: their texts are alike (numbers, commas, '#' comments), so a seed of one is a
// mutation of the other (tests/fuzz/positions_intervals_csv_checks.h). Each reader's
// own exception is its answer to a bad file (std::invalid_argument, ConfigError);
// what it returns must keep the promises checked there, or the target aborts.
// Anything else that escapes (which ends in std::terminate), a crash, a sanitizer
// report or a hang is a finding.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "estimators/base/config_error.h"
#include "experiments/logs/user_intervals.h"
#include "sim/position_set.h"
#include "tests/fuzz/positions_intervals_csv_checks.h"

namespace {

namespace ex = mpcal::experiments;

void FailIf(const std::string& problem, const char* reader) {
  if (problem.empty()) return;
  std::fprintf(stderr, "positions_intervals_csv_fuzz: %s returned %s\n", reader,
               problem.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    FailIf(ex::fuzzing::PositionSetProblem(
               mpcal::sim::ParsePositionSetCsv(text, ex::fuzzing::kFuzzSource)),
           "ParsePositionSetCsv");
  } catch (const std::invalid_argument&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
  try {
    FailIf(ex::fuzzing::UserIntervalsProblem(
               ex::ParseUserIntervals(text, ex::fuzzing::kFuzzSource)),
           "ParseUserIntervals");
  } catch (const mpcal::ConfigError&) {
    // Rejected with a message.
  }
  return 0;
}
