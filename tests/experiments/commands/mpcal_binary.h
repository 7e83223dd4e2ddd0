// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The mpcal binary run as a child process, for the tests of what a user sees: the
// exit status and the messages.

#include <sys/resource.h>
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace mpcal::experiments::testing {

struct MpcalOutcome {
  int status = -1;    // the exit status; -1 when it did not start or did not exit
  std::string error;  // its standard error
};

// Runs `mpcal args…` in the folder `cwd` (the test's own when empty), its standard
// output discarded and its standard error kept.
MpcalOutcome RunMpcalBinary(std::vector<std::string> args,
                            const std::filesystem::path& cwd = {});

// Starts `mpcal args…` in the folder `cwd` (the test's own when empty) without
// waiting, its standard output discarded and its standard error written to `err`
// (discarded when empty): its pid, or -1 when it did not start.
pid_t StartMpcalBinary(std::vector<std::string> args, const std::filesystem::path& cwd,
                       const std::filesystem::path& err = {});

// Runs `args` (the program first) under one resource limit (setrlimit: RLIMIT_AS for
// the memory it may take, RLIMIT_FSIZE for the size of a file it writes) with SIGXFSZ
// ignored, so that a write past RLIMIT_FSIZE fails with EFBIG ("File too large") as
// one on a full disk fails with ENOSPC; its standard output discarded and its
// standard error written to `err`. The exit status, or 128 + the signal that ended it.
int RunWithLimit(std::vector<std::string> args, int resource, rlim_t limit,
                 const std::filesystem::path& err);

}  // namespace mpcal::experiments::testing
