// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/monte_carlo_study.h"

#include <sstream>

#include "estimators/base/atomic_files.h"
#include "experiments/output/navigation_table.h"
#include "experiments/output/report.h"
#include "experiments/studies/sensor_setup.h"
#include "experiments/studies/study_tables.h"

namespace mpcal::experiments {

std::vector<StudyPoint> MonteCarloStudyPoints(const StudyConfig& config) {
  return {StudyPoint{.cells = {}, .config = config, .keep_trials = config.write_trials}};
}

StudyRun RunMonteCarloStudy(const StudyConfig& config, const RunStudyOptions& options) {
  const std::vector<StudyPoint> points = MonteCarloStudyPoints(config);
  const StudyRun run = RunStudyPoints(
      config, points, {.leading_names = {}, .trials_file = config.write_trials}, options);
  const PointResult& result = run.points.front();
  WriteFileAtomically(options.out_dir / "summary.csv",
                      SummaryCsv(run, {}, /*include_partial=*/true));
  WriteStudyTables(run, {}, /*include_partial=*/true, options.out_dir);
  std::vector<SensorAccumulator> accumulators(
      result.accumulator.sensors.begin(),
      result.accumulator.sensors.begin() +
          static_cast<std::ptrdiff_t>(config.sensors.size()));
  const ReportContext context{"Study `" + config.name + "`",
                              MadeBy(options.study_command), config.trials,
                              run.outcome.trials_done, !run.outcome.complete};
  std::string report = RenderMonteCarloReport(context, config, result.rows, accumulators);
  if (const auto plan = NavigationPlanOf(config)) {
    const std::vector<NavigationRow> rows =
        BuildNavigationRows(*plan, result.accumulator.navigation);
    std::ostringstream csv;
    WriteNavigationCsv(csv, rows);
    WriteFileAtomically(options.out_dir / "navigation.csv", csv.str());
    report += RenderNavigationSection(*plan, rows);
  }
  WriteFileAtomically(options.out_dir / "report.md", report);
  return run;
}

}  // namespace mpcal::experiments
