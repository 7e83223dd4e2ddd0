// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the calibration-file reader (`mpcal apply`'s input) on arbitrary
// bytes. ConfigError is the reader's answer to a bad file; a calibration it returns
// must keep the promises of tests/fuzz/calibration_file_checks.h, or the target
// aborts. Anything else that escapes (another exception type, which ends in
// std::terminate), a crash, a sanitizer report or a hang is a finding.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "estimators/base/config_error.h"
#include "experiments/calibration/calibration_file.h"
#include "tests/fuzz/calibration_file_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ex = mpcal::experiments;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const std::string problem =
        ex::fuzzing::CalibrationFileProblem(ex::ParseCalibrationFile(text, "<fuzz>"));
    if (!problem.empty()) {
      std::fprintf(stderr, "calibration_file_fuzz: an accepted file gives %s\n",
                   problem.c_str());
      std::abort();
    }
  } catch (const mpcal::ConfigError&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
  return 0;
}
