// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/log_calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "estimators/base/config_error.h"
#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "experiments/calibration/identifiability.h"
#include "experiments/calibration/interval_checks.h"
#include "experiments/calibration/nominal_scale.h"

namespace mpcal::experiments {
namespace {

using estimators::Method;

// The white noise given to the fit of a noise-free log, relative to K.
constexpr double kNoiseFreeSigma = 1e-12;

// What one fit reads: the request, its decisions and the log's scale, and the
// readings as written (what the interval checks read).
struct Plan {
  const CalibrationRequest& request;
  CalibrationSetup setup;
  std::vector<double> multipliers;
  std::span<const Eigen::Vector3d> readings;
};

IntervalCheckOptions CheckOptionsOf(const Plan& p) {
  return {.sensor = p.setup.sensor, .units = p.request.units};
}

bool TurntableSegments(const Plan& p) {
  return p.setup.sensor == LogSensor::kGyroscope && p.setup.method == Method::kNorm;
}

// The indices of the intervals a fit uses: used, and of the kind the method reads
// (rotations for MMPM, static otherwise).
std::vector<std::size_t> UsableIntervals(const std::vector<LogInterval>& intervals,
                                         const Plan& p) {
  const IntervalKind wanted =
      TurntableSegments(p) ? IntervalKind::kRotation : IntervalKind::kStatic;
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    if (intervals[i].used && intervals[i].kind == wanted) used.push_back(i);
  }
  return used;
}

// The fewest intervals the method needs: MPM/MMPM 10 (more than the 9 parameters),
// MSPM 3, SPM 6.
int MinimumIntervals(Method method) {
  switch (method) {
    case Method::kSixPosition:
      return 6;
    case Method::kKnownOrientationLsq:
      return 3;
    case Method::kNorm:
      break;
  }
  return estimators::kNumParams + 1;
}

// (P): the white noise per sample, pooled over the used intervals [SI].
double PooledSigma(const std::vector<LogInterval>& intervals,
                   const std::vector<std::size_t>& used) {
  double sum = 0.0, dof = 0.0;
  for (const std::size_t i : used) {
    const double n1 = static_cast<double>(intervals[i].samples) - 1.0;
    sum += n1 * intervals[i].std.squaredNorm();
    dof += 3.0 * n1;
  }
  return dof > 0.0 ? std::sqrt(sum / dof) : 0.0;
}

std::vector<estimators::StaticObservation> Observations(
    const std::vector<LogInterval>& intervals, const std::vector<std::size_t>& used,
    double sigma, const std::optional<std::vector<Eigen::Vector3d>>& positions) {
  std::vector<estimators::StaticObservation> obs;
  for (std::size_t k = 0; k < used.size(); ++k) {
    const LogInterval& in = intervals[used[k]];
    estimators::StaticObservation o;
    o.mean = in.mean;
    o.sample_count = static_cast<int>(in.samples);
    o.sigma = sigma;
    if (positions) o.direction = (*positions)[k];
    obs.push_back(o);
  }
  return obs;
}

// The intervals of the log at one multiplier, or the user's.
std::vector<LogInterval> FindIntervals(const MovingVarianceDetector& detector,
                                       const Plan& p, double multiplier) {
  if (TurntableSegments(p)) {
    return detector.RateSegments(multiplier,
                                 {p.setup.reference, p.request.rate_tolerance});
  }
  return detector.StaticIntervals(multiplier);
}

// The fit of one candidate set of intervals (a threshold's, or the user's).
struct CandidateFit {
  std::vector<LogInterval> intervals;
  std::vector<std::size_t> foreign;  // rejected by the interval checks
  std::string mismatch;              // an interval against its --positions direction
  std::string undetermined;          // what the intervals' design leaves undetermined
  std::vector<std::size_t> used;
  double sigma = 0.0;
  std::vector<estimators::StaticObservation> observations;
  estimators::Estimate estimate;
  std::optional<estimators::FitDiagnostics> diagnostics;
};

// The fit of one set of intervals, with what went wrong as a note.
CandidateFit FitIntervals(std::vector<LogInterval> intervals, const Plan& p,
                          std::string& note) {
  const Method method = p.setup.method;
  const double K = p.setup.reference;
  const std::optional<std::vector<Eigen::Vector3d>>& positions = p.request.positions;
  CandidateFit t;
  t.intervals = std::move(intervals);
  t.foreign = RejectForeignIntervals(t.intervals, p.readings, CheckOptionsOf(p));
  t.used = UsableIntervals(t.intervals, p);
  const int n = static_cast<int>(t.used.size());
  if (positions && n != static_cast<int>(positions->size())) {
    note = std::to_string(n) + " intervals, the positions file lists " +
           std::to_string(positions->size());
    return t;
  }
  if (n < MinimumIntervals(method)) {
    note = std::to_string(n) +
           (TurntableSegments(p) ? " segments turning at --turntable-rate-dps, "
                                 : " intervals, ") +
           std::string(MethodNameOf(p.request)) + " needs " +
           std::to_string(MinimumIntervals(method));
    return t;
  }
  if (positions) {
    if (const auto mismatch = DirectionMismatch(t.intervals, t.used, *positions)) {
      note = t.mismatch = *mismatch;
      return t;
    }
  }
  // A noise-free log (simulated) has sigma = 0; the weights need one, and with
  // exact data the estimate does not depend on it: kNoiseFreeSigma K.
  t.sigma = std::max(PooledSigma(t.intervals, t.used), kNoiseFreeSigma * K);
  t.observations = Observations(t.intervals, t.used, t.sigma, positions);
  if (const std::vector<std::string> names =
          UndeterminedBeforeFit(method, t.observations, K, t.sigma);
      !names.empty()) {
    t.undetermined = UndeterminedMessage(names);
    note = "the intervals do not determine " + ParameterList(names);
    return t;
  }
  t.estimate = estimators::Calibrate(method, t.observations, K, {}, p.setup.mounting);
  if (!t.estimate.ok()) {
    note = std::string(estimators::StatusName(t.estimate.status)) + ": " +
           t.estimate.message;
    return t;
  }
  t.diagnostics = estimators::DiagnoseFit(method, t.observations, K, t.estimate,
                                          {p.request.false_alarm_rate});
  return t;
}

// The variance factor of a trial (redundancy 0: 1, nothing to compare).
double VarianceFactor(const CandidateFit& t) {
  return t.diagnostics->variance_factor.value_or(1.0);
}

// A hint for a fit that fails everywhere: the half-range of the interval means
// against K (about 1 + SF for any set that reaches round the sphere), the usual sign
// of a wrong --units, --nominal-scale or reference.
std::string ScaleHint(const MovingVarianceDetector& detector, const Plan& p) {
  if (TurntableSegments(p)) return "";  // RateHint's
  const double K = p.setup.reference;
  std::vector<LogInterval> intervals = FindIntervals(detector, p, p.multipliers.front());
  RejectForeignIntervals(intervals, p.readings, CheckOptionsOf(p));
  Eigen::Vector3d low =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -low;
  for (const LogInterval& in : intervals) {
    if (!in.used) continue;
    low = low.cwiseMin(in.mean);
    high = high.cwiseMax(in.mean);
  }
  const double half_range = 0.5 * (high - low).maxCoeff();
  if (!std::isfinite(half_range) || (half_range > 0.5 * K && half_range < 2.0 * K)) {
    return "";
  }
  return "\nthe interval means span +-" + ReadableNumber(half_range) +
         " SI for a reference "
         "of " +
         NumberText(K) +
         ": check --units, --nominal-scale and the "
         "reference";
}

// A turntable log without a segment at the given rate: the rates its constant-rate
// segments turn at (from the initial stretch's mean, at the strictest threshold).
std::string RateHint(const MovingVarianceDetector& detector, const Plan& p) {
  if (!TurntableSegments(p)) return "";
  const std::vector<LogInterval> segments =
      detector.StaticIntervals(p.multipliers.front());
  std::vector<double> rates_dps;
  for (const LogInterval& s : segments) {
    if (!s.used) continue;
    const double rate = RadToDeg((s.mean - detector.initial_mean()).norm());
    if (rate > p.request.rate_tolerance * RadToDeg(p.setup.reference)) {
      rates_dps.push_back(rate);
    }
  }
  std::sort(rates_dps.begin(), rates_dps.end());
  std::string list;
  for (std::size_t k = 0; k < rates_dps.size(); ++k) {
    if (k > 0 && rates_dps[k] < rates_dps[k - 1] * 1.05) continue;  // one per rate
    list += (list.empty() ? "" : ", ") + ReadableNumber(rates_dps[k]);
  }
  std::string hint = "\nno segment turns at the given --turntable-rate-dps " +
                     ReadableNumber(RadToDeg(p.setup.reference)) + " (+-" +
                     NumberText(100.0 * p.request.rate_tolerance) + " %)";
  if (list.empty())
    return hint +
           ", and no segment turns at all: is the log's table "
           "turning, and are these its gyroscope's columns?";
  return hint + "; the log's constant-rate segments turn at about " + list +
         " deg/s: check --turntable-rate-dps (and --nominal-scale)";
}

// The intervals a candidate's checks rejected, one line each.
std::string ForeignList(const CandidateFit& t) {
  std::string list;
  for (const std::size_t i : t.foreign) {
    list += "\n  " + IntervalName(t.intervals, i) + ": " + t.intervals[i].reason;
  }
  return list;
}

// What the thresholds' failures had in common, kept for the message when none fits:
// an interval against its --positions direction (the user's input: ConfigError), a
// design that leaves parameters undetermined, the intervals the checks rejected.
struct ThresholdFailures {
  std::string mismatch, undetermined, foreign;
  void Add(const CandidateFit& t, double multiplier) {
    if (mismatch.empty()) mismatch = t.mismatch;
    if (undetermined.empty()) undetermined = t.undetermined;
    if (foreign.empty() && !t.foreign.empty()) {
      foreign = "\nintervals rejected as not read from the sensor (at multiplier " +
                NumberText(multiplier) + "):" + ForeignList(t);
    }
  }
};

// No threshold gave a fit: the reason they share, or each one's.
[[noreturn]] void RefuseEveryThreshold(const MovingVarianceDetector& detector,
                                       const Plan& p, const CalibrationResult& result,
                                       const ThresholdFailures& failures,
                                       const std::string& source) {
  if (!failures.mismatch.empty()) throw ConfigError(source + ": " + failures.mismatch);
  if (!failures.undetermined.empty()) {
    throw CalibrationError(source + ": " + failures.undetermined + failures.foreign);
  }
  std::ostringstream m;
  m << "no threshold of the detector gives intervals the fit can use:";
  for (const ThresholdCandidate& c : result.candidates) {
    m << "\n  multiplier " << NumberText(c.multiplier) << ": " << c.note;
  }
  m << failures.foreign << RateHint(detector, p) << ScaleHint(detector, p);
  if (p.request.positions) throw ConfigError(m.str());
  throw CalibrationError(m.str());
}

// Tries every multiplier and keeps the trial of the smallest sigma0^2.
CandidateFit ChooseThreshold(const MovingVarianceDetector& detector, const Plan& p,
                             CalibrationResult& result, const std::string& source) {
  std::optional<CandidateFit> best;
  ThresholdFailures failures;
  for (const double m : p.multipliers) {
    ThresholdCandidate c{m, 0, std::nullopt, ""};
    CandidateFit t = FitIntervals(FindIntervals(detector, p, m), p, c.note);
    c.intervals = static_cast<int>(t.used.size());
    if (t.diagnostics) c.variance_factor = VarianceFactor(t);
    result.candidates.push_back(c);
    failures.Add(t, m);
    if (t.diagnostics && (!best || VarianceFactor(t) < VarianceFactor(*best))) {
      best = std::move(t);
      result.multiplier = m;
    }
  }
  if (!best) RefuseEveryThreshold(detector, p, result, failures, source);
  std::ostringstream why;
  why << "detector threshold " << NumberText(*result.multiplier)
      << " x the initial stretch's variance, chosen as the smallest a-posteriori "
      << "variance factor (" << ReadableNumber(VarianceFactor(*best)) << ") of "
      << result.candidates.size() << " thresholds tried";
  result.choice = why.str();
  return std::move(*best);
}

// Marks the flagged intervals as outliers and fits again without them.
CandidateFit RejectOutliers(CandidateFit t, const Plan& p, int& removed) {
  if (!t.diagnostics || t.diagnostics->outliers.empty()) return t;
  for (const int k : t.diagnostics->outliers) {
    LogInterval& in = t.intervals[t.used[static_cast<std::size_t>(k)]];
    in.used = false;
    in.reason = "outlier (standardised residual " +
                NumberText(t.diagnostics->positions[k].standardized) + ")";
    ++removed;
  }
  std::string note;
  CandidateFit refit = FitIntervals(std::move(t.intervals), p, note);
  refit.foreign = std::move(t.foreign);
  if (!refit.diagnostics) {
    throw CalibrationError("without its " + std::to_string(removed) +
                           " outliers the log cannot be fitted: " + note);
  }
  return refit;
}

// The design of the calibration: the fitted directions (norm methods) or the given
// ones, with each interval's count.
estimators::Design DesignOf(const CandidateFit& t, double K) {
  estimators::Design d;
  d.K = K;
  d.sigma = t.sigma;
  const estimators::CalibrationModel model(t.estimate.xi);
  for (const estimators::StaticObservation& o : t.observations) {
    d.directions.push_back(
        o.direction ? *o.direction : Eigen::Vector3d(model.Inverse(o.mean).normalized()));
    d.samples.push_back(o.sample_count);
  }
  return d;
}

// The end of the initial static stretch: the detector's (cut at its first motion),
// or with the user's intervals the samples with t < t_0 + init_static_s.
std::size_t InitialStretchEnd(std::span<const double> t,
                              const std::optional<MovingVarianceDetector>& detector,
                              double init_static_s) {
  if (detector) return detector->init_samples();
  return static_cast<std::size_t>(
      std::lower_bound(t.begin(), t.end(), t.front() + init_static_s) - t.begin());
}

// Fits the chosen intervals again with the full weight (drift_weight.h).
void RefitWithFullWeight(std::span<const double> t, std::span<const Eigen::Vector3d> si,
                         const std::size_t initial_end, const Plan& p,
                         CandidateFit& trial, CalibrationResult& result,
                         const std::string& source) {
  const double K = p.setup.reference;
  const RandomWalkFit walk = FitRandomWalk(t, si, initial_end);
  const estimators::PositionCovariance C(IntervalMeanCovariance(
      t, trial.intervals, trial.used, trial.sigma, walk.random_walk));
  const estimators::Estimate full =
      estimators::SolveGaussHelmertNorm(trial.observations, K, C);
  if (!full.ok()) {
    throw CalibrationError(source + ": the full-weight fit failed (" +
                           std::string(estimators::StatusName(full.status)) +
                           "): " + full.message);
  }
  trial.estimate = full;
  result.full_weight_variance_factor =
      estimators::FullWeightVarianceFactor(trial.observations, K, C, full.xi);
  result.random_walk = walk;
  result.design.covariance = C;
}

// The request's decisions; the scale is the given one until Detect estimates it.
CalibrationSetup SetupOf(const CalibrationRequest& q) {
  const CalibrationReference reference = ResolveReference(q);
  CalibrationSetup setup{.sensor = FittedSensor(q),
                         .method = MethodOf(q),
                         .reference = reference.value,
                         .reference_default = reference.standard_gravity_default,
                         .scale = {},
                         .weighting = q.weighting,
                         .mounting = q.mounting};
  if (!NeedsNominalScaleEstimate(q)) setup.scale = GivenScale(q);
  return setup;
}

// The readings in SI and, unless the user gave the intervals, their detector.
struct Series {
  std::vector<Eigen::Vector3d> si;
  std::optional<MovingVarianceDetector> detector;
};

// The detection of the log, once. With the nominal scale to estimate, it runs on the
// counts: their intervals at the strictest multiplier give S (nominal_scale.h), and
// the same detection is read in SI for the fit; otherwise on the readings in SI.
Series Detect(std::span<const double> t, std::span<const Eigen::Vector3d> readings,
              Plan& p, const std::string& source) {
  const CalibrationRequest& q = p.request;
  Series series;
  if (!NeedsNominalScaleEstimate(q)) {
    series.si = ReadingsToSi(readings, p.setup.scale);
    if (!q.user_intervals) series.detector.emplace(t, series.si, q.detection, source);
    return series;
  }
  const MovingVarianceDetector counts(t, readings, q.detection, source);
  const double strictest = *std::min_element(p.multipliers.begin(), p.multipliers.end());
  std::vector<LogInterval> intervals = counts.StaticIntervals(strictest);
  RejectForeignIntervals(intervals, readings, CheckOptionsOf(p));
  const EstimatedNominalScale s =
      EstimateNominalScale(intervals, p.setup.reference, source);
  p.setup.scale =
      MakeLogScale(p.setup.sensor, LogUnit::kCounts,
                   Eigen::Vector3d::Constant(s.counts_per_mps2), std::nullopt);
  p.setup.scale.nominal_scale_estimated = true;
  series.si = ReadingsToSi(readings, p.setup.scale);
  if (!q.user_intervals) series.detector = counts.WithSamples(series.si);
  return series;
}

// The fit of the intervals: the user's, or the detector's at the threshold chosen;
// again without the outliers when asked; again with the full weight when asked.
CandidateFit FitLog(std::span<const double> t, const Series& series, const Plan& p,
                    CalibrationResult& result, const std::string& source) {
  const CalibrationRequest& q = p.request;
  CandidateFit trial;
  if (q.user_intervals) {
    std::string note;
    std::vector<LogInterval> given =
        UserIntervalRecords(*q.user_intervals, t, series.si, source);
    // On a turntable the intervals the user gives are the turning segments.
    if (TurntableSegments(p)) {
      for (LogInterval& in : given) in.kind = IntervalKind::kRotation;
    }
    trial = FitIntervals(std::move(given), p, note);
    if (!trial.mismatch.empty()) throw ConfigError(source + ": " + trial.mismatch);
    if (!trial.undetermined.empty()) {
      throw CalibrationError(source + ": " + trial.undetermined);
    }
    if (!trial.diagnostics) {
      throw CalibrationError(source + ": the intervals of " + q.user_intervals->source +
                             " cannot be fitted: " + note);
    }
    result.choice = "intervals given by the user";
  } else {
    trial = ChooseThreshold(*series.detector, p, result, source);
  }
  if (q.reject_outliers) {
    trial = RejectOutliers(std::move(trial), p, result.outliers_removed);
  }
  if (p.setup.weighting == FitWeighting::kFull) {
    RefitWithFullWeight(t, series.si,
                        InitialStretchEnd(t, series.detector, q.detection.init_static_s),
                        p, trial, result, source);
  }
  return trial;
}

// Throws CalibrationError naming the parameters the intervals do not determine.
void RefuseUndetermined(const estimators::Crlb& bound, double K,
                        const std::string& source) {
  const std::vector<std::string> names = UndeterminedParameters(bound, K);
  if (names.empty()) return;
  throw CalibrationError(source + ": " + UndeterminedMessage(names));
}

// The initial stretch cut at its first motion, said.
void NoteInitialStretch(const InitialStretch& stretch, CalibrationResult& result) {
  if (!stretch.motion_at_s) return;
  result.notes.push_back(
      "--init-static-s " + NumberText(stretch.requested_s) + " s: the log moves " +
      ReadableNumber(*stretch.motion_at_s) +
      " s after its start, so the noise reference of the detector is its first " +
      ReadableNumber(stretch.static_s) + " s of rest");
}

// The bound of the twelve at the estimate (mounted_crlb.h) replaces the nine's: the
// rotation shares A's off-diagonal entries with th, whose bound it widens.
void BoundTheMounting(double inflation, CalibrationResult& result) {
  const estimators::MountingEstimate& m = *result.estimate.mounting;
  MountingResult mounting{
      .phi_rad = m.phi_rad,
      .bound = estimators::ComputeMountedCrlb(
          estimators::CalibrationModel(result.estimate.xi), m.phi_rad, result.design)};
  if (!mounting.bound.regular) {
    throw CalibrationError(
        "the intervals do not determine the twelve parameters of mspm with the "
        "mounting rotation");
  }
  const estimators::MountedMatrix& c = mounting.bound.covariance;
  mounting.covariance = inflation * c.bottomRightCorner<3, 3>();
  result.bound.covariance =
      c.topLeftCorner<estimators::kNumParams, estimators::kNumParams>();
  result.bound.std = result.bound.covariance.diagonal().cwiseSqrt();
  result.mounting = mounting;
}

}  // namespace

CalibrationResult CalibrateLog(std::span<const double> t,
                               std::span<const Eigen::Vector3d> readings,
                               const CalibrationRequest& request,
                               const std::string& source) {
  if (request.sensor == CalibrationSensor::kImu) {
    throw std::invalid_argument("CalibrateLog: sensor imu: that is CalibrateImuLog's");
  }
  Validate(request);
  Plan p{request, SetupOf(request), ThresholdMultipliers(request), readings};
  const Series series = Detect(t, readings, p, source);
  CalibrationResult result;
  if (series.detector) NoteInitialStretch(series.detector->initial_stretch(), result);
  CandidateFit trial = FitLog(t, series, p, result, source);
  const bool full = p.setup.weighting == FitWeighting::kFull;
  const std::optional<estimators::PositionCovariance> covariance =
      result.design.covariance;
  result.design = DesignOf(trial, p.setup.reference);
  result.design.covariance = covariance;
  result.bound = estimators::ComputeCrlb(
      p.setup.method, estimators::CalibrationModel(trial.estimate.xi), result.design);
  RefuseUndetermined(result.bound, p.setup.reference, source);
  result.setup = std::move(p.setup);
  for (const std::size_t i : trial.foreign) {
    result.notes.push_back(IntervalName(trial.intervals, i) +
                           " not used: " + trial.intervals[i].reason);
  }
  result.intervals = std::move(trial.intervals);
  result.used = std::move(trial.used);
  result.sigma = trial.sigma;
  result.observations = std::move(trial.observations);
  result.estimate = std::move(trial.estimate);
  result.diagnostics = std::move(*trial.diagnostics);
  const std::optional<double> factor =
      full ? result.full_weight_variance_factor : result.diagnostics.variance_factor;
  const double inflation = std::max(1.0, factor.value_or(1.0));
  if (result.estimate.mounting) BoundTheMounting(inflation, result);
  result.covariance = inflation * result.bound.covariance;
  return result;
}

}  // namespace mpcal::experiments
