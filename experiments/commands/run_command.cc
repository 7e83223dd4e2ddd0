// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/run_command.h"

#include <omp.h>

#include <filesystem>
#include <iostream>
#include <optional>

#include "estimators/base/config_error.h"
#include "experiments/cluster/cluster.h"
#include "experiments/config/key_error.h"
#include "experiments/config/study_yaml.h"
#include "experiments/output/progress.h"
#include "experiments/studies/run_study.h"
#include "experiments/studies/study_shard.h"

namespace mpcal::experiments {

CLI::App* AddRunCommand(CLI::App& app, RunArgs& args) {
  CLI::App* run = app.add_subcommand(
      "run",
      "run a Monte Carlo study: the file's `study` key picks one design point "
      "(monte_carlo), a grid of sample sizes (sample_size_sweep), several position "
      "sets (position_sets) or the values of any key, methods side by side "
      "(parameter_sweep); e.g. experiments/configs/rig_pose_error.yaml");
  AddStudyArgs(*run, args.study);
  // A run's results are its files: it needs to be told where they go.
  run->get_option("--out")->required()->description("output folder (required)");
  args.threads = omp_get_max_threads();
  run->add_option("--trials", args.trials,
                  "number of trials, 1 .. 2^32 (overrides the key trials)");
  run->add_option("--seed", args.seed,
                  "random seed, 0 .. 2^32 - 1 (overrides the key seed)");
  run->add_option("--threads", args.threads,
                  "worker threads (default: all cores); the results are identical for "
                  "any number")
      ->transform(IntegerInRange(1, 1024));
  run->add_flag("--write-trials", args.write_trials,
                "also write every fit to trials.csv");
  run->add_flag("--resume", args.resume,
                "continue the interrupted run in the output folder from its "
                "checkpoint.json (same CONFIG, --set values and input files, same "
                "binary); the result is the same bytes as an uninterrupted run");
  run->add_option("--checkpoint-interval", args.checkpoint_interval_s,
                  "seconds between checkpoints (default 5; a kill -9 loses at most "
                  "this much work)")
      ->check(DecimalInRange(0.01, 86400.0));
  AddProgressFlag(*run, args.progress);
  run->add_option(
         "--block-size", args.block_size,
         "trials per block, 1 .. 2^16, the unit of work (default: 256, fewer for long "
         "trials: ~0.1 s of one core). Part of the result's bits (blocks merge "
         "in order): a resume and every shard need the same. Larger blocks "
         "keep rank 0 of a large MPI job from being the limit (README)")
      ->transform(IntegerInRange(1, kMaxBlockSize));
  run->add_option("--shard", args.shard,
                  "compute only shard I of N (1 <= I <= N) into OUT/shard.mpcal, for a "
                  "batch-job array; `mpcal merge` of all N folders writes the same "
                  "bytes as one process. As an MPI job (mpirun -n R mpcal-mpi run ...) "
                  "no shard is needed: the ranks share the blocks")
      ->type_name("I/N");
  run->footer(
      "Beyond one machine: `mpirun -n R mpcal-mpi run STUDY --threads T` runs the blocks "
      "on "
      "R ranks x T threads (rank 0 writes everything; the same bytes for any R, T); "
      "`mpcal run STUDY --shard I/N --out DIR_I` for I = 1..N, then `mpcal merge "
      "DIR_1 ... DIR_N --out DIR`. See README, Beyond one machine.");
  return run;
}

namespace {

// --trials, --seed and --write-trials: settings of the study's keys, read as the
// keys read their values.
StudyPatch CommandLineSettings(const RunArgs& args) {
  StudyPatch patch;
  const auto add = [&](const std::string& key, const std::string& flag,
                       const std::string& text) {
    try {
      patch.push_back({.key = key,
                       .value = ReadValueText(key, text, StudyKind::kMonteCarlo),
                       .origin = flag + " " + text});
    } catch (const KeyError& e) {
      throw ConfigError(flag + " " + text + ": " + e.what());
    }
  };
  if (!args.trials.empty()) add("trials", "--trials", args.trials);
  if (!args.seed.empty()) add("seed", "--seed", args.seed);
  if (args.write_trials) {
    patch.push_back({.key = "write_trials", .value = true, .origin = "--write-trials"});
  }
  return patch;
}

// The study file with --set and the command line's settings.
StudyConfig LoadRunStudy(const RunArgs& args) {
  return LoadStudyConfig(args.study.config, args.study.overrides,
                         CommandLineSettings(args));
}

// What a shard records of how its study was loaded: the --set texts, then the
// command line's settings.
std::vector<std::string> RecordedOverrides(const RunArgs& args) {
  std::vector<std::string> overrides = args.study.overrides;
  for (const Setting& s : CommandLineSettings(args)) overrides.push_back(SettingText(s));
  return overrides;
}

void PrintWarnings(const StudyConfig& config, const StudyRun& run) {
  const RunStudyOutcome& o = run.outcome;
  if (!run.cleared_files.empty()) {
    std::cerr << "mpcal: note: removed an earlier run's files from the output folder:";
    for (const std::string& f : run.cleared_files) std::cerr << ' ' << f;
    std::cerr << '\n';
  }
  if (o.failure_threshold_exceeded) {
    std::cerr << "mpcal: WARNING: " << o.failed_fits << " of " << o.total_fits
              << " fits failed; at some design point a sensor failed more than "
                 "max_failure_fraction = "
              << config.max_failure_fraction << " of its fits; see report.md\n";
  } else if (o.failed_fits > 0) {
    std::cerr << "mpcal: note: " << o.failed_fits << " of " << o.total_fits
              << " fits failed; see report.md\n";
  }
}

// What the reports say made them: the command less where and how it ran.
std::string StudyCommand(const RunArgs& args) {
  std::string command = "mpcal run " + ShellQuote(args.study.config);
  for (const std::string& o : args.study.overrides) command += " --set " + ShellQuote(o);
  if (!args.trials.empty()) command += " --trials " + ShellQuote(args.trials);
  if (!args.seed.empty()) command += " --seed " + ShellQuote(args.seed);
  if (args.write_trials) command += " --write-trials";
  if (args.block_size > 0) command += " --block-size " + std::to_string(args.block_size);
  return command;
}

RunStudyOptions Options(const RunArgs& args, std::optional<ProgressBar>& bar) {
  RunStudyOptions options;
  options.out_dir = args.study.out;
  options.threads = args.threads;
  options.command_line = args.command_line;
  options.study_source = args.study.config;
  options.study_command = StudyCommand(args);
  options.stop = &StopFlag();
  options.resume = args.resume;
  options.checkpoint_interval_s = args.checkpoint_interval_s;
  options.block_size = args.block_size;
  options.on_progress = TrialsProgress(args.progress, bar);
  return options;
}

int InterruptedStatus(const RunArgs& args, std::int64_t done, std::int64_t requested) {
  std::cerr << "mpcal: interrupted after " << done << " of " << requested
            << " trials; the outputs cover them. Continue with: " << args.command_line
            << (args.resume ? "" : " --resume") << "\n";
  return kExitInterrupted;
}

// The study on this process's threads, and the other ranks' of `job` when given
// (rank 0 of a job).
int RunWhole(const RunArgs& args, MpiJob* job) {
  const StudyConfig config = LoadRunStudy(args);
  InstallStopHandlers();
  std::optional<ProgressBar> bar;
  RunStudyOptions options = Options(args, bar);
  if (job != nullptr) {
    options.remote = &job->Workers(&StopFlag());
    options.ranks = job->size();
  }
  const StudyRun run = RunStudy(config, options);
  bar.reset();  // ends the bar's line before the messages below
  const RunStudyOutcome& o = run.outcome;
  std::cout << "wrote " << (options.out_dir / "report.md").string() << " ("
            << o.trials_done << " trials, " << o.wall_seconds << " s)\n";
  PrintWarnings(config, run);
  if (!o.interrupted) return kExitOk;
  if (!o.complete) return InterruptedStatus(args, o.trials_done, o.trials_requested);
  std::cerr << "mpcal: interrupted, but every trial had finished: the outputs are "
               "complete\n";
  return kExitInterrupted;
}

// Shard I of N into OUT/shard.mpcal.
int RunShard(const RunArgs& args) {
  const ShardSpec shard = ParseShardSpec(args.shard);
  const StudyConfig config = LoadRunStudy(args);
  InstallStopHandlers();
  std::optional<ProgressBar> bar;
  const RunStudyOptions options = Options(args, bar);
  const ShardRunOutcome o =
      RunStudyShard(config, shard, {args.study.config, RecordedOverrides(args)}, options);
  bar.reset();
  std::cout << "wrote " << (options.out_dir / kShardFileName).string() << " (shard "
            << shard.index << "/" << shard.count << ": " << o.blocks_done << " of "
            << o.blocks << " blocks, " << o.trials_done << " trials, " << o.wall_seconds
            << " s)\n";
  if (o.complete) return o.interrupted ? kExitInterrupted : kExitOk;
  return InterruptedStatus(args, o.trials_done, o.trials);
}

// A rank other than 0: computes the blocks rank 0 hands it.
int ServeRankZero(MpiJob& job, const RunArgs& args) {
  InstallStopHandlers();
  std::optional<StudyConfig> config;
  std::optional<StudyBlocks> blocks;
  try {
    config = LoadRunStudy(args);
    const std::vector<StudyPoint> points = StudyPoints(*config);
    blocks = MakeStudyBlocks(points, args.block_size);
  } catch (...) {
    const Failure failure = DescribeFailure(std::current_exception(), args.command_line);
    return job.Fail(failure.status, failure.message);
  }
  return job.Serve(blocks->plan, blocks->schedule, args.threads, &StopFlag());
}

// After another rank's failure in the run: how to continue, when a checkpoint was
// written (the launcher may stop rank 0 before it prints more).
void PrintResumeHint(const RunArgs& args) {
  const std::filesystem::path checkpoint =
      std::filesystem::path(args.study.out) / "checkpoint.json";
  std::error_code error;
  if (!std::filesystem::exists(checkpoint, error)) return;
  std::cerr << "mpcal: " << checkpoint.string()
            << " holds the blocks finished before the failure. Continue with: "
            << args.command_line << (args.resume ? "" : " --resume") << "\n";
}

// Rank 0: the study, with the other ranks as remote workers; then the job's end.
int RunAsRankZero(MpiJob& job, const RunArgs& args) {
  const auto report = [&](std::exception_ptr error) {
    const Failure failure = DescribeFailure(error, args.command_line);
    std::cerr << "mpcal: error: " << failure.message << '\n';
    return failure.status;
  };
  int status = kExitOk;
  try {
    status = RunWhole(args, &job);
  } catch (const StoppedBeforeJoin& e) {
    std::cerr << "mpcal: interrupted before the run began: " << e.what()
              << "; no trial ran and '" << args.study.out << "' is as it was\n";
    status = kExitInterrupted;
  } catch (const RankFailure&) {
    status = report(std::current_exception());
    if (status == kExitRuntime) PrintResumeHint(args);
  } catch (...) {
    status = report(std::current_exception());
  }
  return job.Finish(status);
}

}  // namespace

int RunCommand(const RunArgs& args) {
  if (!args.shard.empty() && LaunchedRanks() > 1) {
    throw ConfigError(
        "--shard: this process is one of several MPI ranks; an MPI job shares the "
        "blocks among its ranks by itself (drop --shard), and shards are for separate "
        "processes (a batch-job array)");
  }
  const std::unique_ptr<MpiJob> job = JoinMpiJob();
  if (job == nullptr)
    return args.shard.empty() ? RunWhole(args, nullptr) : RunShard(args);
  return job->rank() == 0 ? RunAsRankZero(*job, args) : ServeRankZero(*job, args);
}

}  // namespace mpcal::experiments
