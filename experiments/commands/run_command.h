// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal run STUDY`: the Monte Carlo study of any kind, with --resume for every kind;
// as one process, as an MPI job (mpirun -n R, cluster/cluster.h) or as one shard of
// a batch-job array (--shard I/N, studies/study_shard.h).

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "estimators/base/config_error.h"
#include "experiments/commands/cli.h"

namespace mpcal::experiments {

struct RunArgs {
  StudyArgs study;
  // --trials and --seed as written: each is read as its key reads a value, and set
  // as a typed setting of the study (named in messages as the flag).
  std::string trials;
  std::string seed;
  int threads = 1;
  bool write_trials = false;
  bool resume = false;
  double checkpoint_interval_s = 5.0;
  bool progress = false;
  std::string shard;            // "I/N", or "" for the whole study
  std::int64_t block_size = 0;  // trials per block; 0: BlockSizeFor
  std::string command_line;
};

CLI::App* AddRunCommand(CLI::App& app, RunArgs& args);
// Runs the study; prints where the report is, warnings and, when interrupted, the
// command that continues it. Returns the exit status (0, or 130 when interrupted).
// Throws ConfigError for a bad study file or resume.
int RunCommand(const RunArgs& args);

}  // namespace mpcal::experiments
