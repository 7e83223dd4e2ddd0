// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/output/navigation_table.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "estimators/base/number_format.h"

namespace mpcal::experiments {
namespace {

constexpr std::string_view kColumns[] = {
    "scenario", "duration_s", "calibration",  "quantity",      "trials",
    "mean_m",   "rms_m",      "rms_ci_low_m", "rms_ci_high_m", "p5_m",
    "p50_m",    "p95_m",      "p99_m"};

// The row of (scenario, duration, calibrated, quantity) in BuildNavigationRows' order.
const NavigationRow& RowOf(const NavigationPlan& plan,
                           const std::vector<NavigationRow>& rows, std::size_t s,
                           std::size_t d, bool calibrated, int q) {
  return rows[NavigationCell(plan, s, d, calibrated, q)];
}

}  // namespace

std::vector<NavigationRow> BuildNavigationRows(
    const NavigationPlan& plan, std::span<const MagnitudeStatistics> cells) {
  std::vector<NavigationRow> rows(NumNavigationCells(plan));
  for (std::size_t s = 0; s < plan.scenarios.size(); ++s) {
    for (std::size_t d = 0; d < plan.durations_s.size(); ++d) {
      for (const bool calibrated : {false, true}) {
        for (int q = 0; q < kNumNavigationQuantities; ++q) {
          const std::size_t c = NavigationCell(plan, s, d, calibrated, q);
          NavigationRow& row = rows[c];
          row = {plan.scenario_names[s],
                 plan.durations_s[d],
                 calibrated,
                 NavigationQuantityName(q),
                 0,
                 {},
                 {},
                 {},
                 {},
                 {}};
          if (c >= cells.size()) continue;
          const MagnitudeStatistics& m = cells[c];
          row.trials = m.moments.count;
          if (m.moments.count == 0) continue;
          // The RMS and its large-sample 95 % interval from the moments of x^2, as
          // summary.csv's (output/summary.h).
          const double n = static_cast<double>(m.squared.count);
          row.mean_m = m.moments.mean;
          row.rms_m = std::sqrt(m.squared.mean);
          if (m.squared.count >= 2) {
            const double half = kZ95 * std::sqrt(m.squared.SampleVariance() / n);
            row.rms_ci_low_m = std::sqrt(std::max(0.0, m.squared.mean - half));
            row.rms_ci_high_m = std::sqrt(m.squared.mean + half);
          }
          for (std::size_t k = 0; k < kNavigationPerMille.size(); ++k) {
            row.quantile_m[k] = m.sketch.Quantile(kNavigationPerMille[k], 1000);
          }
        }
      }
    }
  }
  return rows;
}

void WriteNavigationCsv(std::ostream& out, const std::vector<NavigationRow>& rows) {
  WriteCsvHeader(out, kColumns);
  for (const NavigationRow& r : rows) {
    out << r.scenario << ',' << FormatNumber(r.duration_s) << ','
        << (r.calibrated ? "calibrated" : "uncalibrated") << ',' << r.quantity << ','
        << r.trials << ',' << FormatNumber(r.mean_m) << ',' << FormatNumber(r.rms_m)
        << ',' << FormatNumber(r.rms_ci_low_m) << ',' << FormatNumber(r.rms_ci_high_m);
    for (const auto& q : r.quantile_m) out << ',' << FormatNumber(q);
    out << '\n';
  }
}

std::string RenderNavigationSection(const NavigationPlan& plan,
                                    const std::vector<NavigationRow>& rows) {
  std::ostringstream s;
  s << "\n## Navigation error of the residuals\n\n"
       "Horizontal position error [m] of a strapdown INS after each outage, from the "
       "calibrated sensor's residuals (estimate − true) and from the raw sensor's "
       "(0 − true): RMS and p99 over the trials, by the full strapdown propagation and "
       "by the first-order budget of [Paper, Eq. (1)] (where the two differ, the "
       "raw sensor's attitude error has left the small angles the budget assumes), and "
       "the budget's largest source after calibration "
       "(experiments/navigation/navigation_error.h states the "
       "scenarios and what the budget neglects).\n";
  for (std::size_t sc = 0; sc < plan.scenarios.size(); ++sc) {
    s << "\n### " << plan.scenario_names[sc] << "\n\n"
      << "| Δt, s | raw: RMS | raw: p99 | raw, Eq. (1): RMS | calibrated: RMS | "
         "calibrated: p99 | calibrated, Eq. (1): RMS | largest source (RMS) |\n"
         "|---|---|---|---|---|---|---|---|\n";
    for (std::size_t d = 0; d < plan.durations_s.size(); ++d) {
      const NavigationRow& raw = RowOf(plan, rows, sc, d, false, kStrapdownTotal);
      const NavigationRow& raw_eq1 = RowOf(plan, rows, sc, d, false, kFirstOrderTotal);
      const NavigationRow& cal = RowOf(plan, rows, sc, d, true, kStrapdownTotal);
      const NavigationRow& eq1 = RowOf(plan, rows, sc, d, true, kFirstOrderTotal);
      int largest = 0;
      for (int q = 1; q < kNumErrorSources; ++q) {
        if (RowOf(plan, rows, sc, d, true, q).rms_m.value_or(0.0) >
            RowOf(plan, rows, sc, d, true, largest).rms_m.value_or(0.0)) {
          largest = q;
        }
      }
      const NavigationRow& top = RowOf(plan, rows, sc, d, true, largest);
      s << "| " << FormatNumber(plan.durations_s[d]) << " | " << ThreeDigits(raw.rms_m)
        << " | " << ThreeDigits(raw.quantile_m[3]) << " | " << ThreeDigits(raw_eq1.rms_m)
        << " | " << ThreeDigits(cal.rms_m) << " | " << ThreeDigits(cal.quantile_m[3])
        << " | " << ThreeDigits(eq1.rms_m) << " | " << top.quantity << " ("
        << ThreeDigits(top.rms_m) << ") |\n";
    }
  }
  return s.str();
}

}  // namespace mpcal::experiments
