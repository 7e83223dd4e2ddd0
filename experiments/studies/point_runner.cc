// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/point_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "estimators/base/activity.h"
#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "experiments/config/study_yaml.h"
#include "experiments/engine/checkpoint.h"
#include "experiments/engine/monte_carlo.h"
#include "experiments/output/build_info.h"
#include "experiments/output/checkpoint_file.h"
#include "experiments/output/trials_csv.h"
#include "experiments/studies/sensor_setup.h"
#include "experiments/studies/study_tables.h"

namespace mpcal::experiments {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A fresh run: refuses a folder with an unfinished run; removes an earlier run's
// files (those its folder's record names as they are) and refuses any other file of
// an output's name.
std::vector<std::string> PrepareFreshFolder(OutputFolder& folder) {
  const fs::path& dir = folder.path();
  if (fs::exists(dir / "checkpoint.json")) {
    throw ConfigError("'" + dir.string() +
                      "' holds an unfinished run (checkpoint.json): continue it with "
                      "--resume, or remove the folder to start afresh");
  }
  folder.Claim(RunOutputNames());
  return folder.RemoveClaimed();
}

// Blocks [0, next_block) of the schedule hold exactly the trials the accumulators
// count, and no point has more trials than it asks for.
void CheckResumedState(const EngineState& state, std::span<const StudyPoint> points,
                       const BlockSchedule& schedule, const fs::path& path) {
  const auto fail = [&](const std::string& what) {
    throw ConfigError("--resume: checkpoint '" + path.string() + "' is invalid: " + what);
  };
  if (state.points.size() != points.size()) fail("it has another number of points");
  if (state.next_block > schedule.num_blocks()) fail("it is past the last block");
  std::vector<std::int64_t> expected(points.size(), 0);
  for (std::int64_t b = 0; b < state.next_block; ++b) {
    const BlockSchedule::Block block = schedule.at(b);
    expected[block.point] += block.end - block.begin;
  }
  for (std::size_t p = 0; p < points.size(); ++p) {
    if (state.points[p].trials != expected[p]) {
      fail("point " + std::to_string(p) + " counts " +
           std::to_string(state.points[p].trials) + " trials, its blocks hold " +
           std::to_string(expected[p]));
    }
  }
}

// What the Monte Carlo can simulate of a valid study: the gyroscope's frame rotation
// turns the logs of simulate-log and the integration method, but not the known
// directions spm and mspm are given (and mmpm cannot see it); the accelerometer's
// mounting rotation turns simulate-log's logs only.
void RequireSimulable(std::span<const StudyPoint> points) {
  for (const StudyPoint& p : points) {
    RequireNoMountingRotation(p.config);
    for (const SensorStudyConfig& s : p.config.sensors) {
      if (!s.frame_rotation_rad.isZero(0.0) && s.method != estimators::Method::kNorm) {
        throw ConfigError(
            "gyroscope.frame_rotation_deg: the positions' generator does not turn spm's "
            "or mspm's known directions by it (only simulate-log's logs carry it, and "
            "mmpm cannot see it): set it to [0, 0, 0] for this method");
      }
    }
  }
}

std::vector<PlanPoint> MakePlan(std::span<const StudyPoint> points) {
  RequireSimulable(points);
  std::vector<PlanPoint> plan;
  for (const StudyPoint& p : points) {
    plan.push_back({MakeSensorSetups(p.config), p.config.seed, p.config.trials,
                    p.keep_trials, NavigationPlanOf(p.config)});
  }
  return plan;
}

std::vector<std::int64_t> TrialsOf(std::span<const StudyPoint> points) {
  std::vector<std::int64_t> trials;
  for (const StudyPoint& p : points) trials.push_back(p.config.trials);
  return trials;
}

std::int64_t TrialsDone(const EngineState& state) {
  std::int64_t done = 0;
  for (const StudyAccumulator& a : state.points) done += a.trials;
  return done;
}

// The trials of every block's records as CSV text, leading cells first.
std::string TrialRows(const StudyPoint& point, const BlockResult& result) {
  std::ostringstream rows;
  for (const TrialRecord& t : result.records) {
    WriteTrialsCsvRow(rows, t,
                      point.config.sensors[static_cast<std::size_t>(t.sensor)].kind,
                      point.cells);
  }
  return rows.str();
}

// The bound of every sensor of every point, [point][sensor], computed once before
// the first trial (which also refuses a design it cannot be computed for).
std::vector<std::vector<SensorBounds>> PointBounds(std::span<const StudyPoint> points) {
  std::vector<std::vector<SensorBounds>> bounds;
  for (const StudyPoint& p : points) {
    bounds.emplace_back();
    for (const SensorStudyConfig& s : p.config.sensors) {
      const Activity activity(
          "computing the Cramer-Rao bound of the " + std::string(SensorName(s.kind)) +
          (p.cells.empty() ? "" : " at " + p.Label()) +
          " (positions: " + p.config.positions.name + ", " +
          std::to_string(p.config.positions.directions.size()) + " directions)");
      bounds.back().push_back(SensorBoundsOf(p.config, s));
    }
  }
  return bounds;
}

// Unless the study allows it, no design that leaves a parameter its method estimates
// undetermined.
void RequireIdentifiable(const StudyConfig& study, std::span<const StudyPoint> points,
                         const std::vector<std::vector<SensorBounds>>& bounds) {
  std::ostringstream problems;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const StudyPoint& p = points[k];
    for (std::size_t i = 0; i < p.config.sensors.size(); ++i) {
      const SensorStudyConfig& s = p.config.sensors[i];
      const std::string names = UnobservableNames(bounds[k][i].white);
      if (names.empty()) continue;
      problems << "\n  " << SensorName(s.kind) << " (" << MethodLabelOf(s) << ")"
               << (p.cells.empty() ? "" : " at ") << p.Label() << ": " << names;
    }
  }
  if (problems.tellp() == 0 || study.allow_unidentifiable) return;
  throw ConfigError(
      "the design does not determine every parameter the method estimates "
      "(unobservable in the Cramer-Rao bound):" +
      problems.str() +
      "\nadd positions off the plane or cone these lie in, or set "
      "allow_unidentifiable: true to run it anyway (its report marks every row)");
}

// The rows, counts and failure accounting of every point.
std::vector<PointResult> PointResults(
    const StudyConfig& study, std::span<const StudyPoint> points,
    const std::vector<std::vector<SensorBounds>>& bounds, const EngineState& state,
    RunStudyOutcome& outcome) {
  std::vector<PointResult> results;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const StudyPoint& p = points[k];
    PointResult r{&p, state.points[k], {}, state.points[k].trials == p.config.trials, {}};
    for (std::size_t s = 0; s < p.config.sensors.size(); ++s) {
      const SensorAccumulator& acc = r.accumulator.sensors[s];
      r.bounds.push_back(bounds[k][s]);
      const auto rows = BuildSummaryRows(p.config.sensors[s], acc, r.bounds.back());
      r.rows.insert(r.rows.end(), rows.begin(), rows.end());
      const std::int64_t fits = acc.ok() + acc.failed();
      outcome.failed_fits += acc.failed();
      outcome.total_fits += fits;
      outcome.failure_threshold_exceeded |=
          static_cast<double>(acc.failed()) >
          study.max_failure_fraction * static_cast<double>(fits);
    }
    outcome.trials_done += r.accumulator.trials;
    results.push_back(std::move(r));
  }
  return results;
}

// manifest.json: what the results are a function of (the study as resolved, its
// inputs, the seed, the block size, the version) and how far they got. Nothing in it
// changes from one run of the same command to the next, so that committed results
// regenerate to the same bytes.
nlohmann::json Manifest(const StudyConfig& study, const RunStudyOptions& options,
                        const StudyRun& run) {
  const RunStudyOutcome& o = run.outcome;
  std::size_t points_done = 0;
  for (const PointResult& p : run.points) points_done += p.complete ? 1 : 0;
  return {{"mpcal_version", Version()},
          {"command", options.command_line},
          {"config_source", options.study_source},
          {"config_resolved", WriteStudyYaml(study)},
          {"inputs", StudyInputs(study)},
          {"study", StudyKindName(study.kind())},
          {"name", study.name},
          {"seed", study.seed},
          {"trials_requested", o.trials_requested},
          {"trials_done", o.trials_done},
          {"points_requested", run.points.size()},
          {"points_done", points_done},
          {"interrupted", o.interrupted},
          {"complete", o.complete},
          {"block_size", options.block_size}};
}

// run.json: how this run went, which differs from run to run of the same command:
// the build (revision, compiler, build type), where it ran (ranks, threads), its
// history (resumed, invocations) and its times.
nlohmann::json RunRecord(const RunStudyOptions& options, const RunStudyOutcome& o) {
  nlohmann::json record = {
      {"git_revision", GitRevision()},
      {"compiler", Compiler()},
      {"build_type", BuildType()},
      {"resumed", options.resume},
      {"invocations", o.invocations},
      {"ranks", options.ranks},
      {"threads", options.threads},
      {"wall_time_s", o.wall_seconds},
      {"total_wall_time_s", o.total_wall_seconds},
      {"trials_per_s", o.total_wall_seconds > 0
                           ? static_cast<double>(o.trials_done) / o.total_wall_seconds
                           : 0.0}};
  if (!o.write_failure.empty()) record["stopped_by_write_failure"] = o.write_failure;
  return record;
}

// Where a run starts: a fresh folder (an earlier run's files cleared), the
// checkpoint it resumes, checked against this run, or memory; and its trials.csv
// file, or that file's text in memory.
struct Start {
  Checkpoint checkpoint;
  std::optional<TrialsCsvFile> trials;
  std::optional<std::string> trials_text;
  std::vector<std::string> cleared_files;
};

Start ResumeFrom(Checkpoint expected, std::span<const StudyPoint> points,
                 const StudyLayout& layout, const BlockSchedule& schedule,
                 const fs::path& dir) {
  const fs::path path = dir / "checkpoint.json";
  if (!fs::exists(path)) {
    throw ConfigError("--resume: no checkpoint.json in '" + dir.string() +
                      "' (the run there finished, or never started)");
  }
  Start start{ReadCheckpoint(path), std::nullopt, std::nullopt, {}};
  const Checkpoint& found = start.checkpoint;
  if (const auto why = FingerprintMismatch(expected.fingerprint, found.fingerprint)) {
    throw ConfigError("--resume: the checkpoint in '" + dir.string() +
                      "' does not belong to this run: " + *why);
  }
  CheckResumedState(found.state, points, schedule, path);
  if ((found.trials_csv_bytes >= 0) != layout.trials_file) {
    throw ConfigError("--resume: trials.csv is written by one run and not the other");
  }
  if (layout.trials_file) {
    start.trials.emplace(dir / "trials.csv", found.trials_csv_bytes,
                         found.trials_csv_sha256);
  }
  return start;
}

Start StartRun(const StudyConfig& study, std::span<const StudyPoint> points,
               const StudyLayout& layout, const BlockSchedule& schedule,
               const RunStudyOptions& options) {
  Checkpoint fresh{StudyFingerprint(study, options.block_size), {}, -1, "", 0, 0.0};
  fresh.state.points.resize(points.size());
  if (options.out_dir.empty()) {
    if (options.resume) {
      throw std::invalid_argument("RunStudyPoints: a run in memory cannot resume");
    }
    Start start{std::move(fresh), std::nullopt, std::nullopt, {}};
    if (layout.trials_file) {
      std::ostringstream header;
      WriteTrialsCsvHeader(header, layout.leading_names);
      start.trials_text = header.str();
    }
    return start;
  }
  if (options.folder == nullptr) {
    throw std::invalid_argument("RunStudyPoints: no output folder (RunStudy opens it)");
  }
  if (options.resume) {
    // The checkpoint, checked against this run, shows the folder a run's own.
    options.folder->Claim(RunOutputNames(), OutputFolder::Check::kInputsOnly);
    return ResumeFrom(std::move(fresh), points, layout, schedule, options.out_dir);
  }
  Start start{std::move(fresh), std::nullopt, std::nullopt,
              PrepareFreshFolder(*options.folder)};
  if (layout.trials_file) {
    start.trials.emplace(options.out_dir / "trials.csv", layout.leading_names);
  }
  return start;
}

// Writes checkpoint.json for a state, with the trials file's length and digest and
// the time of every invocation so far; nothing for a run in memory (no `dir`).
class Checkpointer {
 public:
  Checkpointer(Start& start, const fs::path& dir, Clock::time_point begin)
      : start_(start),
        path_(dir.empty() ? fs::path() : dir / "checkpoint.json"),
        begin_(begin) {}

  void Write(const EngineState& state) {
    if (path_.empty()) return;
    Checkpoint c = start_.checkpoint;
    c.state = state;
    c.trials_csv_bytes = start_.trials ? start_.trials->Flush() : -1;
    c.trials_csv_sha256 = start_.trials ? start_.trials->Sha256Hex() : "";
    c.invocations = start_.checkpoint.invocations + 1;
    c.wall_seconds = start_.checkpoint.wall_seconds +
                     std::chrono::duration<double>(Clock::now() - begin_).count();
    WriteCheckpoint(path_, c);
    last_ = Clock::now();
    on_disk_bytes_ = c.trials_csv_bytes;
    on_disk_ = true;
  }
  // Writes one when `interval_s` has passed since the last.
  void WriteEvery(double interval_s, const EngineState& state) {
    if (std::chrono::duration<double>(Clock::now() - last_).count() >= interval_s) {
      Write(state);
    }
  }
  void Remove() {
    if (!path_.empty()) fs::remove(path_);
    on_disk_ = false;
  }
  // Whether a checkpoint on disk lets --resume continue.
  bool on_disk() const { return on_disk_; }
  // After a failed write: the folder left as the checkpoint on disk describes it
  // (trials.csv.partial cut back to the length it records), or with no partial file
  // when there is none. Whether --resume can continue.
  bool FallBack() {
    if (start_.trials) start_.trials->Abandon(on_disk_ ? on_disk_bytes_ : -1);
    return on_disk_;
  }

 private:
  Start& start_;
  fs::path path_;
  Clock::time_point begin_;
  Clock::time_point last_ = Clock::now();
  bool on_disk_ = start_.checkpoint.invocations > 0;  // a resumed run's checkpoint
  std::int64_t on_disk_bytes_ = start_.checkpoint.trials_csv_bytes;
};

// Renames trials.csv into place and removes the checkpoint of a complete run, or
// writes the checkpoint of an incomplete one. The reason a write failed, or "".
std::string SaveRunFiles(Start& start, Checkpointer& checkpoint,
                         const EngineResult& result) {
  try {
    if (!result.complete) {
      checkpoint.Write(result.state);
    } else {
      if (start.trials) start.trials->Commit();
      checkpoint.Remove();
    }
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

}  // namespace

std::span<const std::string> RunOutputNames() {
  static const std::vector<std::string> names = {
      "summary.csv",    "trials.csv", "trials.csv.partial", "report.md",
      "run.json",       "slopes.csv", "criteria.csv",       "directions.csv",
      "crlb.csv",       "yield.csv",  "rig_prediction.csv", "navigation.csv",
      "checkpoint.json"};
  return names;
}

void WriteRunFile(StudyRun& run, const RunStudyOptions& options, const std::string& name,
                  std::string content) {
  if (!options.out_dir.empty()) WriteFileAtomically(options.out_dir / name, content);
  run.files[name] = std::move(content);
}

StudyBlocks MakeStudyBlocks(std::span<const StudyPoint> points, std::int64_t block_size) {
  const std::int64_t size = block_size > 0 ? block_size : BlockSizeFor(points);
  return {MakePlan(points), BlockSchedule(TrialsOf(points), size)};
}

void CheckStudyDesign(const StudyConfig& study, std::span<const StudyPoint> points) {
  RequireSimulable(points);
  RequireIdentifiable(study, points, PointBounds(points));
}

RunFingerprint StudyFingerprint(const StudyConfig& study, std::int64_t block_size) {
  return {WriteStudyYaml(study), block_size, std::string(Version()),
          std::string(GitRevision()), StudyInputs(study)};
}

namespace {

// A gyroscope from a whole log costs more than drawing its samples: the fit integrates
// the log and iterates. Measured against Table 1 raw (0.88 ms a trial on one core,
// 2 x 26 x 4100 samples), on turntable_or_not.yaml: by integration 14.4 ms a trial
// (36 poses x 300 samples), by known-angle turns 3.35 ms (six faces x 1733, MSPM):
// 16.4 and 3.8 raw trials, so the gyroscope costs about 320 and 80 samples' work per
// rest sample beside the accelerometer's one.
constexpr double kIntegrationWorkPerSample = 320;
constexpr double kKnownAngleWorkPerSample = 80;
constexpr double kAggregateWorkPerPosition = 64;

// The work of one sensor's part of a trial [samples], as BlockSizeFor counts it.
double SensorWork(const StudyConfig& c, const SensorStudyConfig& sensor, double positions,
                  double samples) {
  if (sensor.integration) return kIntegrationWorkPerSample * samples;
  if (sensor.known_angle) return kKnownAngleWorkPerSample * samples;
  return c.noise_generation == sim::NoiseGeneration::kRaw
             ? samples
             : positions * kAggregateWorkPerPosition;
}

// The work of a trial of the costliest point [samples], as BlockSizeFor counts it.
double CostliestTrial(std::span<const StudyPoint> points) {
  double most = 0.0;
  for (const StudyPoint& p : points) {
    const StudyConfig& c = p.config;
    const auto positions = static_cast<double>(c.positions.directions.size());
    double samples = 0.0;
    if (c.positions.samples.empty()) {
      samples = positions * c.samples_per_position;
    } else {
      for (const int n : c.positions.samples) samples += n;
    }
    double work = 0.0;
    for (const SensorStudyConfig& sensor : c.sensors) {
      work += SensorWork(c, sensor, positions, samples);
    }
    most = std::max(most, work);
  }
  return std::max(most, 1.0);
}

}  // namespace

std::int64_t BlockSizeFor(std::span<const StudyPoint> points) {
  constexpr double kWorkPerBlock = 1 << 24;  // [samples]
  constexpr std::int64_t kMaxBlock = 256;
  const double fit = std::floor(kWorkPerBlock / CostliestTrial(points));
  return static_cast<std::int64_t>(std::clamp(fit, 1.0, double{kMaxBlock}));
}

std::int64_t BatchBlocksFor(std::span<const StudyPoint> points, std::int64_t block_size) {
  constexpr double kWorkPerBatch = 1 << 27;  // [samples]
  const double block = CostliestTrial(points) * static_cast<double>(block_size);
  return static_cast<std::int64_t>(std::max(1.0, std::floor(kWorkPerBatch / block)));
}

StudyRun RunStudyPoints(const StudyConfig& study, std::span<const StudyPoint> points,
                        const StudyLayout& layout, const RunStudyOptions& given) {
  RunStudyOptions options = given;
  if (options.block_size == 0) options.block_size = BlockSizeFor(points);
  const auto begin = Clock::now();
  const BlockSchedule schedule(TrialsOf(points), options.block_size);
  const std::vector<PlanPoint> plan = MakePlan(points);  // validates every point
  const std::vector<std::vector<SensorBounds>> bounds = PointBounds(points);
  RequireIdentifiable(study, points, bounds);
  Start start = StartRun(study, points, layout, schedule, options);
  Checkpointer checkpoint(start, options.out_dir, begin);
  const std::vector<std::int64_t> trials = TrialsOf(points);
  const std::int64_t total =
      std::accumulate(trials.begin(), trials.end(), std::int64_t{0});
  std::optional<Activity> activity;
  activity.emplace("running the trials (trials: " + std::to_string(total) +
                   " in all, over " + std::to_string(points.size()) +
                   " design point(s))");
  // A failed write (a full disk, say) stops the run at the last block written: the
  // state there is reported like an interrupted run's, and the reason kept.
  std::optional<EngineState> state_at_failure;
  std::string write_failure;
  // In an MPI job another rank's failure ends the run: the checkpoint keeps the
  // blocks merged before it, for --resume. The rank's failure is what the job
  // reports; should this write fail, the checkpoint written before it stays (the
  // last one --resume can continue).
  FailureObserver keep_merged_blocks;
  if (options.ranks > 1) {
    keep_merged_blocks = [&](const EngineState& state) {
      try {
        checkpoint.Write(state);
      } catch (const std::exception&) {
      }
    };
  }
  EngineResult result;
  try {
    result = RunPlan(
        plan,
        {.block_size = options.block_size,
         .threads = options.threads,
         .stop = options.stop,
         .remote = options.remote,
         .max_batch = BatchBlocksFor(points, options.block_size)},
        start.checkpoint.state,
        [&](const BlockSchedule::Block& b, const BlockResult& r,
            const EngineState& state) {
          try {
            if (!r.records.empty() && (start.trials || start.trials_text)) {
              const std::string rows = TrialRows(points[b.point], r);
              if (start.trials) start.trials->Write(rows);
              if (start.trials_text) *start.trials_text += rows;
            }
            if (options.on_progress) options.on_progress(TrialsDone(state), total);
            checkpoint.WriteEvery(options.checkpoint_interval_s, state);
          } catch (const std::exception&) {
            state_at_failure = state;
            throw;
          }
        },
        keep_merged_blocks);
  } catch (const std::exception& e) {
    if (!state_at_failure) throw;
    write_failure = e.what();
    result = {std::move(*state_at_failure), false, false};
  }
  activity.emplace(options.out_dir.empty()
                       ? std::string("keeping the results")
                       : "writing the results to '" + options.out_dir.string() + "'");
  StudyRun run;
  run.cleared_files = start.cleared_files;
  RunStudyOutcome& o = run.outcome;
  o.trials_requested = total;
  o.interrupted = result.stop_requested;
  o.complete = result.complete;
  o.invocations = start.checkpoint.invocations + 1;
  run.points = PointResults(study, points, bounds, result.state, o);
  if (write_failure.empty()) write_failure = SaveRunFiles(start, checkpoint, result);
  o.write_failure = write_failure;
  o.resumable = write_failure.empty() ? checkpoint.on_disk() : checkpoint.FallBack();
  o.wall_seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  o.total_wall_seconds = start.checkpoint.wall_seconds + o.wall_seconds;
  if (start.trials_text) run.files["trials.csv"] = std::move(*start.trials_text);
  WriteRunFile(run, options, "manifest.json",
               Manifest(study, options, run).dump(2) + "\n");
  WriteRunFile(run, options, "run.json", RunRecord(options, run.outcome).dump(2) + "\n");
  return run;
}

StudyRun RunMultiPointStudy(const StudyConfig& study, std::span<const StudyPoint> points,
                            const std::vector<std::string>& leading_names,
                            const RunStudyOptions& options) {
  StudyRun run = RunStudyPoints(study, points, {leading_names, true}, options);
  if (!CompletePoints(run).empty()) {
    WriteRunFile(run, options, "summary.csv",
                 SummaryCsv(run, leading_names, /*include_partial=*/false));
    WriteStudyTables(run, leading_names, /*include_partial=*/false, options);
  }
  return run;
}

std::string StudyPoint::Label() const {
  std::string label;
  for (const std::string& cell : cells) label += (label.empty() ? "" : ", ") + cell;
  return label;
}

std::vector<const PointResult*> CompletePoints(const StudyRun& run) {
  std::vector<const PointResult*> complete;
  for (const PointResult& p : run.points) {
    if (p.complete) complete.push_back(&p);
  }
  return complete;
}

std::string IncompleteRunNote(const StudyRun& run) {
  if (run.outcome.complete) return "";
  const std::vector<const PointResult*> complete = CompletePoints(run);
  std::ostringstream s;
  s << "\n**Interrupted**: " << complete.size() << " of " << run.points.size()
    << " points complete";
  for (std::size_t k = 0; k < complete.size(); ++k) {
    s << (k == 0 ? " (`" : ", `") << complete[k]->point->Label() << '`'
      << (k + 1 == complete.size() ? ")" : "");
  }
  s << "; only those are reported. ";
  if (!run.outcome.write_failure.empty()) {
    s << "The run stopped because a write failed (" << run.outcome.write_failure << "). ";
  }
  s << (run.outcome.resumable ? "Continue with the same command and `--resume`.\n"
                              : "Run the same command again to finish it.\n");
  return s.str();
}

std::string SummaryCsv(const StudyRun& run, std::span<const std::string> leading_names,
                       bool include_partial) {
  std::vector<SummaryRow> rows;
  LeadingColumns leading{{leading_names.begin(), leading_names.end()}, {}};
  for (const PointResult& p : run.points) {
    if (!p.complete && !include_partial) continue;
    rows.insert(rows.end(), p.rows.begin(), p.rows.end());
    leading.cells.insert(leading.cells.end(), p.rows.size(), p.point->cells);
  }
  std::ostringstream out;
  WriteSummaryCsv(out, rows, leading);
  return out.str();
}

}  // namespace mpcal::experiments
