#include "experiments/calibration/log_calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "estimators/base/config_error.h"
#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"

namespace mpcal::experiments {
namespace {

using estimators::Method;

// Beyond these a-priori standard deviations a parameter is not determined by the
// intervals: larger than any calibration error could meaningfully be.
constexpr double kMaxScaleFactorSd = 0.1;
constexpr double kMaxBiasSdOfK = 0.1;
constexpr double kMaxAngleSdRad = 5.0 * kRadPerDeg;
// The white noise given to the fit of a noise-free log, relative to K.
constexpr double kNoiseFreeSigma = 1e-12;

bool TurntableSegments(const CalibrationRequest& r) {
  return r.sensor == LogSensor::kGyroscope && r.method == Method::kNorm;
}

// The indices of the intervals a fit uses: used, and of the kind the method reads
// (rotations for MMPM, static otherwise).
std::vector<std::size_t> UsableIntervals(const std::vector<LogInterval>& intervals,
                                         const CalibrationRequest& r) {
  const IntervalKind wanted =
      TurntableSegments(r) ? IntervalKind::kRotation : IntervalKind::kStatic;
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    if (intervals[i].used && intervals[i].kind == wanted) used.push_back(i);
  }
  return used;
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
    double sigma, const CalibrationRequest& r) {
  std::vector<estimators::StaticObservation> obs;
  for (std::size_t k = 0; k < used.size(); ++k) {
    const LogInterval& in = intervals[used[k]];
    estimators::StaticObservation o;
    o.mean = in.mean;
    o.sample_count = static_cast<int>(in.samples);
    o.sigma = sigma;
    if (r.positions) o.direction = (*r.positions)[k];
    obs.push_back(o);
  }
  return obs;
}

// The intervals of the log at one multiplier, or the user's.
std::vector<LogInterval> FindIntervals(const MovingVarianceDetector& detector,
                                       const CalibrationRequest& r, double multiplier) {
  if (TurntableSegments(r)) {
    return detector.RateSegments(multiplier, {r.reference, r.rate_tolerance});
  }
  return detector.StaticIntervals(multiplier);
}

struct Trial {
  std::vector<LogInterval> intervals;
  std::vector<std::size_t> used;
  double sigma = 0.0;
  std::vector<estimators::StaticObservation> observations;
  estimators::Estimate estimate;
  std::optional<estimators::FitDiagnostics> diagnostics;
};

// The fit of one set of intervals, with what went wrong as a note.
Trial FitIntervals(std::vector<LogInterval> intervals, const CalibrationRequest& r,
                   std::string& note) {
  Trial t{std::move(intervals), {}, 0.0, {}, {}, std::nullopt};
  t.used = UsableIntervals(t.intervals, r);
  const int n = static_cast<int>(t.used.size());
  if (r.positions && n != static_cast<int>(r.positions->size())) {
    note = std::to_string(n) + " intervals, the positions file lists " +
           std::to_string(r.positions->size());
    return t;
  }
  if (n < MinimumIntervals(r.method)) {
    note = std::to_string(n) + " intervals, " +
           std::string(estimators::MethodName(r.method)) + " needs " +
           std::to_string(MinimumIntervals(r.method));
    return t;
  }
  // A noise-free log (simulated) has sigma = 0; the weights need one, and with
  // exact data the estimate does not depend on it: kNoiseFreeSigma K.
  t.sigma = std::max(PooledSigma(t.intervals, t.used), kNoiseFreeSigma * r.reference);
  t.observations = Observations(t.intervals, t.used, t.sigma, r);
  t.estimate = estimators::Calibrate(r.method, t.observations, r.reference);
  if (!t.estimate.ok()) {
    note = std::string(estimators::StatusName(t.estimate.status)) + ": " +
           t.estimate.message;
    return t;
  }
  t.diagnostics = estimators::DiagnoseFit(r.method, t.observations, r.reference,
                                          t.estimate, {r.false_alarm_rate});
  return t;
}

// The variance factor of a trial (redundancy 0: 1, nothing to compare).
double VarianceFactor(const Trial& t) {
  return t.diagnostics->variance_factor.value_or(1.0);
}

// A hint for a fit that fails everywhere: the half-range of the interval means
// against K (about 1 + SF for any set that reaches round the sphere), the usual sign
// of a wrong --units, --nominal-scale or reference.
std::string ScaleHint(const MovingVarianceDetector& detector,
                      const CalibrationRequest& r) {
  const std::vector<LogInterval> intervals =
      FindIntervals(detector, r, r.multipliers.front());
  Eigen::Vector3d low =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -low;
  for (const LogInterval& in : intervals) {
    low = low.cwiseMin(in.mean);
    high = high.cwiseMax(in.mean);
  }
  const double half_range = 0.5 * (high - low).maxCoeff();
  if (!std::isfinite(half_range) ||
      (half_range > 0.5 * r.reference && half_range < 2.0 * r.reference)) {
    return "";
  }
  return "\nthe interval means span +-" + FormatNumber(half_range) +
         " SI for a reference "
         "of " +
         FormatNumber(r.reference) +
         ": check --units, --nominal-scale and the "
         "reference";
}

// Tries every multiplier and keeps the trial of the smallest sigma0^2.
Trial ChooseThreshold(const MovingVarianceDetector& detector, const CalibrationRequest& r,
                      CalibrationResult& result) {
  std::optional<Trial> best;
  for (const double m : r.multipliers) {
    ThresholdCandidate c{m, 0, std::nullopt, ""};
    Trial t = FitIntervals(FindIntervals(detector, r, m), r, c.note);
    c.intervals = static_cast<int>(t.used.size());
    if (t.diagnostics) c.variance_factor = VarianceFactor(t);
    result.candidates.push_back(c);
    if (t.diagnostics && (!best || VarianceFactor(t) < VarianceFactor(*best))) {
      best = std::move(t);
      result.multiplier = m;
    }
  }
  if (!best) {
    std::ostringstream m;
    m << "no threshold of the detector gives intervals the fit can use:";
    for (const ThresholdCandidate& c : result.candidates) {
      m << "\n  multiplier " << NumberText(c.multiplier) << ": " << c.note;
    }
    m << ScaleHint(detector, r);
    if (r.positions) throw ConfigError(m.str());
    throw CalibrationError(m.str());
  }
  std::ostringstream why;
  why << "detector threshold " << NumberText(*result.multiplier)
      << " x the initial stretch's variance, chosen as the smallest a-posteriori "
      << "variance factor (" << FormatNumber(VarianceFactor(*best)) << ") of "
      << result.candidates.size() << " thresholds tried";
  result.choice = why.str();
  return std::move(*best);
}

// Marks the flagged intervals as outliers and fits again without them.
Trial RejectOutliers(Trial t, const CalibrationRequest& r, int& removed) {
  if (!t.diagnostics || t.diagnostics->outliers.empty()) return t;
  for (const int k : t.diagnostics->outliers) {
    LogInterval& in = t.intervals[t.used[static_cast<std::size_t>(k)]];
    in.used = false;
    in.reason = "outlier (standardised residual " +
                NumberText(t.diagnostics->positions[k].standardized) + ")";
    ++removed;
  }
  std::string note;
  Trial refit = FitIntervals(std::move(t.intervals), r, note);
  if (!refit.diagnostics) {
    throw CalibrationError("without its " + std::to_string(removed) +
                           " outliers the log cannot be fitted: " + note);
  }
  return refit;
}

// The design of the calibration: the fitted directions (norm methods) or the given
// ones, with each interval's count.
estimators::Design DesignOf(const Trial& t, const CalibrationRequest& r) {
  estimators::Design d;
  d.K = r.reference;
  d.sigma = t.sigma;
  const estimators::CalibrationModel model(t.estimate.xi);
  for (const estimators::StaticObservation& o : t.observations) {
    d.directions.push_back(
        o.direction ? *o.direction : Eigen::Vector3d(model.Inverse(o.mean).normalized()));
    d.samples.push_back(o.sample_count);
  }
  return d;
}

// The estimated parameters that the intervals do not determine.
std::vector<std::string> Undetermined(const estimators::Crlb& bound, double K) {
  std::vector<std::string> names;
  for (int j = 0; j < estimators::kNumParams; ++j) {
    if (!bound.estimated[j]) continue;
    const double limit = j <= estimators::kSfZ     ? kMaxScaleFactorSd
                         : j <= estimators::kBiasZ ? kMaxBiasSdOfK * K
                                                   : kMaxAngleSdRad;
    if (!bound.observable[j] || !(bound.std[j] <= limit)) {
      names.emplace_back(estimators::ParamName(j));
    }
  }
  return names;
}

// The end of the initial static stretch: the samples with t < t_0 + init_static_s.
std::size_t InitialStretchEnd(std::span<const double> t, double init_static_s) {
  return static_cast<std::size_t>(
      std::lower_bound(t.begin(), t.end(), t.front() + init_static_s) - t.begin());
}

// Fits the chosen intervals again with the full weight (drift_weight.h).
void RefitWithFullWeight(std::span<const double> t, std::span<const Eigen::Vector3d> si,
                         const CalibrationRequest& r, Trial& trial,
                         CalibrationResult& result, const std::string& source) {
  const RandomWalkFit walk =
      FitRandomWalk(t, si, InitialStretchEnd(t, r.detection.init_static_s));
  const estimators::PositionCovariance C(IntervalMeanCovariance(
      t, trial.intervals, trial.used, trial.sigma, walk.random_walk));
  const estimators::Estimate full =
      estimators::SolveGaussHelmertNorm(trial.observations, r.reference, C);
  if (!full.ok()) {
    throw CalibrationError(source + ": the full-weight fit failed (" +
                           std::string(estimators::StatusName(full.status)) +
                           "): " + full.message);
  }
  trial.estimate = full;
  result.full_weight_variance_factor =
      estimators::FullWeightVarianceFactor(trial.observations, r.reference, C, full.xi);
  result.random_walk = walk;
  result.design.covariance = C;
}

}  // namespace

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

CalibrationResult CalibrateLog(std::span<const double> t,
                               std::span<const Eigen::Vector3d> readings,
                               const CalibrationRequest& request,
                               const std::string& source) {
  const std::vector<Eigen::Vector3d> si = ReadingsToSi(readings, request.scale);
  CalibrationResult result;
  Trial trial;
  if (request.user_intervals) {
    std::string note;
    trial = FitIntervals(UserIntervalRecords(*request.user_intervals, t, si, source),
                         request, note);
    if (!trial.diagnostics) {
      throw CalibrationError(source + ": the given intervals cannot be fitted: " + note);
    }
    result.choice = "intervals given by the user";
  } else {
    const MovingVarianceDetector detector(t, si, request.detection, source);
    trial = ChooseThreshold(detector, request, result);
  }
  if (request.reject_outliers) {
    trial = RejectOutliers(std::move(trial), request, result.outliers_removed);
  }
  if (request.full_weight) RefitWithFullWeight(t, si, request, trial, result, source);
  const std::optional<estimators::PositionCovariance> covariance =
      result.design.covariance;
  result.design = DesignOf(trial, request);
  result.design.covariance = covariance;
  result.bound = estimators::ComputeCrlb(
      request.method, estimators::CalibrationModel(trial.estimate.xi), result.design);
  if (const auto names = Undetermined(result.bound, request.reference); !names.empty()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw CalibrationError(
        source + ": the intervals do not determine " + list +
        " (not estimable, or an a-priori standard deviation beyond SF 0.1, bias 0.1 K, "
        "angle 5 deg): add positions out of the plane or cone the intervals lie in");
  }
  result.intervals = std::move(trial.intervals);
  result.used = std::move(trial.used);
  result.sigma = trial.sigma;
  result.observations = std::move(trial.observations);
  result.estimate = std::move(trial.estimate);
  result.diagnostics = std::move(*trial.diagnostics);
  const std::optional<double> factor = request.full_weight
                                           ? result.full_weight_variance_factor
                                           : result.diagnostics.variance_factor;
  result.covariance = std::max(1.0, factor.value_or(1.0)) * result.bound.covariance;
  return result;
}

}  // namespace mpcal::experiments
