// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The tables a study writes: summary.csv (Monte Carlo against the bound) and
// crlb.csv (the bound alone), one row per sensor x parameter x axis, values in the
// display units of config/parameter_labels.h. An empty cell means "not applicable": no
// successful trial, a parameter the method does not estimate or the design does not
// observe, or a relative error of a parameter whose true value is 0.

#include <array>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "estimators/base/number_format.h"
#include "estimators/bound/crlb.h"
#include "estimators/design/design_scores.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/study_config.h"
#include "experiments/engine/accumulator.h"
#include "experiments/engine/monte_carlo.h"

namespace mpcal::experiments {

// Whether the bound applies to a parameter.
enum class Observability { kObservable, kUnobservable, kNotEstimated };
std::string_view ObservabilityName(
    Observability o);  // "true" | "false" | "not_estimated"

// The two bounds of one sensor: under white noise alone (the paper's model; the
// columns crlb_std, relative_crlb_pct, rms_to_crlb) and under the sensor's whole
// noise model, drift included (the position means' covariance of
// sim/mean_covariance.h; columns *_full_noise). They are the same bound when the
// noise does not correlate the positions (sim::CorrelatesPositions).
struct SensorBounds {
  estimators::Crlb white;
  estimators::Crlb full_noise;
  // The gyroscope by integration or known angles: the bound of its frame rotation
  // rho [rad] (rows frame_rotation x y z after the nine); absent for every other
  // method.
  std::optional<Eigen::Vector3d> frame_rotation_std;
};

struct CrlbRow {
  std::string_view sensor;
  ParameterLabel label;
  double true_value = 0.0;
  Observability observability = Observability::kObservable;  // of the white bound
  std::optional<double> crlb_std;                            // white noise
  std::optional<double> relative_crlb_pct;                   // white noise
  std::optional<double> crlb_full_noise_std;
  std::optional<double> relative_crlb_full_noise_pct;
};

struct SummaryRow {
  CrlbRow bound;
  std::int64_t trials_ok = 0;
  std::int64_t trials_failed = 0;
  std::optional<double> mean_estimate, bias, std, rms_error;
  std::optional<double> relative_rms_pct, relative_rms_ci_low_pct,
      relative_rms_ci_high_pct;
  std::optional<double> rms_to_crlb;             // to the white-noise bound
  std::optional<double> rms_to_crlb_full_noise;  // to the full-noise bound
  // The 95 % interval of the RMS error itself (display unit): what a population's
  // rows give in place of the relative interval.
  std::optional<double> rms_ci_low, rms_ci_high;
  // Quantiles of |e| over the converged fits (QuantileSketch; display unit).
  std::array<std::optional<double>, 4> abs_error_quantile;
  // The spec's limit and the yield: the share of all trials (a failed fit is out)
  // with |e| <= limit, and its 95 % Clopper-Pearson interval [ClopperPearson1934] [%].
  std::optional<double> spec;
  std::optional<double> yield_pct, yield_ci_low_pct, yield_ci_high_pct;
  // The largest |e| over the converged fits (display unit): the worst calibration.
  std::optional<double> abs_error_max;
};

// The quantiles of |e| summary.csv gives, as fractions numerator / 1000.
inline constexpr std::array<int, 4> kAbsErrorPerMille = {500, 900, 990, 999};

// The share k / n [%] and its exact (Clopper-Pearson) 95 % interval [%].
struct Yield {
  double pct = 0.0, ci_low_pct = 0.0, ci_high_pct = 0.0;
};
Yield BinomialYield(std::int64_t within, std::int64_t trials);

// The nine rows of one sensor's bound (twelve with a frame rotation).
std::vector<CrlbRow> BuildCrlbRows(const SensorStudyConfig& sensor,
                                   const SensorBounds& bounds);

// The fewest converged fits with a standard deviation and an interval; with fewer
// those cells are empty (and the report says why).
inline constexpr std::int64_t kMinFitsForSpread = 2;

// The nine rows of one sensor's Monte Carlo result (twelve with a frame rotation). The 95
// % interval of the RMS is the large-sample (CLT) interval of the mean squared
// error, mean(e^2) +- 1.96 sd(e^2)/sqrt(M) (sd from the trials, so it holds for biased
// errors too), clipped at 0 and carried through the square root. With a population
// (SensorStudyConfig::drawn) the truth differs per trial: true_value is the
// population's mean, and the relative columns and mean_estimate stay empty (a
// relative error of a truth that crosses zero means nothing); the bound is the
// population's (SensorBounds).
std::vector<SummaryRow> BuildSummaryRows(const SensorStudyConfig& sensor,
                                         const SensorAccumulator& accumulator,
                                         const SensorBounds& bounds);

// How informative the positions are for one sensor and its method: rank,
// unobservable parameters, the scaled D-, A-, E-criteria and the condition number
// (estimators/design/design_scores.h), at the truth (studies/sensor_setup.h builds it).
struct CriteriaRow {
  std::string position_set;   // its name, or the point's label
  std::size_t positions = 0;  // the visits (twice the set turning both ways)
  int samples_per_position = 0;
  std::string_view sensor;
  std::string_view method;  // MethodLabel
  estimators::DesignScores scores;
};
// criteria.csv: the unobservable parameters joined by ';', empty criteria when the
// design does not identify every estimated parameter.

// Extra first columns of a table (e.g. samples_per_position of a sweep; the value
// and the method of a parameter sweep): their names and each row's cells.
struct LeadingColumns {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> cells;  // per row, one per name
};

// With leading columns (a study's points), those the table does not already hold
// (position_set, samples_per_position) come first.
void WriteCriteriaCsv(std::ostream& out, const std::vector<CriteriaRow>& rows,
                      const LeadingColumns& leading = {});
// crlb.csv: the leading columns (a study's points), then one row per sensor x
// parameter x axis.
void WriteCrlbCsv(std::ostream& out, const std::vector<CrlbRow>& rows,
                  const LeadingColumns& leading = {});
void WriteSummaryCsv(std::ostream& out, const std::vector<SummaryRow>& rows,
                     const LeadingColumns& leading = {});

}  // namespace mpcal::experiments
