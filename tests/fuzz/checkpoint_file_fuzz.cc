// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the checkpoint reader (`mpcal run --resume`'s input) on arbitrary
// bytes, as they are and with the checksum their payload has
// (tests/fuzz/checkpoint_file_checks.h). ConfigError is the reader's answer to a bad
// file; a checkpoint it returns must keep the promises checked there, or the target
// aborts. Anything else that escapes (another exception type, which ends in
// std::terminate), a crash, a sanitizer report or a hang is a finding.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "estimators/base/config_error.h"
#include "experiments/output/checkpoint_file.h"
#include "tests/fuzz/checkpoint_file_checks.h"

namespace {

void CheckOne(const std::string& text) {
  namespace ex = mpcal::experiments;
  try {
    const std::string problem =
        ex::fuzzing::CheckpointProblem(ex::ParseCheckpoint(text, "<fuzz>"), text);
    if (!problem.empty()) {
      std::fprintf(stderr, "checkpoint_file_fuzz: an accepted file gives %s\n",
                   problem.c_str());
      std::abort();
    }
  } catch (const mpcal::ConfigError&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  CheckOne(text);
  if (const std::optional<std::string> stamped =
          mpcal::experiments::fuzzing::WithMatchingChecksum(text)) {
    CheckOne(*stamped);
  }
  return 0;
}
