// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: imucal's calibration-file reader (experiments/calibration/
// imucal_file.h, what `mpcal apply` reads besides calibration.json) on arbitrary
// bytes. ConfigError is the reader's answer to a bad file; a file it accepts must
// keep the promises of tests/fuzz/imucal_file_checks.h, or the target aborts.
// Anything else that escapes, a crash, a sanitizer report or a hang is a finding.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "estimators/base/config_error.h"
#include "tests/fuzz/imucal_file_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ex = mpcal::experiments;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const std::string problem = ex::fuzzing::ImucalFileProblem(text);
    if (!problem.empty()) {
      std::fprintf(stderr, "imucal_file_fuzz: an accepted file gives %s\n",
                   problem.c_str());
      std::abort();
    }
  } catch (const mpcal::ConfigError&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
  return 0;
}
