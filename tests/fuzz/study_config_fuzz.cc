// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the study-file parser on arbitrary bytes. ConfigError is the
// parser's answer to a bad file; anything else that escapes (another exception type,
// which ends in std::terminate), a crash, a sanitizer report or a hang is a finding.
// A study the parser accepts must read back as itself once written
// (WriteStudyYaml): a difference aborts.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "estimators/base/config_error.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ex = mpcal::experiments;
  const std::string text(reinterpret_cast<const char*>(data), size);
  ex::StudyConfig study;
  try {
    study = ex::ParseStudyConfig(text, "<fuzz>");
  } catch (const mpcal::ConfigError&) {
    return 0;  // rejected with a message: the expected outcome for most inputs
  }
  const std::string written = ex::WriteStudyYaml(study);
  const ex::StudyConfig again = ex::ParseStudyConfig(written, "<fuzz, written>");
  if (!(again == study) || ex::WriteStudyYaml(again) != written) std::abort();
  return 0;
}
