// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/parameter_sweep.h"

#include <algorithm>
#include <sstream>

#include "experiments/config/parameter_labels.h"
#include "experiments/config/sweep_points.h"
#include "experiments/output/report.h"

namespace mpcal::experiments {
namespace {

// The leading cells of a point: its value, and its method when the sweep has
// methods.
std::vector<std::string> Cells(const SweepPoint& p) {
  if (!p.method) return {p.value};
  return {p.value, std::string(estimators::MethodName(*p.method))};
}

// Sensor k's key parameters at every point in their units, and its yield when a
// point gives it a spec.
void AbsoluteTable(std::ostringstream& s, const ParameterSweepStudy& sweep,
                   const StudyRun& run, std::size_t k) {
  const std::vector<const PointResult*> points = CompletePoints(run);
  const std::string_view name = SensorName(points.front()->point->config.sensors[k].kind);
  const bool yields = std::any_of(
      points.begin(), points.end(),
      [&](const PointResult* p) { return p->point->config.sensors[k].has_spec(); });
  s << "\nRMS error (CRLB) in each parameter's unit"
    << (yields ? "; yield: the share of trials with every limited parameter within "
                 "the spec (a failed fit is out), % (exact 95 % interval)"
               : "")
    << ":\n\n| " << SweepColumn(sweep) << " | method"
    << KeyParameterAbsoluteHeader(points.front()->rows, name)
    << (yields ? " | yield" : "") << " |\n|---|---|---|---|---|" << (yields ? "---|" : "")
    << '\n';
  for (const PointResult* p : points) {
    const SensorStudyConfig& used = p->point->config.sensors[k];
    s << "| " << p->point->cells.front() << " | " << MethodLabel(used.kind, used.method)
      << KeyParameterAbsoluteCells(p->rows, name);
    if (yields) s << " | " << JointYieldCell(used, p->accumulator.sensors[k]);
    s << " |\n";
  }
}

std::string Report(const StudyConfig& config, const RunStudyOptions& options,
                   const StudyRun& run) {
  const auto& sweep = config.As<ParameterSweepStudy>();
  std::ostringstream s;
  s << "# Study `" << config.name << "` (parameter_sweep)\n\n"
    << MadeBy(options.study_command) << " Swept: ";
  for (std::size_t k = 0; k < sweep.keys.size(); ++k) {
    s << (k ? ", `" : "`") << sweep.keys[k] << '`';
  }
  s << ". Trials per point: " << config.trials << "; positions `" << config.positions.name
    << "`, " << config.samples_per_position
    << " samples per position. Relative RMS, % (relative CRLB of the ideal rig and "
       "white noise, %).\n";
  // A point's sensors are the study's, in the same order.
  for (std::size_t k = 0; k < config.sensors.size(); ++k) {
    const std::string_view name = SensorName(config.sensors[k].kind);
    s << "\n## " << name << "\n\n| " << SweepColumn(sweep)
      << " | method | SF_x | b_x | θ_zx | max RMS/CRLB | failed |\n"
         "|---|---|---|---|---|---|---|\n";
    for (const PointResult* pr : CompletePoints(run)) {
      const PointResult& p = *pr;
      const SensorStudyConfig& used = p.point->config.sensors[k];
      s << "| " << p.point->cells.front() << " | " << MethodLabel(used.kind, used.method)
        << KeyParameterCells(p.rows, name) << " | "
        << FormatRatio(WorstRmsToCrlb(p.rows, name)) << " | " << FailedFits(p.rows, name)
        << " |\n";
    }
    AbsoluteTable(s, sweep, run, k);
  }
  s << IncompleteRunNote(run);
  return s.str();
}

}  // namespace

std::vector<StudyPoint> ParameterSweepStudyPoints(const StudyConfig& config) {
  std::vector<StudyPoint> points;
  for (SweepPoint& p : ParameterSweepPoints(config)) {
    points.push_back({Cells(p), std::move(p.config), config.write_trials});
  }
  return points;
}

std::vector<std::string> ParameterSweepLeadingNames(const StudyConfig& config) {
  const auto& sweep = config.As<ParameterSweepStudy>();
  std::vector<std::string> leading = {SweepColumn(sweep)};
  if (!sweep.methods.empty()) leading.push_back("method");
  return leading;
}

StudyRun RunParameterSweep(const StudyConfig& config, const RunStudyOptions& options) {
  const std::vector<StudyPoint> points = ParameterSweepStudyPoints(config);
  StudyRun run =
      RunMultiPointStudy(config, points, ParameterSweepLeadingNames(config), options);
  if (!CompletePoints(run).empty()) {
    WriteRunFile(run, options, "report.md", Report(config, options, run));
  }
  return run;
}

}  // namespace mpcal::experiments
