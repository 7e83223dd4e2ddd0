// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the recorded-log reader on arbitrary bytes (and column specs,
// tests/fuzz/recorded_log_input.h). ConfigError is the reader's answer to a bad log;
// a log it returns must keep the promises of recorded_log.h, and the text checks
// under small limits must agree with a recount (TextCheckProblem), or the target aborts.
// Anything else that escapes (another exception type, which ends in std::terminate),
// a crash, a sanitizer report or a hang is a finding.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "estimators/base/config_error.h"
#include "experiments/logs/recorded_log.h"
#include "tests/fuzz/recorded_log_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ex = mpcal::experiments;
  const ex::fuzzing::RecordedLogInput input = ex::fuzzing::SplitRecordedLogInput(
      std::string_view(reinterpret_cast<const char*>(data), size));
  for (const ex::LogTiming& timing :
       {ex::LogTiming{}, ex::LogTiming{.unit = std::nullopt,
                         .sample_rate_hz = ex::fuzzing::kFuzzSampleRateHz}}) {
    try {
      const ex::RecordedLog log =
          ex::ParseRecordedLog(input.log, "<fuzz>", input.specs, timing);
      const std::string problem = ex::fuzzing::RecordedLogProblem(log, input);
      if (!problem.empty()) {
        std::fprintf(stderr, "recorded_log_fuzz: a returned log breaks a promise: %s\n",
                     problem.c_str());
        std::abort();
      }
    } catch (const mpcal::ConfigError&) {
      // Rejected with a message: the expected outcome for most inputs.
    }
  }
  const std::string text_problem = ex::fuzzing::TextCheckProblem(input.log);
  if (!text_problem.empty()) {
    std::fprintf(stderr, "recorded_log_fuzz: the text checks %s\n", text_problem.c_str());
    std::abort();
  }
  return 0;
}
