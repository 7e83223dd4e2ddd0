// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/output/summary.h"

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>
#include <cmath>
#include <cstdio>

namespace mpcal::experiments {
namespace {

// The columns of each table, in order; a new column goes at the end.
constexpr std::string_view kSummaryColumns[] = {"sensor",
                                                "parameter",
                                                "axis",
                                                "true_value",
                                                "unit",
                                                "trials_ok",
                                                "trials_failed",
                                                "mean_estimate",
                                                "bias",
                                                "std",
                                                "rms_error",
                                                "relative_rms_pct",
                                                "relative_rms_ci_low_pct",
                                                "relative_rms_ci_high_pct",
                                                "crlb_std",
                                                "rms_to_crlb",
                                                "crlb_full_noise_std",
                                                "rms_to_crlb_full_noise",
                                                "rms_ci_low",
                                                "rms_ci_high",
                                                "abs_error_p50",
                                                "abs_error_p90",
                                                "abs_error_p99",
                                                "abs_error_p999",
                                                "spec",
                                                "yield_pct",
                                                "yield_ci_low_pct",
                                                "yield_ci_high_pct",
                                                "abs_error_max"};
constexpr std::string_view kCrlbColumns[] = {"sensor",
                                             "parameter",
                                             "axis",
                                             "true_value",
                                             "unit",
                                             "crlb_std",
                                             "relative_crlb_pct",
                                             "observable",
                                             "crlb_full_noise_std",
                                             "relative_crlb_full_noise_pct"};
constexpr std::string_view kCriteriaColumns[] = {
    "position_set", "positions",   "samples_per_position", "sensor",
    "method",       "rank",        "unobservable",         "d_criterion",
    "a_criterion",  "e_criterion", "condition_number"};

std::optional<double> RelativePct(double value, double true_value) {
  if (true_value == 0.0) return std::nullopt;
  return 100.0 * value / std::abs(true_value);
}

Observability ObservabilityOf(const estimators::Crlb& crlb, int j) {
  const auto k = static_cast<std::size_t>(j);
  if (!crlb.estimated[k]) return Observability::kNotEstimated;
  return crlb.observable[k] ? Observability::kObservable : Observability::kUnobservable;
}

// The errors of one row as the accumulator holds them.
struct RowErrors {
  const RunningMoments& e;
  const RunningMoments& e2;
  const QuantileSketch& abs_e;
  const RunningMax& abs_e_max;
};

// The quantile columns, when the sketch holds every converged fit.
void FillQuantiles(const QuantileSketch& q, std::int64_t fits, double f,
                   SummaryRow& row) {
  if (q.count() != fits || fits == 0) return;
  for (std::size_t k = 0; k < kAbsErrorPerMille.size(); ++k) {
    row.abs_error_quantile[k] = *q.Quantile(kAbsErrorPerMille[k], 1000) * f;
  }
}

// Fills the Monte Carlo columns of row j from the error moments (SI -> display);
// `relative`: the truth is one value (not a population's), so the relative
// columns mean something.
void FillStatistics(const RowErrors& errors, double true_si, double f, bool relative,
                    SummaryRow& row) {
  const RunningMoments& e = errors.e;
  const RunningMoments& e2 = errors.e2;
  if (e.count == 0) return;
  FillQuantiles(errors.abs_e, e.count, f, row);
  if (errors.abs_e_max.count == e.count) row.abs_error_max = errors.abs_e_max.value * f;
  const double n = static_cast<double>(e.count);
  if (relative) row.mean_estimate = (true_si + e.mean) * f;
  row.bias = e.mean * f;
  row.rms_error = std::sqrt(e2.mean) * f;
  const auto RelativeOrNone = [&](double v) {
    return relative ? RelativePct(v, row.bound.true_value) : std::nullopt;
  };
  row.relative_rms_pct = RelativeOrNone(*row.rms_error);
  if (row.bound.crlb_std && *row.bound.crlb_std > 0.0) {
    row.rms_to_crlb = *row.rms_error / *row.bound.crlb_std;
  }
  if (row.bound.crlb_full_noise_std && *row.bound.crlb_full_noise_std > 0.0) {
    row.rms_to_crlb_full_noise = *row.rms_error / *row.bound.crlb_full_noise_std;
  }
  // A spread needs two fits: with one the std and the interval are not 0 but absent.
  if (e.count < kMinFitsForSpread) return;
  row.std = std::sqrt(e.SampleVariance()) * f;
  const double half_width = kZ95 * std::sqrt(e2.SampleVariance() / n);
  const double low = std::sqrt(std::max(0.0, e2.mean - half_width)) * f;
  const double high = std::sqrt(e2.mean + half_width) * f;
  row.rms_ci_low = low;
  row.rms_ci_high = high;
  row.relative_rms_ci_low_pct = RelativeOrNone(low);
  row.relative_rms_ci_high_pct = RelativeOrNone(high);
}

void FillYield(std::optional<double> limit_si, std::int64_t within, std::int64_t trials,
               double f, SummaryRow& row) {
  if (!limit_si || trials == 0) return;
  row.spec = *limit_si * f;
  const Yield y = BinomialYield(within, trials);
  row.yield_pct = y.pct;
  row.yield_ci_low_pct = y.ci_low_pct;
  row.yield_ci_high_pct = y.ci_high_pct;
}

}  // namespace

Yield BinomialYield(std::int64_t within, std::int64_t trials) {
  using boost::math::binomial_distribution;
  const auto n = static_cast<double>(trials), k = static_cast<double>(within);
  constexpr double kTail = 0.025;  // each side of the 95 % interval
  return {100.0 * k / n,
          100.0 * binomial_distribution<>::find_lower_bound_on_p(n, k, kTail),
          100.0 * binomial_distribution<>::find_upper_bound_on_p(n, k, kTail)};
}

std::string_view ObservabilityName(Observability o) {
  switch (o) {
    case Observability::kObservable:
      return "true";
    case Observability::kUnobservable:
      return "false";
    case Observability::kNotEstimated:
      return "not_estimated";
  }
  return "unknown";
}

std::vector<CrlbRow> BuildCrlbRows(const SensorStudyConfig& sensor,
                                   const SensorBounds& bounds) {
  std::vector<CrlbRow> rows;
  for (int j = 0; j < estimators::kNumParams; ++j) {
    CrlbRow row;
    row.sensor = SensorName(sensor.kind);
    row.label = LabelOf(sensor.kind, j);
    row.true_value = sensor.truth.xi()[j] * row.label.si_to_display;
    row.observability = ObservabilityOf(bounds.white, j);
    if (row.observability == Observability::kObservable) {
      row.crlb_std = bounds.white.std[j] * row.label.si_to_display;
      row.relative_crlb_pct = RelativePct(*row.crlb_std, row.true_value);
    }
    if (ObservabilityOf(bounds.full_noise, j) == Observability::kObservable) {
      row.crlb_full_noise_std = bounds.full_noise.std[j] * row.label.si_to_display;
      row.relative_crlb_full_noise_pct =
          RelativePct(*row.crlb_full_noise_std, row.true_value);
    }
    rows.push_back(row);
  }
  if (!bounds.frame_rotation_std) return rows;
  for (int a = 0; a < 3; ++a) {
    CrlbRow row;
    row.sensor = SensorName(sensor.kind);
    row.label = FrameRotationLabel(a);
    row.true_value = sensor.frame_rotation_rad[a] * row.label.si_to_display;
    row.crlb_std = (*bounds.frame_rotation_std)[a] * row.label.si_to_display;
    row.relative_crlb_pct = RelativePct(*row.crlb_std, row.true_value);
    row.crlb_full_noise_std = row.crlb_std;
    row.relative_crlb_full_noise_pct = row.relative_crlb_pct;
    rows.push_back(row);
  }
  return rows;
}

std::vector<SummaryRow> BuildSummaryRows(const SensorStudyConfig& sensor,
                                         const SensorAccumulator& accumulator,
                                         const SensorBounds& sensor_bounds) {
  std::vector<SummaryRow> rows;
  const std::vector<CrlbRow> bounds = BuildCrlbRows(sensor, sensor_bounds);
  for (std::size_t j = 0; j < bounds.size(); ++j) {
    SummaryRow row;
    row.bound = bounds[j];
    row.trials_ok = accumulator.ok();
    row.trials_failed = accumulator.failed();
    const bool rotation = j >= static_cast<std::size_t>(estimators::kNumParams);
    const std::size_t k = rotation ? j - estimators::kNumParams : j;
    const double truth = rotation ? sensor.frame_rotation_rad[static_cast<int>(k)]
                                  : sensor.truth.xi()[static_cast<int>(j)];
    const double f = row.bound.label.si_to_display;
    FillStatistics(
        {rotation ? accumulator.frame_rotation_error[k] : accumulator.error[k],
         rotation ? accumulator.frame_rotation_squared_error[k]
                  : accumulator.squared_error[k],
         rotation ? accumulator.frame_rotation_abs_error[k] : accumulator.abs_error[k],
         rotation ? accumulator.frame_rotation_abs_error_max[k]
                  : accumulator.abs_error_max[k]},
        truth, f, !sensor.drawn(), row);
    if (!rotation) {
      FillYield(sensor.spec[k], accumulator.within_spec[k],
                accumulator.ok() + accumulator.failed(), f, row);
    }
    rows.push_back(row);
  }
  return rows;
}

void WriteCrlbCsv(std::ostream& out, const std::vector<CrlbRow>& rows,
                  const LeadingColumns& leading) {
  for (const std::string& name : leading.names) out << name << ',';
  WriteCsvHeader(out, kCrlbColumns);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const CrlbRow& r = rows[k];
    if (!leading.names.empty()) {
      for (const std::string& cell : leading.cells.at(k)) out << cell << ',';
    }
    out << r.sensor << ',' << r.label.parameter << ',' << r.label.axis << ','
        << FormatNumber(r.true_value) << ',' << r.label.unit << ','
        << FormatNumber(r.crlb_std) << ',' << FormatNumber(r.relative_crlb_pct) << ','
        << ObservabilityName(r.observability) << ','
        << FormatNumber(r.crlb_full_noise_std) << ','
        << FormatNumber(r.relative_crlb_full_noise_pct) << '\n';
  }
}

void WriteCriteriaCsv(std::ostream& out, const std::vector<CriteriaRow>& rows,
                      const LeadingColumns& leading) {
  std::vector<std::size_t> kept;  // the leading columns the table does not hold
  for (std::size_t j = 0; j < leading.names.size(); ++j) {
    if (std::find(std::begin(kCriteriaColumns), std::end(kCriteriaColumns),
                  leading.names[j]) != std::end(kCriteriaColumns)) {
      continue;
    }
    kept.push_back(j);
    out << leading.names[j] << ',';
  }
  WriteCsvHeader(out, kCriteriaColumns);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const CriteriaRow& r = rows[k];
    for (const std::size_t j : kept) out << leading.cells.at(k).at(j) << ',';
    std::string unobservable;
    for (std::string_view name : r.scores.unobservable) {
      if (!unobservable.empty()) unobservable += ';';
      unobservable += name;
    }
    out << r.position_set << ',' << r.positions << ',' << r.samples_per_position << ','
        << r.sensor << ',' << r.method << ',' << r.scores.rank << ',' << unobservable;
    const auto& c = r.scores.criteria;
    for (const std::optional<double> v :
         {c ? std::optional(c->d) : std::nullopt, c ? std::optional(c->a) : std::nullopt,
          c ? std::optional(c->e) : std::nullopt,
          c ? std::optional(c->condition_number) : std::nullopt}) {
      out << ',' << FormatNumber(v);
    }
    out << '\n';
  }
}

void WriteSummaryCsv(std::ostream& out, const std::vector<SummaryRow>& rows,
                     const LeadingColumns& leading) {
  for (const std::string& name : leading.names) out << name << ',';
  WriteCsvHeader(out, kSummaryColumns);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const SummaryRow& r = rows[k];
    if (!leading.names.empty()) {
      for (const std::string& cell : leading.cells.at(k)) out << cell << ',';
    }
    out << r.bound.sensor << ',' << r.bound.label.parameter << ',' << r.bound.label.axis
        << ',' << FormatNumber(r.bound.true_value) << ',' << r.bound.label.unit << ','
        << r.trials_ok << ',' << r.trials_failed << ',' << FormatNumber(r.mean_estimate)
        << ',' << FormatNumber(r.bias) << ',' << FormatNumber(r.std) << ','
        << FormatNumber(r.rms_error) << ',' << FormatNumber(r.relative_rms_pct) << ','
        << FormatNumber(r.relative_rms_ci_low_pct) << ','
        << FormatNumber(r.relative_rms_ci_high_pct) << ','
        << FormatNumber(r.bound.crlb_std) << ',' << FormatNumber(r.rms_to_crlb) << ','
        << FormatNumber(r.bound.crlb_full_noise_std) << ','
        << FormatNumber(r.rms_to_crlb_full_noise) << ',' << FormatNumber(r.rms_ci_low)
        << ',' << FormatNumber(r.rms_ci_high);
    for (const std::optional<double>& q : r.abs_error_quantile)
      out << ',' << FormatNumber(q);
    out << ',' << FormatNumber(r.spec) << ',' << FormatNumber(r.yield_pct) << ','
        << FormatNumber(r.yield_ci_low_pct) << ',' << FormatNumber(r.yield_ci_high_pct)
        << ',' << FormatNumber(r.abs_error_max) << '\n';
  }
}

}  // namespace mpcal::experiments
