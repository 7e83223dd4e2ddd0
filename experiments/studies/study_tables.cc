// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/study_tables.h"

#include <array>
#include <optional>
#include <sstream>
#include <string_view>

#include "estimators/base/number_format.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/output/summary.h"
#include "sim/rig_first_order.h"

namespace mpcal::experiments {
namespace {

// The header: the leading names (if any), then `columns`.
void Header(std::ostringstream& csv, std::span<const std::string> leading_names,
            std::initializer_list<std::string_view> columns) {
  for (const std::string& name : leading_names) csv << name << ',';
  WriteCsvHeader(csv, std::span(columns.begin(), columns.size()));
}

void Leading(std::ostringstream& csv, const PointResult& p) {
  for (const std::string& cell : p.point->cells) csv << cell << ',';
}

bool Reported(const PointResult& p, bool include_partial) {
  return p.complete || include_partial;
}

// yield.csv's text; absent when no sensor of any point has a spec.
std::optional<std::string> JointYieldCsv(const StudyRun& run,
                                         std::span<const std::string> leading_names,
                                         bool include_partial) {
  std::ostringstream csv;
  Header(csv, leading_names,
         {"sensor", "limited_parameters", "trials", "within_all", "yield_pct",
          "yield_ci_low_pct", "yield_ci_high_pct"});
  bool any = false;
  for (const PointResult& p : run.points) {
    if (!Reported(p, include_partial)) continue;
    const std::vector<SensorStudyConfig>& sensors = p.point->config.sensors;
    for (std::size_t s = 0; s < sensors.size(); ++s) {
      if (!sensors[s].has_spec()) continue;
      const SensorAccumulator& acc = p.accumulator.sensors[s];
      const std::int64_t trials = acc.ok() + acc.failed();
      int limited = 0;
      for (const auto& limit : sensors[s].spec) limited += limit ? 1 : 0;
      Leading(csv, p);
      csv << SensorName(sensors[s].kind) << ',' << limited << ',' << trials << ','
          << acc.all_within_spec << ',';
      if (trials > 0) {
        const Yield y = BinomialYield(acc.all_within_spec, trials);
        csv << FormatNumber(y.pct) << ',' << FormatNumber(y.ci_low_pct) << ','
            << FormatNumber(y.ci_high_pct) << '\n';
      } else {
        csv << ",,\n";  // no trial: not applicable
      }
      any = true;
    }
  }
  return any ? std::optional(csv.str()) : std::nullopt;
}

// rig_prediction.csv's text; absent when no point's rig shifts a scale factor.
std::optional<std::string> RigPredictionCsv(const StudyRun& run,
                                            std::span<const std::string> leading_names,
                                            bool include_partial) {
  std::ostringstream csv;
  Header(csv, leading_names,
         {"sensor", "parameter", "axis", "true_value", "unit", "first_order_bias"});
  bool shifted = false;
  for (const PointResult& p : run.points) {
    if (!Reported(p, include_partial)) continue;
    for (const SensorStudyConfig& s : p.point->config.sensors) {
      if (s.kind != sim::SensorKind::kGyroscope || s.from_log()) continue;
      shifted |= sim::ShiftsScaleFactors(s.rig);
      const Eigen::Vector3d sf = s.truth.scale_factor();
      const Eigen::Vector3d bias =
          sim::FirstOrderScaleFactorError(sf, s.rig, s.reference);
      for (int a = 0; a < 3; ++a) {
        const ParameterLabel label = LabelOf(s.kind, estimators::kSfX + a);
        Leading(csv, p);
        csv << SensorName(s.kind) << ',' << label.parameter << ',' << label.axis << ','
            << FormatNumber(sf[a] * label.si_to_display) << ',' << label.unit << ','
            << FormatNumber(bias[a] * label.si_to_display) << '\n';
      }
    }
  }
  return shifted ? std::optional(csv.str()) : std::nullopt;
}

}  // namespace

void WriteStudyTables(StudyRun& run, std::span<const std::string> leading_names,
                      bool include_partial, const RunStudyOptions& options) {
  if (auto yield = JointYieldCsv(run, leading_names, include_partial)) {
    WriteRunFile(run, options, "yield.csv", std::move(*yield));
  }
  if (auto rig = RigPredictionCsv(run, leading_names, include_partial)) {
    WriteRunFile(run, options, "rig_prediction.csv", std::move(*rig));
  }
}

}  // namespace mpcal::experiments
