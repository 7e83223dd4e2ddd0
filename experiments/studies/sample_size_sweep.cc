// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/sample_size_sweep.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "experiments/config/parameter_labels.h"
#include "experiments/output/report.h"
#include "experiments/output/summary.h"
#include "experiments/studies/sensor_setup.h"
#include "sim/mean_covariance.h"

namespace mpcal::experiments {
namespace {

// Weighted least squares of log(rms) on log(N) over the points with an interval;
// weights 1/se^2 with se the standard error of log(rms) from its 95 % interval.
struct Slope {
  double value = 0.0, half_width = 0.0;
  int points = 0;
};
// What a slope is fitted to: the Monte Carlo RMS, or one of the two bounds.
enum class SlopeOf { kRms, kWhiteBound, kFullNoiseBound };

Slope FitSlope(const std::vector<const PointResult*>& points, std::size_t row,
               SlopeOf of) {
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  Slope s;
  const bool use_bound = of != SlopeOf::kRms;
  for (const PointResult* p : points) {
    const SummaryRow& r = p->rows[row];
    const std::optional<double> y = of == SlopeOf::kRms ? r.rms_error
                                    : of == SlopeOf::kWhiteBound
                                        ? r.bound.crlb_std
                                        : r.bound.crlb_full_noise_std;
    if (!y || *y <= 0) continue;
    double w = 1.0;
    if (!use_bound) {
      if (!r.relative_rms_ci_low_pct || !r.relative_rms_ci_high_pct ||
          *r.relative_rms_ci_low_pct <= 0)
        continue;
      const double se =
          std::log(*r.relative_rms_ci_high_pct / *r.relative_rms_ci_low_pct) / (2 * kZ95);
      if (!(se > 0)) continue;
      w = 1.0 / (se * se);
    }
    const double x = std::log(static_cast<double>(p->point->config.samples_per_position));
    const double ly = std::log(*y);
    sw += w;
    sx += w * x;
    sy += w * ly;
    sxx += w * x * x;
    sxy += w * x * ly;
    ++s.points;
  }
  const double d = sw * sxx - sx * sx;
  if (s.points < 2 || !(d > 0)) return {0, 0, 0};
  s.value = (sw * sxy - sx * sy) / d;
  s.half_width = use_bound ? 0.0 : kZ95 * std::sqrt(sw / d);
  return s;
}

std::string SlopesCsv(const std::vector<const PointResult*>& points) {
  std::ostringstream out;
  constexpr std::string_view kColumns[] = {
      "sensor",        "parameter",  "axis",
      "points",        "slope",      "slope_ci_low",
      "slope_ci_high", "crlb_slope", "crlb_full_noise_slope"};
  WriteCsvHeader(out, kColumns);
  for (std::size_t k = 0; k < points.front()->rows.size(); ++k) {
    const SummaryRow& r = points.front()->rows[k];
    const Slope mc = FitSlope(points, k, SlopeOf::kRms),
                bound = FitSlope(points, k, SlopeOf::kWhiteBound),
                full = FitSlope(points, k, SlopeOf::kFullNoiseBound);
    const bool ok = mc.points >= 2;
    out << r.bound.sensor << ',' << r.bound.label.parameter << ',' << r.bound.label.axis
        << ',' << mc.points << ',' << (ok ? FormatNumber(mc.value) : "") << ','
        << (ok ? FormatNumber(mc.value - mc.half_width) : "") << ','
        << (ok ? FormatNumber(mc.value + mc.half_width) : "") << ','
        << (bound.points >= 2 ? FormatNumber(bound.value) : "") << ','
        << (full.points >= 2 ? FormatNumber(full.value) : "") << '\n';
  }
  return out.str();
}

// The header cell of a row's parameter: "accel bias x".
std::string ColumnName(const SummaryRow& r) {
  return std::string(r.bound.sensor.substr(0, 5)) + ' ' +
         std::string(r.bound.label.parameter.substr(0, 5)) + ' ' +
         std::string(r.bound.label.axis);
}

// The RMS error (white-noise CRLB) of every parameter against N, in its unit.
void AbsoluteTable(std::ostringstream& s, const std::vector<const PointResult*>& points) {
  const std::vector<SummaryRow>& first = points.front()->rows;
  s << "\nRMS error (CRLB under white noise) in each parameter's unit:\n\n| N |";
  for (const SummaryRow& r : first) {
    const std::string_view unit = r.bound.label.unit;
    s << ' ' << ColumnName(r) << (unit == "1" ? "" : ", " + std::string(unit)) << " |";
  }
  s << "\n|---|";
  for (std::size_t k = 0; k < first.size(); ++k) s << "---|";
  s << '\n';
  for (const PointResult* p : points) {
    s << "| " << p->point->Label() << " |";
    for (const SummaryRow& r : p->rows) {
      s << ' ' << ThreeDigits(r.rms_error) << " (" << ThreeDigits(r.bound.crlb_std)
        << ") |";
    }
    s << '\n';
  }
}

// Each sensor's yield against its spec at every N, when it has one.
void YieldTable(std::ostringstream& s, const StudyConfig& config,
                const std::vector<const PointResult*>& points) {
  for (std::size_t k = 0; k < config.sensors.size(); ++k) {
    if (!config.sensors[k].has_spec()) continue;
    s << "\nYield of the " << SensorName(config.sensors[k].kind)
      << ": the share of trials with every limited parameter within the spec (a "
         "failed fit is out), % (exact 95 % interval):\n\n| N | yield |\n|---|---|\n";
    for (const PointResult* p : points) {
      s << "| " << p->point->Label() << " | "
        << JointYieldCell(p->point->config.sensors[k], p->accumulator.sensors[k])
        << " |\n";
    }
  }
}

// report.md: relative RMS [%] of every parameter against N, the same absolute, the
// yields, then the slopes.
std::string Report(const StudyConfig& config, const RunStudyOptions& options,
                   const StudyRun& run, const std::string& slopes_csv) {
  const std::vector<const PointResult*> points = CompletePoints(run);
  const bool correlated = std::any_of(
      config.sensors.begin(), config.sensors.end(),
      [](const SensorStudyConfig& c) { return sim::CorrelatesPositions(c.noise); });
  std::ostringstream s;
  s << "# Study `" << config.name << "` (sample_size_sweep)\n\n"
    << MadeBy(options.study_command) << " Trials per point: " << config.trials
    << "; positions `" << config.positions.name << "`.\n\nRelative RMS error, % "
    << (correlated
            ? "(relative CRLB under white noise, %; under the whole noise model, %)"
            : "(relative CRLB, %)")
    << ":\n\n| N |";
  const std::vector<SummaryRow>& first = points.front()->rows;
  for (const SummaryRow& r : first) s << ' ' << ColumnName(r) << " |";
  s << "\n|---|";
  for (std::size_t k = 0; k < first.size(); ++k) s << "---|";
  s << '\n';
  for (const PointResult* p : points) {
    s << "| " << p->point->Label() << " |";
    for (const SummaryRow& r : p->rows) {
      s << ' ' << FormatNumber(r.relative_rms_pct).substr(0, 6) << " ("
        << FormatNumber(r.bound.relative_crlb_pct).substr(0, 6);
      if (correlated) {
        s << "; " << FormatNumber(r.bound.relative_crlb_full_noise_pct).substr(0, 6);
      }
      s << ") |";
    }
    s << '\n';
  }
  AbsoluteTable(s, points);
  YieldTable(s, config, points);
  s << "\nLog-log slope of the RMS error against N (weighted least squares over the "
       "grid, 95 % interval; -0.5 is the 1/sqrt(N) law):\n\n```\n"
    << slopes_csv << "```\n"
    << IncompleteRunNote(run);
  return s.str();
}

}  // namespace

std::vector<StudyPoint> SampleSizeSweepStudyPoints(const StudyConfig& config) {
  const auto& sweep = config.As<SampleSizeSweepStudy>();
  const std::vector<int> at = TrialsAtSamplesPerPosition(sweep);
  std::vector<StudyPoint> points;
  for (std::size_t k = 0; k < sweep.samples_per_position.size(); ++k) {
    StudyPoint p{{std::to_string(sweep.samples_per_position[k])}, config, false};
    p.config.samples_per_position = sweep.samples_per_position[k];
    p.config.seed = PointSeed(config.seed, k);
    p.keep_trials =
        std::find(at.begin(), at.end(), p.config.samples_per_position) != at.end();
    points.push_back(std::move(p));
  }
  return points;
}

std::vector<std::string> SampleSizeSweepLeadingNames() {
  return {"samples_per_position"};
}

StudyRun RunSampleSizeSweep(const StudyConfig& config, const RunStudyOptions& options) {
  const std::vector<StudyPoint> points = SampleSizeSweepStudyPoints(config);
  StudyRun run =
      RunMultiPointStudy(config, points, SampleSizeSweepLeadingNames(), options);
  const std::vector<const PointResult*> complete = CompletePoints(run);
  if (!complete.empty()) {
    const std::string slopes = SlopesCsv(complete);
    WriteRunFile(run, options, "slopes.csv", slopes);
    WriteRunFile(run, options, "report.md", Report(config, options, run, slopes));
  }
  return run;
}

}  // namespace mpcal::experiments
