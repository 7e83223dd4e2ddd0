// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the recorded-motion reader of a study's log.motion
// (ParseRecordedMotionCsv). std::invalid_argument is its answer to a bad file; what
// it returns must keep the promises of tests/fuzz/recorded_motion_checks.h, or the
// target aborts. Anything else that escapes (which ends in std::terminate), a crash,
// a sanitizer report or a hang is a finding.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "sim/recorded_motion.h"
#include "tests/fuzz/recorded_motion_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  namespace fz = mpcal::sim::fuzzing;
  try {
    const std::string problem = fz::RecordedMotionProblem(
        mpcal::sim::ParseRecordedMotionCsv(text, fz::kFuzzSource));
    if (!problem.empty()) {
      std::fprintf(stderr, "recorded_motion_fuzz: ParseRecordedMotionCsv returned %s\n",
                   problem.c_str());
      std::abort();
    }
  } catch (const std::invalid_argument&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
  return 0;
}
