// libFuzzer target: the study-file parser on arbitrary bytes. ConfigError is the
// parser's answer to a bad file; anything else that escapes (another exception type,
// which ends in std::terminate), a crash, a sanitizer report or a hang is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "experiments/config/study_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    mpcal::experiments::ParseStudyConfig(text, "<fuzz>");
  } catch (const mpcal::ConfigError&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
  return 0;
}
