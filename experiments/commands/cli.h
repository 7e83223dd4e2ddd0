// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What every subcommand of the CLI shares: exit codes, the study-file arguments, the
// output folder, the command line as it is recorded and shown, and the stop flag
// that SIGINT and SIGTERM set.

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/config/study_config.h"
#include "experiments/output/progress.h"

namespace mpcal::experiments {

// Exit status: 0 ok, 1 runtime failure, 2 bad usage, study file or input file,
// 130 interrupted (the outputs cover what was done).
inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntime = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitInterrupted = 130;

// A study file, its --set overrides and the output folder. No command writes a
// file without --out: a default folder under the current one would put results into
// whatever repository the user stands in (and over committed ones of the same name).
struct StudyArgs {
  std::string config;
  std::string out;  // empty: write nothing (mpcal run requires it)
  std::vector<std::string> overrides;
};
void AddStudyArgs(CLI::App& command, StudyArgs& args);
// Adds a repeatable --set to `command`.
void AddSetOption(CLI::App& command, std::vector<std::string>& overrides);

// --progress/--no-progress into `progress`, on by default when stderr is a terminal.
void AddProgressFlag(CLI::App& command, bool& progress);
// The progress callback of a run (RunStudyOptions::on_progress): draws the trials
// done in `bar`, made at the first call; none unless `enabled`.
std::function<void(std::int64_t, std::int64_t)> TrialsProgress(
    bool enabled, std::optional<ProgressBar>& bar);

// `text` as one shell word: as it is when it holds only safe characters, else in
// single quotes (a ' inside as '\'').
std::string ShellQuote(std::string_view text);
// "mpcal <arg> ..." with every argument shell-quoted: what the manifest records and
// what a "Continue with:" line shows, so that it can be pasted back.
std::string CommandLine(int argc, char** argv);

// Validators with messages a person can read (CLI11's own print the full range of a
// double): a non-empty text (an output path "" would mean the current folder), and
// a finite decimal number in [min, max].
CLI::Validator NonEmpty();
CLI::Validator DecimalInRange(double min, double max);
// An integer in [min, max], for ->transform() (it rewrites the text to its digits):
// written as the study file's integers are ("1000", "1e3"); "1.5", "0x10", "-1"
// below 0 and "1e30" are refused, each saying that it must be an integer in the
// range (CLI11's own Range says "not in range" of 1.5, and wraps -1 for an unsigned).
CLI::Validator IntegerInRange(std::int64_t min, std::int64_t max);
// The range of every --seed: a seed keys the 32-bit counter-based generator
// (sim/normal.h), as the study's seed key does.
inline constexpr std::int64_t kMaxSeed = 4294967295;

// Throws ConfigError for a command or a flag `app` does not have, naming it and the
// nearest one (the study file's suggestion, config_yaml.h): "unknown command
// 'calibrat'; did you mean 'calibrate'?", "unknown flag '--unit' of mpcal calibrate;
// did you mean '--units'?". Before CLI11 parses, which would ask for a subcommand or
// a required flag instead of naming the word it did not know.
void RequireKnownNames(const CLI::App& app, int argc, char** argv);

// How a command's exception is reported: its exit status and its message (what
// follows "mpcal: error: "), naming what the command was doing
// (estimators/base/activity.h).
struct Failure {
  int status = kExitRuntime;
  std::string message;
};
Failure DescribeFailure(std::exception_ptr error, std::string_view command_line);

// Throws ConfigError when this process is one of several MPI ranks: only `mpcal run`
// shares its work among ranks; the others would each do all of it.
void RequireOneProcess(std::string_view command);

// Sets the stop flag on SIGINT and SIGTERM (the run checkpoints and exits 130).
void InstallStopHandlers();
const std::atomic<bool>& StopFlag();

}  // namespace mpcal::experiments
