#include "experiments/sample_size_sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "experiments/build_info.h"
#include "experiments/output_files.h"
#include "experiments/parameter_table.h"
#include "experiments/progress.h"
#include "experiments/summary.h"

namespace mpcal::experiments {
namespace {

constexpr double kZ95 = 1.959963984540054;

struct PointRows {
  int samples = 0;
  std::vector<SummaryRow> rows;  // sensors x parameters
};

// Weighted least squares of log(rms) on log(N) over the points with an interval;
// weights 1/se^2 with se the standard error of log(rms) from its 95 % interval.
struct Slope {
  double value = 0.0, half_width = 0.0;
  int points = 0;
};
Slope FitSlope(const std::vector<PointRows>& points, std::size_t row,
               bool use_bound) {
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  Slope s;
  for (const PointRows& p : points) {
    const SummaryRow& r = p.rows[row];
    const std::optional<double> y = use_bound ? r.bound.crlb_std : r.rms_error;
    if (!y || *y <= 0) continue;
    double w = 1.0;
    if (!use_bound) {
      if (!r.relative_rms_ci_low_pct || !r.relative_rms_ci_high_pct ||
          *r.relative_rms_ci_low_pct <= 0) continue;
      const double se = std::log(*r.relative_rms_ci_high_pct / *r.relative_rms_ci_low_pct) /
                        (2 * kZ95);
      if (!(se > 0)) continue;
      w = 1.0 / (se * se);
    }
    const double x = std::log(static_cast<double>(p.samples)), ly = std::log(*y);
    sw += w; sx += w * x; sy += w * ly; sxx += w * x * x; sxy += w * x * ly;
    ++s.points;
  }
  const double d = sw * sxx - sx * sx;
  if (s.points < 2 || !(d > 0)) return {0, 0, 0};
  s.value = (sw * sxy - sx * sy) / d;
  s.half_width = use_bound ? 0.0 : kZ95 * std::sqrt(sw / d);
  return s;
}

std::string SlopesCsv(const std::vector<PointRows>& points) {
  std::ostringstream out;
  out << "sensor,parameter,axis,points,slope,slope_ci_low,slope_ci_high,crlb_slope\n";
  for (std::size_t k = 0; k < points.front().rows.size(); ++k) {
    const SummaryRow& r = points.front().rows[k];
    const Slope mc = FitSlope(points, k, false), bound = FitSlope(points, k, true);
    const bool ok = mc.points >= 2;
    out << r.bound.sensor << ',' << r.bound.label.parameter << ',' << r.bound.label.axis << ','
        << mc.points << ',' << (ok ? FormatNumber(mc.value) : "") << ','
        << (ok ? FormatNumber(mc.value - mc.half_width) : "") << ','
        << (ok ? FormatNumber(mc.value + mc.half_width) : "") << ','
        << (bound.points >= 2 ? FormatNumber(bound.value) : "") << '\n';
  }
  return out.str();
}

std::string SummaryCsv(const std::vector<PointRows>& points) {
  std::vector<SummaryRow> rows;
  LeadingColumn n{"samples_per_position", {}};
  for (const PointRows& p : points) {
    rows.insert(rows.end(), p.rows.begin(), p.rows.end());
    n.values.insert(n.values.end(), p.rows.size(), std::to_string(p.samples));
  }
  std::ostringstream out;
  WriteSummaryCsv(out, rows, n);
  return out.str();
}

// report.md: relative RMS [%] of every parameter against N, then the slopes.
std::string Report(const StudyConfig& config, const RunStudyOptions& options,
                   const std::vector<PointRows>& points, const std::string& slopes_csv) {
  std::ostringstream s;
  s << "# Study `" << config.name << "` (sample_size_sweep)\n\nMade by `"
    << options.command_line << "` (mpcal " << Version() << ", " << GitRevision()
    << "). Trials per point: " << config.trials << "; positions `" << config.positions.name
    << "`.\n\nRelative RMS error, % (relative CRLB, %):\n\n| N |";
  const std::vector<SummaryRow>& first = points.front().rows;
  for (const SummaryRow& r : first) {
    s << ' ' << r.bound.sensor.substr(0, 5) << ' ' << r.bound.label.parameter.substr(0, 5)
      << ' ' << r.bound.label.axis << " |";
  }
  s << "\n|---|";
  for (std::size_t k = 0; k < first.size(); ++k) s << "---|";
  s << '\n';
  for (const PointRows& p : points) {
    s << "| " << p.samples << " |";
    for (const SummaryRow& r : p.rows) {
      s << ' ' << FormatNumber(r.relative_rms_pct).substr(0, 6) << " ("
        << FormatNumber(r.bound.relative_crlb_pct).substr(0, 6) << ") |";
    }
    s << '\n';
  }
  s << "\nLog-log slope of the RMS error against N (weighted least squares over the "
       "grid, 95 % interval; -0.5 is the 1/sqrt(N) law):\n\n```\n" << slopes_csv << "```\n";
  return s.str();
}

}  // namespace

std::uint64_t SweepPointSeed(std::uint64_t seed, std::size_t point) {
  return (seed + static_cast<std::uint64_t>(point) * 0x9E3779B9u) & 0xFFFFFFFFu;
}

RunStudyOutcome RunSampleSizeSweep(const StudyConfig& config, const RunStudyOptions& options) {
  const std::vector<int>& grid = config.sweep_samples_per_position;
  EnsureDirectory(options.out_dir);
  const std::filesystem::path trials_partial = options.out_dir / "trials.csv.partial";
  std::ofstream trials(trials_partial, std::ios::binary | std::ios::trunc);
  WriteTrialsCsvHeader(trials, "samples_per_position");
  ProgressBar progress(options.progress,
                       config.trials * static_cast<std::int64_t>(grid.size()), "trials");
  RunStudyOutcome outcome;
  std::vector<PointRows> points;
  const auto begin = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < grid.size() && !outcome.interrupted; ++k) {
    StudyConfig point = config;
    point.samples_per_position = grid[k];
    const auto& at = config.trials_at_samples_per_position;
    const bool keep = std::find(at.begin(), at.end(), grid[k]) != at.end();
    const std::vector<SensorSetup> setups = MakeSensorSetups(point);
    const MonteCarloOptions mc{SweepPointSeed(config.seed, k), config.trials,
                               options.block_size, options.threads, 0, keep, options.stop};
    const std::string n = std::to_string(grid[k]);
    const MonteCarloResult result = RunMonteCarlo(
        setups, mc, [&](std::int64_t, const BlockResult& r, const StudyAccumulator& so_far) {
          for (const TrialRecord& t : r.records) {
            WriteTrialsCsvRow(trials, t, config.sensors[static_cast<std::size_t>(t.sensor)].kind, n);
          }
          progress.Update(outcome.trials_done + so_far.trials);
        });
    outcome.interrupted = result.interrupted;
    if (result.interrupted) break;  // a grid point is reported whole or not at all
    outcome.trials_done += result.accumulator.trials;
    PointRows rows{grid[k], {}};
    for (std::size_t s = 0; s < config.sensors.size(); ++s) {
      const SensorAccumulator& acc = result.accumulator.sensors[s];
      const auto sensor_rows =
          BuildSummaryRows(point.sensors[s], acc, SensorCrlb(point, point.sensors[s]));
      rows.rows.insert(rows.rows.end(), sensor_rows.begin(), sensor_rows.end());
      outcome.failed_fits += acc.failed();
      outcome.total_fits += acc.ok() + acc.failed();
    }
    points.push_back(std::move(rows));
  }
  outcome.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  outcome.failure_threshold_exceeded =
      static_cast<double>(outcome.failed_fits) >
      config.max_failure_fraction * static_cast<double>(outcome.total_fits);
  trials.close();
  std::filesystem::rename(trials_partial, options.out_dir / "trials.csv");
  if (points.empty()) return outcome;
  const std::string slopes = SlopesCsv(points);
  WriteFileAtomically(options.out_dir / "summary.csv", SummaryCsv(points));
  WriteFileAtomically(options.out_dir / "slopes.csv", slopes);
  WriteFileAtomically(options.out_dir / "report.md", Report(config, options, points, slopes));
  nlohmann::json m = {{"mpcal_version", Version()},      {"git_revision", GitRevision()},
                      {"compiler", Compiler()},          {"command", options.command_line},
                      {"config_resolved", config.resolved_yaml},
                      {"study", config.study},           {"seed", config.seed},
                      {"grid_points_done", points.size()},
                      {"trials_done", outcome.trials_done},
                      {"interrupted", outcome.interrupted}, {"threads", options.threads},
                      {"wall_time_s", outcome.wall_seconds}};
  WriteFileAtomically(options.out_dir / "manifest.json", m.dump(2) + "\n");
  return outcome;
}

}  // namespace mpcal::experiments
