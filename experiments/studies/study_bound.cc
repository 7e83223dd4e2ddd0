// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/study_bound.h"

#include <sstream>
#include <vector>

#include "estimators/base/atomic_files.h"
#include "experiments/output/report.h"
#include "experiments/output/summary.h"
#include "experiments/studies/sensor_setup.h"
#include "sim/position_set.h"

namespace mpcal::experiments {

std::vector<CrlbRow> StudyCrlbRows(const StudyConfig& config) {
  std::vector<CrlbRow> rows;
  for (const SensorStudyConfig& s : config.sensors) {
    const auto sensor_rows = BuildCrlbRows(s, SensorBoundsOf(config, s));
    rows.insert(rows.end(), sensor_rows.begin(), sensor_rows.end());
  }
  return rows;
}

std::string WriteStudyBound(const StudyConfig& config,
                            const std::filesystem::path& out_dir) {
  RequireNoMountingRotation(config);
  const std::vector<CrlbRow> rows = StudyCrlbRows(config);
  std::vector<CriteriaRow> criteria;
  for (const SensorStudyConfig& s : config.sensors) {
    criteria.push_back(BuildCriteriaRow(config, s, config.positions.name));
  }
  if (out_dir.empty()) return RenderCrlbTable(config, rows, criteria);
  std::ostringstream csv, criteria_csv;
  WriteCrlbCsv(csv, rows);
  WriteCriteriaCsv(criteria_csv, criteria);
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
  return RenderCrlbTable(config, rows, criteria);
}

}  // namespace mpcal::experiments
