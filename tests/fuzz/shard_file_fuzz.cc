// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the shard reader (`mpcal merge`'s input, shard.mpcal) on arbitrary
// bytes, as they are and with the trailer checksum their content has
// (tests/fuzz/shard_file_checks.h). ConfigError is the reader's answer to a bad file;
// a shard it returns must keep the promises checked there, or the target aborts.
// Anything else that escapes (another exception type, which ends in std::terminate),
// a crash, a sanitizer report or a hang is a finding.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "estimators/base/config_error.h"
#include "experiments/output/shard_file.h"
#include "tests/fuzz/shard_file_checks.h"

namespace {

void CheckOne(const std::string& bytes) {
  namespace ex = mpcal::experiments;
  try {
    const std::string problem =
        ex::fuzzing::ShardProblem(ex::ParseShard(bytes, "<fuzz>"));
    if (!problem.empty()) {
      std::fprintf(stderr, "shard_file_fuzz: an accepted file gives %s\n",
                   problem.c_str());
      std::abort();
    }
  } catch (const mpcal::ConfigError&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  CheckOne(bytes);
  CheckOne(mpcal::experiments::fuzzing::WithShardChecksum(bytes));
  return 0;
}
