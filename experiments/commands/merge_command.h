// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal merge DIR_1 ... DIR_N --out DIR`: the shards of a study (mpcal run --shard
// I/N) merged into the files one process would have written (studies/study_shard.h).

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/commands/cli.h"

namespace mpcal::experiments {

struct MergeArgs {
  std::vector<std::string> shard_dirs;
  std::string out;
  bool progress = false;
  std::string command_line;
};

CLI::App* AddMergeCommand(CLI::App& app, MergeArgs& args);
// Writes the study's files into --out; returns the exit status. Throws ConfigError
// for shards that are missing, unfinished, damaged or of different studies.
int MergeCommand(const MergeArgs& args);

}  // namespace mpcal::experiments
