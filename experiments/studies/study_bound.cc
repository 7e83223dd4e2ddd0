// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/study_bound.h"

#include <algorithm>
#include <sstream>
#include <vector>

#include "estimators/base/atomic_files.h"
#include "estimators/base/number_format.h"
#include "experiments/studies/run_study.h"
#include "experiments/studies/sensor_setup.h"
#include "sim/position_set.h"

namespace mpcal::experiments {
namespace {

// The rows of every point, each led by its point's cells.
template <class Row>
LeadingColumns LeadingOf(const std::vector<std::string>& names,
                         const std::vector<BoundTable>& points,
                         std::vector<Row> BoundTable::*rows, std::vector<Row>& all) {
  LeadingColumns leading{.names = names, .cells = {}};
  for (const BoundTable& p : points) {
    for (const Row& r : p.*rows) {
      all.push_back(r);
      leading.cells.push_back(p.cells);
    }
  }
  return leading;
}

bool PointsShareThePositions(const std::vector<StudyPoint>& points) {
  return std::all_of(points.begin(), points.end(), [&](const StudyPoint& p) {
    return p.config.positions.directions == points.front().config.positions.directions;
  });
}

std::vector<BoundTable> BoundsAt(const std::vector<StudyPoint>& points) {
  std::vector<BoundTable> tables;
  for (const StudyPoint& p : points) {
    BoundTable table{.cells = p.cells, .rows = StudyCrlbRows(p.config), .criteria = {}};
    for (const SensorStudyConfig& s : p.config.sensors) {
      table.criteria.push_back(BuildCriteriaRow(p.config, s, p.config.positions.name));
    }
    tables.push_back(std::move(table));
  }
  return tables;
}

std::string DirectionsCsv(const std::vector<std::string>& names,
                          const std::vector<StudyPoint>& points) {
  std::ostringstream out;
  for (const std::string& name : names) out << name << ',';
  out << "x,y,z\n";
  for (const StudyPoint& p : points) {
    for (const Eigen::Vector3d& u : p.config.positions.directions) {
      for (const std::string& cell : p.cells) out << cell << ',';
      out << FormatNumber(u.x()) << ',' << FormatNumber(u.y()) << ','
          << FormatNumber(u.z()) << '\n';
    }
  }
  return out.str();
}

// Every sensor's rows of its bounds by `bounds_of`, in the study's order.
std::vector<CrlbRow> RowsOf(const StudyConfig& config,
                            SensorBounds (*bounds_of)(const StudyConfig&,
                                                      const SensorStudyConfig&)) {
  std::vector<CrlbRow> rows;
  for (const SensorStudyConfig& s : config.sensors) {
    const auto sensor_rows = BuildCrlbRows(s, bounds_of(config, s));
    rows.insert(rows.end(), sensor_rows.begin(), sensor_rows.end());
  }
  return rows;
}

}  // namespace

std::vector<CrlbRow> StudyCrlbRows(const StudyConfig& config) {
  return RowsOf(config, SensorBoundsOf);
}

std::vector<CrlbRow> StudyEstimatorRows(const StudyConfig& config) {
  return RowsOf(config, SensorEstimatorBounds);
}

std::vector<BoundTable> StudyPointBounds(const StudyConfig& config) {
  return BoundsAt(StudyPoints(config));
}

std::string StudyCrlbCsv(const StudyConfig& config) {
  const std::vector<BoundTable> points = StudyPointBounds(config);
  std::vector<CrlbRow> rows;
  const LeadingColumns leading =
      LeadingOf(StudyLeadingNames(config), points, &BoundTable::rows, rows);
  std::ostringstream csv;
  WriteCrlbCsv(csv, rows, leading);
  return csv.str();
}

std::vector<std::string> StudyBoundFiles(const StudyConfig& config) {
  std::vector<std::string> files = {"crlb.csv", "criteria.csv", "positions.csv"};
  if (!PointsShareThePositions(StudyPoints(config))) files.push_back("directions.csv");
  return files;
}

std::string WriteStudyBound(const StudyConfig& config,
                            const std::filesystem::path& out_dir) {
  RequireNoMountingRotation(config);
  const std::vector<std::string> names = StudyLeadingNames(config);
  const std::vector<StudyPoint> study_points = StudyPoints(config);
  const std::vector<BoundTable> points = BoundsAt(study_points);
  const std::string table = RenderCrlbTable(config, names, points);
  if (out_dir.empty()) return table;
  std::vector<CrlbRow> rows;
  const LeadingColumns rows_leading = LeadingOf(names, points, &BoundTable::rows, rows);
  std::vector<CriteriaRow> criteria;
  const LeadingColumns criteria_leading =
      LeadingOf(names, points, &BoundTable::criteria, criteria);
  std::ostringstream csv, criteria_csv;
  WriteCrlbCsv(csv, rows, rows_leading);
  WriteCriteriaCsv(criteria_csv, criteria, criteria_leading);
  EnsureDirectory(out_dir);
  WriteFileAtomically(out_dir / "crlb.csv", csv.str());
  WriteFileAtomically(out_dir / "criteria.csv", criteria_csv.str());
  // The mounts in the order the study visits them, as `positions:` reads them back:
  // under drift their order changes the bound, and this is the file to reorder.
  WriteFileAtomically(
      out_dir / "positions.csv",
      sim::PositionSetCsv(config.positions.directions,
                          "positions " + config.positions.name + " of study " +
                              config.name + ", in the order visited",
                          config.positions.samples));
  if (!PointsShareThePositions(study_points)) {
    WriteFileAtomically(out_dir / "directions.csv", DirectionsCsv(names, study_points));
  }
  return table;
}

}  // namespace mpcal::experiments
