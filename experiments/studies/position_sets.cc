// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/position_sets.h"

#include <cmath>
#include <sstream>

#include "estimators/design/design_scores.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/output/report.h"
#include "experiments/output/summary.h"
#include "experiments/studies/sensor_setup.h"
#include "sim/position_set.h"

namespace mpcal::experiments {

std::vector<StudyPoint> PositionSetsStudyPoints(const StudyConfig& config) {
  const auto& study = config.As<PositionSetsStudy>();
  std::vector<StudyPoint> points;
  for (std::size_t k = 0; k < study.sets.size(); ++k) {
    StudyPoint p{{study.sets[k].name}, config, false};
    p.config.positions = study.sets[k];
    if (study.total_samples) {
      p.config.samples_per_position = SharedSamples(*study.total_samples, study.sets[k]);
    }
    p.config.seed = PointSeed(config.seed, k);
    p.keep_trials = config.write_trials;
    points.push_back(std::move(p));
  }
  return points;
}

namespace {

std::vector<CriteriaRow> Criteria(const std::vector<StudyPoint>& points) {
  std::vector<CriteriaRow> rows;
  for (const StudyPoint& p : points) {
    for (const SensorStudyConfig& s : p.config.sensors) {
      rows.push_back(BuildCriteriaRow(p.config, s, p.Label()));
    }
  }
  return rows;
}

std::string DirectionsCsv(const std::vector<StudyPoint>& points) {
  std::ostringstream out;
  out << "position_set,x,y,z\n";
  for (const StudyPoint& p : points) {
    for (const Eigen::Vector3d& u : p.config.positions.directions) {
      out << p.Label() << ',' << FormatNumber(u.x()) << ',' << FormatNumber(u.y()) << ','
          << FormatNumber(u.z()) << '\n';
    }
  }
  return out.str();
}

std::string Report(const StudyConfig& config, const RunStudyOptions& options,
                   const StudyRun& run) {
  const auto& study = config.As<PositionSetsStudy>();
  std::ostringstream s;
  s << "# Study `" << config.name << "` (position_sets)\n\n"
    << MadeBy(options.study_command) << " Trials per set: " << config.trials << "; ";
  if (study.total_samples) {
    s << "equal total samples " << *study.total_samples;
  } else {
    s << "equal samples per position " << config.samples_per_position;
  }
  s << ". Criteria: scaled information (estimators/design/design_scores.h): A smaller "
       "and D "
       "larger "
       "is better. Relative RMS, % (relative CRLB, %).\n";
  for (const SensorStudyConfig& sensor : config.sensors) {
    const std::string_view name = SensorName(sensor.kind);
    s << "\n## " << name << " (" << MethodLabel(sensor.kind, sensor.method) << ")\n\n"
      << "| set | positions | N | rank | unobservable | A | D | SF_x | b_x | θ_zx | max "
         "RMS/CRLB "
         "| failed |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const PointResult* pr : CompletePoints(run)) {
      const PointResult& p = *pr;
      const std::string label = p.point->Label();
      const estimators::DesignScores sc =
          BuildCriteriaRow(p.point->config, sensor, label).scores;
      std::string unobservable;
      for (std::string_view u : sc.unobservable) {
        unobservable += u;
        unobservable += ' ';
      }
      s << "| `" << label << "` | " << p.point->config.positions.directions.size()
        << " | " << p.point->config.samples_per_position << " | " << sc.rank << " | "
        << (unobservable.empty() ? "–" : unobservable) << " | "
        << (sc.criteria ? FormatNumber(sc.criteria->a) : "–") << " | "
        << (sc.criteria ? FormatNumber(sc.criteria->d) : "–")
        << KeyParameterCells(p.rows, name) << " | "
        << FormatRatio(WorstRmsToCrlb(p.rows, name)) << " | " << FailedFits(p.rows, name)
        << " |\n";
    }
  }
  s << IncompleteRunNote(run);
  return s.str();
}

}  // namespace

std::vector<std::string> PositionSetsLeadingNames() { return {"position_set"}; }

StudyRun RunPositionSets(const StudyConfig& config, const RunStudyOptions& options) {
  const std::vector<StudyPoint> points = PositionSetsStudyPoints(config);
  std::ostringstream criteria;
  WriteCriteriaCsv(criteria, Criteria(points));
  const std::string directions = DirectionsCsv(points);
  StudyRun run = RunMultiPointStudy(config, points, PositionSetsLeadingNames(), options);
  WriteRunFile(run, options, "criteria.csv", criteria.str());
  WriteRunFile(run, options, "directions.csv", directions);
  if (!CompletePoints(run).empty()) {
    WriteRunFile(run, options, "report.md", Report(config, options, run));
  }
  return run;
}

}  // namespace mpcal::experiments
