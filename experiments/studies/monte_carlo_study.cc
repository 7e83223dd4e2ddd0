// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/monte_carlo_study.h"

#include <sstream>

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
  StudyRun run = RunStudyPoints(
      config, points, {.leading_names = {}, .trials_file = config.write_trials}, options);
  const PointResult& result = run.points.front();
  WriteRunFile(run, options, "summary.csv",
               SummaryCsv(run, {}, /*include_partial=*/true));
  WriteStudyTables(run, {}, /*include_partial=*/true, options);
  std::vector<SensorAccumulator> accumulators(
      result.accumulator.sensors.begin(),
      result.accumulator.sensors.begin() +
          static_cast<std::ptrdiff_t>(config.sensors.size()));
  const ReportContext context{"Study `" + config.name + "`",
                              MadeBy(options.study_command),
                              config.trials,
                              run.outcome.trials_done,
                              !run.outcome.complete,
                              run.outcome.write_failure};
  std::string report = RenderMonteCarloReport(context, config, result.rows, accumulators);
  if (const auto plan = NavigationPlanOf(config)) {
    const std::vector<NavigationRow> rows =
        BuildNavigationRows(*plan, result.accumulator.navigation);
    std::ostringstream csv;
    WriteNavigationCsv(csv, rows);
    WriteRunFile(run, options, "navigation.csv", csv.str());
    report += RenderNavigationSection(*plan, rows);
  }
  WriteRunFile(run, options, "report.md", std::move(report));
  return run;
}

}  // namespace mpcal::experiments
