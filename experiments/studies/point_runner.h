// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Running a study's points (run_study.h dispatches each kind here): its design
// points through the Monte Carlo engine
// (engine/monte_carlo.h), with everything around them that every study kind shares:
// the bound of each point checked before the first trial, trials.csv, the progress
// bar, checkpoint.json while the run is unfinished and --resume from it (for every
// kind), and manifest.json and run.json. Each kind (monte_carlo_study.h,
// sample_size_sweep.h, position_sets.h, parameter_sweep.h) makes its points and writes
// its tables and report from what this returns.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/bound/crlb.h"
#include "experiments/config/study_config.h"
#include "experiments/engine/accumulator.h"
#include "experiments/engine/checkpoint.h"
#include "experiments/engine/monte_carlo.h"
#include "experiments/output/output_folder.h"
#include "experiments/output/summary.h"

namespace mpcal::experiments {

struct RunStudyOptions {
  // The run's folder. Empty: a run in memory (the Python module's): no file is
  // written, no checkpoint (no resume), and every output, trials.csv included, is
  // only in StudyRun::files.
  std::filesystem::path out_dir;
  int threads = 1;
  // Called after every block, in block order, with the trials done and requested
  // (over every point); e.g. a progress bar. Runs on the engine's consumer thread.
  std::function<void(std::int64_t done, std::int64_t total)> on_progress;
  // Trials per block; 0: BlockSizeFor(points). The block size is part of the result
  // (blocks merge in block order), so a resume needs the same.
  std::int64_t block_size = 0;
  std::string command_line;  // recorded in the manifest
  std::string study_source;  // the study file's path (the manifest records it)
  // What the reports say made them: the command less where and how it ran (--out,
  // --threads, ...), so that a run on one process, on MPI ranks or merged from shards
  // writes the same bytes.
  std::string study_command;
  // Blocks computed by other MPI ranks or read back from shard files; threads may
  // then be 0.
  RemoteWorkers<BlockResult>* remote = nullptr;
  int ranks = 1;  // the MPI ranks of the job (recorded in run.json)
  const std::atomic<bool>* stop = nullptr;
  // Continue from out_dir/checkpoint.json (same study file, --set values, input
  // files, binary and block size).
  bool resume = false;
  double checkpoint_interval_s = 5.0;  // how often checkpoint.json is rewritten
  // Files the run reads besides the study file and the files it names (merge's
  // shards): no output may be one of them.
  std::vector<std::filesystem::path> inputs;
  // The locked out_dir (output/output_folder.h), which RunStudy opens: a fresh run
  // removes only the files an earlier mpcal command recorded there.
  OutputFolder* folder = nullptr;
};

// The files a run may write into its folder besides manifest.json (the folder's
// record): what a fresh run removes when an earlier mpcal command recorded them, and
// refuses to replace when it did not.
std::span<const std::string> RunOutputNames();

struct RunStudyOutcome {
  std::int64_t trials_requested = 0;
  std::int64_t trials_done = 0;
  bool interrupted = false;         // a stop was requested: exit 130
  bool complete = false;            // every trial of every point done
  double wall_seconds = 0.0;        // this invocation
  double total_wall_seconds = 0.0;  // every invocation that contributed
  int invocations = 1;
  std::int64_t failed_fits = 0;
  std::int64_t total_fits = 0;
  // Some sensor at some point failed more than max_failure_fraction of its fits.
  bool failure_threshold_exceeded = false;
  // Why a write of trials.csv or of a checkpoint stopped the run (empty: none): the
  // outputs cover the trials done, and `resumable` says whether a checkpoint on disk
  // (with trials.csv.partial cut back to its length) lets --resume continue it.
  std::string write_failure;
  bool resumable = false;
};

// One design point: the leading cells of its rows (none for monte_carlo; e.g.
// {"4100"}, {"cube14"}, {"0.1", "mspm"}), the variant of the study it runs (with its
// own seed) and whether its fits go to trials.csv.
struct StudyPoint {
  std::vector<std::string> cells;
  StudyConfig config;
  bool keep_trials = false;

  // The cells as a person reads them in a message: "0.1, mspm".
  std::string Label() const;
};

// The trials per block of a study: 256, or fewer where a trial is long, so that a
// block takes at most ~0.1 s of one core and a stop, a checkpoint or a kill -9 loses
// little work. A trial's work is counted in samples: raw noise draws every sample
// (~5.5 ns each: Table 1 raw runs 1.7k trials/s of 2 x 26 x 4100 samples on 2
// threads), aggregate noise costs about 64 samples' time per position and sensor
// (0.35 us: 110k trials/s of 2 x 26 positions), and a gyroscope from a whole log
// about 320 samples' work per rest sample by integration, 80 by known-angle turns
// (the fit integrates the log and iterates: 14.4 and 3.35 ms a trial of
// turntable_or_not.yaml). A block holds 2^24 of them (0.09 s) of its costliest point,
// and at least one trial: a 200-trial prediction of a handheld gyroscope runs on every
// thread, not as one block of 256.
std::int64_t BlockSizeFor(std::span<const StudyPoint> points);

// The most blocks of `block_size` trials an MPI rank computes and hands over as one
// batch (engine/block_batch.h): 2^27 samples of work, as BlockSizeFor counts it, and
// at least one block. Table 1 aggregate: 157 blocks of 256 trials, ~0.2 s of a core;
// raw: 8 blocks, ~0.4 s. So rank 0 handles one message per ~0.2 s of a core's work,
// not one per 1 ms block, and a killed rank loses well under a second a thread.
std::int64_t BatchBlocksFor(std::span<const StudyPoint> points, std::int64_t block_size);

// The plan of a study's points and its schedule of blocks (block_size 0:
// BlockSizeFor), for a process that computes blocks for another (an MPI rank, a
// shard). Validates every point.
struct StudyBlocks {
  std::vector<PlanPoint> plan;
  BlockSchedule schedule;
};
StudyBlocks MakeStudyBlocks(std::span<const StudyPoint> points, std::int64_t block_size);

// The bound of every point computed, refusing a design that leaves a parameter its
// method estimates undetermined unless the study allows it (what a run checks
// before its first trial). Throws ConfigError.
void CheckStudyDesign(const StudyConfig& study, std::span<const StudyPoint> points);

// What a run's result depends on besides its blocks (engine/checkpoint.h).
RunFingerprint StudyFingerprint(const StudyConfig& study, std::int64_t block_size);

struct PointResult {
  const StudyPoint* point = nullptr;
  StudyAccumulator accumulator;      // over the trials done
  std::vector<SensorBounds> bounds;  // per sensor
  bool complete = false;             // all its trials done
  std::vector<SummaryRow> rows;      // sensors x parameters
};

struct StudyRun {
  RunStudyOutcome outcome;
  std::vector<PointResult> points;         // every point, in order, complete or not
  std::vector<std::string> cleared_files;  // an earlier run's, removed by a fresh run
  // What the run wrote, by file name (summary.csv, report.md, navigation.csv, ...),
  // for a caller in the same process; trials.csv only in a run in memory (a run
  // into a folder streams it there).
  std::map<std::string, std::string> files;
};

// Keeps `content` as run.files[name] and, when the run has a folder, writes it there
// (atomically).
void WriteRunFile(StudyRun& run, const RunStudyOptions& options, const std::string& name,
                  std::string content);

// How the run lays out its files: the leading column names of summary.csv and
// trials.csv (none for monte_carlo) and whether trials.csv is written at all.
struct StudyLayout {
  std::vector<std::string> leading_names;
  bool trials_file = false;
};

// Runs the points. A run in memory (no out_dir) writes the files below into
// StudyRun::files only, and none is written without a folder. A fresh run clears the
// output files an earlier run left in out_dir (saying so on stderr) and refuses a folder
// with an unfinished run's checkpoint; with options.resume it continues that checkpoint,
// refusing one made under another fingerprint (engine/checkpoint.h) with a ConfigError
// naming what differs. Writes trials.csv (complete) or trials.csv.partial and
// checkpoint.json (interrupted), manifest.json (what the results depend on, the same
// bytes for every run of one command) and run.json (build, threads, ranks, times: what
// differs from run to run); the caller writes summary.csv and report.md.
StudyRun RunStudyPoints(const StudyConfig& study, std::span<const StudyPoint> points,
                        const StudyLayout& layout, const RunStudyOptions& options);

// A study of several points (sample_size_sweep, position_sets, parameter_sweep):
// RunStudyPoints with trials.csv always written (the header alone when no point
// keeps its fits) and summary.csv of the complete points, when there are any; a
// point is reported whole or not at all.
StudyRun RunMultiPointStudy(const StudyConfig& study, std::span<const StudyPoint> points,
                            const std::vector<std::string>& leading_names,
                            const RunStudyOptions& options);

// The complete points of a run.
std::vector<const PointResult*> CompletePoints(const StudyRun& run);

// For a report: "" for a complete run, else a paragraph saying that the run was
// interrupted, which points are complete and how to continue.
std::string IncompleteRunNote(const StudyRun& run);

// summary.csv of the points in `run` that are complete (all of them, complete or
// not, with include_partial), with the leading column `leading_names`.
std::string SummaryCsv(const StudyRun& run, std::span<const std::string> leading_names,
                       bool include_partial);

}  // namespace mpcal::experiments
