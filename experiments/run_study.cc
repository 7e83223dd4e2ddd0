#include "experiments/run_study.h"

#include <chrono>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "experiments/build_info.h"
#include "experiments/output_files.h"
#include "experiments/progress.h"
#include "experiments/report.h"
#include "experiments/summary.h"

namespace mpcal::experiments {
namespace {

// trials.csv, streamed in trial order to a temporary file renamed when complete.
class TrialsWriter {
 public:
  TrialsWriter(const std::filesystem::path& path, const StudyConfig& config)
      : path_(path), temporary_(path.string() + ".partial"), out_(temporary_) {
    if (!out_) throw std::runtime_error("cannot write '" + temporary_.string() + "'");
    out_ << "trial,sensor,status,iterations";
    for (int j = 0; j < estimators::kNumParams; ++j) {
      const ParameterLabel l = LabelOf(sim::SensorKind::kAccelerometer, j);
      out_ << ',' << l.parameter << '_' << l.axis;
    }
    out_ << '\n';
    for (const SensorStudyConfig& s : config.sensors) kinds_.push_back(s.kind);
  }
  void Write(const std::vector<TrialRecord>& records) {
    for (const TrialRecord& r : records) {
      const sim::SensorKind kind = kinds_[static_cast<std::size_t>(r.sensor)];
      out_ << r.trial << ',' << SensorName(kind) << ',' << estimators::StatusName(r.status)
           << ',' << r.iterations;
      for (int j = 0; j < estimators::kNumParams; ++j) {
        const bool ok = r.status == estimators::Status::kConverged;
        out_ << ',' << (ok ? FormatNumber(r.xi[j] * LabelOf(kind, j).si_to_display) : "");
      }
      out_ << '\n';
    }
  }
  void Commit() {
    out_.close();
    if (!out_) throw std::runtime_error("cannot write '" + temporary_.string() + "'");
    std::filesystem::rename(temporary_, path_);
  }

 private:
  std::filesystem::path path_, temporary_;
  std::ofstream out_;
  std::vector<sim::SensorKind> kinds_;
};

nlohmann::json Manifest(const StudyConfig& config, const RunStudyOptions& options,
                        const RunStudyOutcome& outcome) {
  nlohmann::json m;
  m["mpcal_version"] = Version();
  m["git_revision"] = GitRevision();
  m["compiler"] = Compiler();
  m["build_type"] = BuildType();
  m["command"] = options.command_line;
  m["config_source"] = config.source;
  m["config_resolved"] = config.resolved_yaml;
  m["study"] = config.study;
  m["name"] = config.name;
  m["seed"] = config.seed;
  m["trials_requested"] = config.trials;
  m["trials_done"] = outcome.trials_done;
  m["interrupted"] = outcome.interrupted;
  m["block_size"] = options.block_size;
  m["threads"] = options.threads;
  m["wall_time_s"] = outcome.wall_seconds;
  m["trials_per_s"] =
      outcome.wall_seconds > 0 ? static_cast<double>(outcome.trials_done) / outcome.wall_seconds
                               : 0.0;
  return m;
}

}  // namespace

std::vector<SensorSetup> MakeSensorSetups(const StudyConfig& config) {
  std::vector<SensorSetup> setups;
  for (const SensorStudyConfig& s : config.sensors) {
    sim::GeneratorOptions g;
    g.sensor = s.kind;
    g.truth = {s.truth, s.noise};
    g.positions = config.positions;
    g.reference = s.reference;
    g.samples_per_position = config.samples_per_position;
    g.mode = config.noise_generation;
    setups.push_back({sim::Generator(g), s.method, std::abs(s.reference)});
  }
  return setups;
}

RunStudyOutcome RunStudy(const StudyConfig& config, const RunStudyOptions& options) {
  const std::vector<SensorSetup> setups = MakeSensorSetups(config);
  std::vector<estimators::Crlb> bounds;
  for (const SensorStudyConfig& s : config.sensors) bounds.push_back(SensorCrlb(config, s));
  EnsureDirectory(options.out_dir);
  std::optional<TrialsWriter> trials;
  if (config.write_trials) trials.emplace(options.out_dir / "trials.csv", config);

  MonteCarloOptions mc{config.seed, config.trials, options.block_size, options.threads,
                       config.write_trials, options.stop};
  ProgressBar progress(options.progress, config.trials, "trials");
  std::int64_t done = 0;
  const auto start = std::chrono::steady_clock::now();
  const MonteCarloResult result =
      RunMonteCarlo(setups, mc, [&](std::int64_t, const BlockResult& block) {
        if (trials) trials->Write(block.records);
        done += block.accumulator.trials;
        progress.Update(done);
      });
  RunStudyOutcome outcome;
  outcome.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.trials_done = result.accumulator.trials;
  outcome.interrupted = result.interrupted;
  if (trials) trials->Commit();

  std::vector<SummaryRow> rows;
  std::vector<SensorAccumulator> accumulators;
  for (std::size_t k = 0; k < config.sensors.size(); ++k) {
    const SensorAccumulator& acc = result.accumulator.sensors[k];
    const auto sensor_rows = BuildSummaryRows(config.sensors[k], acc, bounds[k]);
    rows.insert(rows.end(), sensor_rows.begin(), sensor_rows.end());
    accumulators.push_back(acc);
    outcome.failed_fits += acc.failed();
    outcome.total_fits += acc.ok() + acc.failed();
  }
  std::ostringstream summary;
  WriteSummaryCsv(summary, rows);
  WriteFileAtomically(options.out_dir / "summary.csv", summary.str());
  const ReportContext context{"Study `" + config.name + "`",
                              "Made by `" + options.command_line + "` (mpcal " +
                                  std::string(Version()) + ", " + std::string(GitRevision()) +
                                  ").",
                              config.trials, outcome.trials_done, outcome.interrupted};
  WriteFileAtomically(options.out_dir / "report.md",
                      RenderMonteCarloReport(context, config, rows, accumulators));
  WriteFileAtomically(options.out_dir / "manifest.json",
                      Manifest(config, options, outcome).dump(2) + "\n");
  return outcome;
}

std::string WriteCrlb(const StudyConfig& config, const std::filesystem::path& out_dir) {
  std::vector<CrlbRow> rows;
  for (const SensorStudyConfig& s : config.sensors) {
    const auto sensor_rows = BuildCrlbRows(s, SensorCrlb(config, s));
    rows.insert(rows.end(), sensor_rows.begin(), sensor_rows.end());
  }
  std::ostringstream csv;
  WriteCrlbCsv(csv, rows);
  EnsureDirectory(out_dir);
  WriteFileAtomically(out_dir / "crlb.csv", csv.str());
  return RenderCrlbTable(config, rows);
}

}  // namespace mpcal::experiments
