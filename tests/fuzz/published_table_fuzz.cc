// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the published-table CSV reader on arbitrary bytes. ConfigError
// is the reader's answer to a bad table; anything else that escapes (another
// exception type, which ends in std::terminate), a crash, a sanitizer report or a
// hang is a finding.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "estimators/base/config_error.h"
#include "experiments/config/published_table.h"
#include "experiments/config/study_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    mpcal::experiments::ReadPublishedTable(in, "<fuzz>");
  } catch (const mpcal::ConfigError&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
  return 0;
}
