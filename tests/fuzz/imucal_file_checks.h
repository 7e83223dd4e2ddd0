// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What an imucal calibration file that ParseImucalJson accepts must give (shared by
// imucal_file_fuzz and its replay test): written again, the same bytes once read
// back (write -> read -> write), and, where apply takes it, the corrections of
// calibration_file_checks.h.

#include <string>

#include "estimators/base/config_error.h"
#include "experiments/calibration/imucal_file.h"
#include "tests/fuzz/calibration_file_checks.h"

namespace mpcal::experiments::fuzzing {

// "" when the file `text` (accepted) keeps those promises; else the broken one.
// Throws ConfigError when the file is refused.
inline std::string ImucalFileProblem(const std::string& text) {
  const ImucalCalibration read = ParseImucalJson(text, "<fuzz>");
  const std::string written = ImucalJson(read);
  if (ImucalJson(ParseImucalJson(written, "<written>")) != written) {
    return "a file that does not read back as itself once written";
  }
  try {
    return CalibrationFileProblem(AppliedFromImucal(read, "<fuzz>"));
  } catch (const ConfigError&) {
    return "";  // K_ga not zero, or nothing calibrated: refused by apply
  }
}

}  // namespace mpcal::experiments::fuzzing
