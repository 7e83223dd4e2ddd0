// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/output/report.h"

#include <algorithm>
#include <sstream>
#include <utility>

#include "estimators/base/number_format.h"
#include "estimators/solvers/method.h"
#include "experiments/output/build_info.h"
#include "sim/mean_covariance.h"

namespace mpcal::experiments {
// A value a person reads in a table (number_format.h's rule), "–" when absent.
std::string ReadableCell(const std::optional<double>& value) {
  return value ? ReadableNumber(*value) : "–";
}

// "4100 samples per position", or, for a positions file with its own counts,
// "19200 samples in all (each position's own count, from the file)".
std::string SampleCountText(const StudyConfig& config) {
  const std::vector<int>& counts = config.positions.samples;
  if (counts.empty()) {
    return std::to_string(config.samples_per_position) + " samples per position";
  }
  long long total = 0;
  for (const int n : counts) total += n;
  return std::to_string(total) +
         " samples in all (each position's own count, from the file)";
}

namespace {

std::string Cell(const std::optional<double>& value) {
  const std::string s = FormatNumber(value);
  return s.empty() ? "–" : s;
}

// The rig's errors in the study file's units, "" for the ideal rig.
std::string RigText(const sim::RigErrors& rig) {
  std::ostringstream s;
  if (rig.pose_sigma_rad > 0)
    s << "; pose error " << RadToDeg(rig.pose_sigma_rad) << " deg";
  if (rig.both_directions) s << "; turning both ways";
  if (rig.rate_error != 0) s << "; rate error " << 1e6 * rig.rate_error << " ppm";
  if (rig.rate_jitter_sigma > 0) {
    s << "; rate scatter " << 1e6 * rig.rate_jitter_sigma << " ppm";
  }
  if (rig.latitude_rad)
    s << "; Earth rate at latitude " << RadToDeg(*rig.latitude_rad) << " deg";
  return s.str();
}

std::string DesignLine(const StudyConfig& config, const SensorStudyConfig& sensor) {
  std::ostringstream s;
  s << "method " << MethodLabelOf(sensor) << ", positions `" << config.positions.name
    << "` (" << config.positions.directions.size() << "), " << SampleCountText(config)
    << RigText(sensor.rig);
  return s.str();
}

// Why every fit of a norm-method sensor fails when the design has fewer positions
// than that fit takes (kNormFitMinPositions); empty otherwise (and for a gyroscope
// from its own log, whose fit is not the norm method's).
std::string TooFewPositionsLine(const StudyConfig& config,
                                const SensorStudyConfig& sensor) {
  const auto positions = std::ssize(config.positions.directions);
  if (sensor.method != estimators::Method::kNorm || sensor.from_log() ||
      positions >= estimators::kNormFitMinPositions) {
    return "";
  }
  return "\nThe " + std::string(MethodLabelOf(sensor)) + " fit needs at least " +
         std::to_string(estimators::kNormFitMinPositions) + " positions (its " +
         std::to_string(estimators::kNumParams) +
         " parameters and one more for its sigma0); this design has " +
         std::to_string(positions) + ", so every fit is invalid_input.\n";
}

void FailureLines(std::ostringstream& s, const SensorAccumulator& acc, double warn,
                  const std::string& why) {
  const std::int64_t total = acc.ok() + acc.failed();
  s << "\nFits: " << acc.ok() << " converged of " << total;
  for (int k = 1; k < estimators::kNumStatuses; ++k) {
    const std::int64_t n = acc.status_count[static_cast<std::size_t>(k)];
    if (n > 0)
      s << "; " << estimators::StatusName(static_cast<estimators::Status>(k)) << " " << n;
  }
  s << ".\n" << why;
  if (acc.ok() < kMinFitsForSpread) {
    s << "\nWith fewer than " << kMinFitsForSpread
      << " converged fits there is no spread: the std and the intervals are left "
         "empty.\n";
  }
  if (total > 0 &&
      static_cast<double>(acc.failed()) > warn * static_cast<double>(total)) {
    s << "\n**Warning: " << acc.failed() << " of " << total
      << " fits failed, above max_failure_fraction = " << warn
      << ". The statistics use only the converged fits.**\n";
  }
}

// Whether a sensor's design leaves a parameter its method estimates unobservable.
bool Unidentifiable(const std::vector<SummaryRow>& rows, std::string_view sensor) {
  return std::any_of(rows.begin(), rows.end(), [&](const SummaryRow& r) {
    return r.bound.sensor == sensor &&
           r.bound.observability == Observability::kUnobservable;
  });
}

void SensorTable(std::ostringstream& s, const std::vector<SummaryRow>& rows,
                 std::string_view sensor, bool correlated) {
  const bool unidentifiable = Unidentifiable(rows, sensor);
  if (unidentifiable) {
    s << "\n**Not identifiable**: the design leaves parameters this method estimates "
         "unobservable (CRLB `unobservable`); it ran because the study sets "
         "`allow_unidentifiable: true`. Every row marked † comes from fits of a "
         "design that cannot determine the parameters.\n";
  }
  s << "\n| parameter | axis | true | unit | RMS | CRLB | relative RMS, % | 95 % CI, % | "
       "relative CRLB, % | RMS / CRLB | bias / RMS |"
    << (correlated ? " relative CRLB, full noise, % | RMS / CRLB, full noise |" : "")
    << "\n|---|---|---|---|---|---|---|---|---|---|---|" << (correlated ? "---|---|" : "")
    << "\n";
  for (const SummaryRow& r : rows) {
    if (r.bound.sensor != sensor) continue;
    std::optional<double> bias_ratio;
    if (r.bias && r.rms_error && *r.rms_error > 0) bias_ratio = *r.bias / *r.rms_error;
    const bool unobservable = r.bound.observability == Observability::kUnobservable;
    // A bias is an offset of any size (an ADC's 32768 counts): its error relative to
    // it says nothing, so its row gives the absolute RMS and CRLB alone.
    const bool offset = r.bound.label.parameter == "bias";
    const auto relative = [&](const std::optional<double>& pct) {
      return offset ? std::string("–") : ThreeDigits(pct);
    };
    s << "| " << r.bound.label.parameter << (unidentifiable ? " †" : "") << " | "
      << r.bound.label.axis << " | " << ReadableCell(r.bound.true_value) << " | "
      << r.bound.label.unit << " | " << ThreeDigits(r.rms_error) << " | "
      << (unobservable ? "unobservable" : ThreeDigits(r.bound.crlb_std)) << " | "
      << relative(r.relative_rms_pct) << " | "
      << (offset ? "–"
                 : ThreeDigits(r.relative_rms_ci_low_pct) + " – " +
                       ThreeDigits(r.relative_rms_ci_high_pct))
      << " | " << (unobservable ? "–" : relative(r.bound.relative_crlb_pct)) << " | "
      << ThreeDigits(r.rms_to_crlb) << " | " << ThreeDigits(bias_ratio) << " |";
    if (correlated) {
      s << " " << relative(r.bound.relative_crlb_full_noise_pct) << " | "
        << ThreeDigits(r.rms_to_crlb_full_noise) << " |";
    }
    s << "\n";
  }
}

// A population's table (SensorStudyConfig::drawn): absolute errors, as relative
// ones mean nothing when the truth crosses zero.
void PopulationTable(std::ostringstream& s, const std::vector<SummaryRow>& rows,
                     const SensorStudyConfig& sensor) {
  s << "\nA population: each trial's sensor drawn from N(mean, SD²) per parameter "
       "(`population_sd`); the errors are absolute, the bound the population's "
       "(the root of the mean CRLB variance over 64 drawn sensors).\n"
    << "\n| parameter | axis | mean | SD | unit | bias | RMS | 95 % CI | CRLB | RMS / "
       "CRLB | p50 \\|e\\| | p99 \\|e\\| | max \\|e\\| "
       "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const std::string_view name = SensorName(sensor.kind);
  int j = 0;
  for (const SummaryRow& r : rows) {
    if (r.bound.sensor != name) continue;
    const std::optional<double> sd =
        j < estimators::kNumParams
            ? std::optional(sensor.population_sd[j] * r.bound.label.si_to_display)
            : std::nullopt;
    ++j;
    s << "| " << r.bound.label.parameter << " | " << r.bound.label.axis << " | "
      << Cell(r.bound.true_value) << " | " << Cell(sd) << " | " << r.bound.label.unit
      << " | " << ThreeDigits(r.bias) << " | " << ThreeDigits(r.rms_error) << " | "
      << ThreeDigits(r.rms_ci_low) << " – " << ThreeDigits(r.rms_ci_high) << " | "
      << ThreeDigits(r.bound.crlb_std) << " | " << ThreeDigits(r.rms_to_crlb) << " | "
      << ThreeDigits(r.abs_error_quantile[0]) << " | "
      << ThreeDigits(r.abs_error_quantile[2]) << " | " << ThreeDigits(r.abs_error_max)
      << " |\n";
  }
}

// The yield of a sensor with a spec: per limited parameter and jointly.
void YieldTable(std::ostringstream& s, const std::vector<SummaryRow>& rows,
                const SensorStudyConfig& sensor, const SensorAccumulator& acc) {
  if (!sensor.has_spec()) return;
  const std::string_view name = SensorName(sensor.kind);
  s << "\nYield against the spec (the share of all trials with |estimate − true| ≤ "
       "the limit; a failed fit is out; exact 95 % binomial interval):\n"
    << "\n| parameter | axis | limit | unit | yield, % | 95 % CI, % |\n"
       "|---|---|---|---|---|---|\n";
  for (const SummaryRow& r : rows) {
    if (r.bound.sensor != name || !r.spec) continue;
    s << "| " << r.bound.label.parameter << " | " << r.bound.label.axis << " | "
      << Cell(r.spec) << " | " << r.bound.label.unit << " | " << ThreeDigits(r.yield_pct)
      << " | " << ThreeDigits(r.yield_ci_low_pct) << " – "
      << ThreeDigits(r.yield_ci_high_pct) << " |\n";
  }
  const std::int64_t trials = acc.ok() + acc.failed();
  if (trials == 0) return;
  const Yield all = BinomialYield(acc.all_within_spec, trials);
  s << "| **all limited** | | | | **" << ThreeDigits(all.pct) << "** | "
    << ThreeDigits(all.ci_low_pct) << " – " << ThreeDigits(all.ci_high_pct) << " |\n";
}

}  // namespace

std::string RenderMonteCarloReport(const ReportContext& context,
                                   const StudyConfig& config,
                                   const std::vector<SummaryRow>& rows,
                                   const std::vector<SensorAccumulator>& accumulators) {
  std::ostringstream s;
  s << "# " << context.title << "\n\n"
    << context.how_made << "\n\n"
    << "Trials: " << context.trials_done << " of " << context.trials_requested
    << (!context.write_failure.empty()
            ? " (**stopped** because a write failed (" + context.write_failure +
                  "): the statistics cover the trials done)"
        : context.interrupted ? " (**interrupted**: the statistics cover the trials done)"
                              : "")
    << "; seed " << config.seed << "; noise generation "
    << (config.noise_generation == sim::NoiseGeneration::kRaw ? "raw" : "aggregate")
    << ".\n";
  for (std::size_t k = 0; k < config.sensors.size(); ++k) {
    const SensorStudyConfig& sensor = config.sensors[k];
    s << "\n## " << SensorName(sensor.kind) << "\n\n"
      << DesignLine(config, sensor) << ".\n";
    if (sensor.drawn()) {
      PopulationTable(s, rows, sensor);
    } else {
      SensorTable(s, rows, SensorName(sensor.kind),
                  sim::CorrelatesPositions(sensor.noise));
    }
    YieldTable(s, rows, sensor, accumulators[k]);
    FailureLines(s, accumulators[k], config.max_failure_fraction,
                 TooFewPositionsLine(config, sensor));
  }
  s << "\nRMS = RMS(estimate − true) over the converged fits, in the row's unit; "
       "relative RMS = 100 · RMS / |true|, none for a bias (an offset of any size, an "
       "ADC's 32768 counts as much as 2 mg: its error is absolute); the "
       "interval is the large-sample 95 % interval of the mean squared error carried "
       "through the square root. CRLB: the Cramér–Rao bound of the design at the true "
       "values under white noise alone (the paper's model); RMS / CRLB near 1 means the "
       "estimator is efficient. Full noise: the bound under the sensor's whole noise "
       "model (drift and turn-on bias correlate the positions' means): the bound "
       "an estimator can reach when drift puts the white one out of reach. – : not "
       "applicable.\n";
  return s.str();
}

std::string MadeBy(std::string_view command_line) {
  std::string s = "Made by `";
  return s.append(command_line).append("` (mpcal ").append(Version()).append(").");
}

std::optional<double> WorstRmsToCrlb(const std::vector<SummaryRow>& rows,
                                     std::string_view sensor) {
  std::optional<double> worst;
  for (const SummaryRow& r : rows) {
    if (r.bound.sensor == sensor && r.rms_to_crlb) {
      worst = std::max(worst.value_or(0.0), *r.rms_to_crlb);
    }
  }
  return worst;
}

std::string FormatRatio(const std::optional<double>& ratio) {
  if (!ratio) return "–";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", *ratio);
  return buffer;
}

std::int64_t FailedFits(const std::vector<SummaryRow>& rows, std::string_view sensor) {
  for (const SummaryRow& r : rows) {
    if (r.bound.sensor == sensor) return r.trials_failed;
  }
  return 0;
}

}  // namespace mpcal::experiments
