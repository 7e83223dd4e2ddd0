// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The calibration of one sensor from a recorded log, by the same estimators as the
// Monte Carlo (estimators/): the positions found in the log (logs/static_intervals.h)
// or given by the user, one observation per interval, the fit, its diagnostics and
// the bound of its own design.
//
// Observation of interval i: its mean reading (SI), its sample count N_i and the
// white noise per sample sigma, pooled over the used intervals,
//
//   sigma^2 = sum_i sum_axes (N_i - 1) s_ia^2 / sum_i 3 (N_i - 1)            (P)
//
// (the white noise is the sensor's, the same in every pose: pooling gives it
// 3 sum (N_i - 1) degrees of freedom instead of 3 (N_i - 1)), so each interval weighs
// N_i / sigma^2, from its own sample count and the measured scatter.
//
// The detector's threshold (a multiplier of the initial static stretch's own
// variance) is chosen by the fit: among the candidate multipliers, the one whose
// intervals give the smallest a-posteriori variance factor sigma0^2
// (estimators/solvers/fit_diagnostics.h) — motion that leaks into an interval biases its
// mean and shows as misclosure [Tedaldi2014].
//
// The fit is refused (CalibrationError, exit 1) when it does not converge, and when
// the intervals do not determine a parameter: not estimable at the fit (the bound's
// range test, estimators/bound/crlb.h), or with an a-priori standard deviation beyond
// what any calibration could mean (SF 0.1, bias 0.1 K, angle 5 deg): the parameters
// are named, never reported as numbers.
// That check also runs before each fit on a rough design (identifiability.h), so
// poses on one plane are named rather than left to diverge.
//
// Nothing the log contradicts is fitted over silently (each change a note of the
// result): the detector's initial stretch is cut at its first motion
// (static_intervals.h); intervals not read from the sensor (interval_checks.h:
// frozen, at the ADC rail, far from gravity) are left out, and refused when none
// else fits; with --positions, an interval whose direction is not its listed one is
// refused (ConfigError).

#include <Eigen/Core>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/bound/crlb.h"
#include "estimators/bound/mounted_crlb.h"
#include "estimators/model/estimate.h"
#include "estimators/model/observation.h"
#include "estimators/solvers/fit_diagnostics.h"
#include "estimators/solvers/method.h"
#include "experiments/calibration/calibration_request.h"
#include "experiments/calibration/drift_weight.h"
#include "experiments/calibration/log_units.h"
#include "experiments/logs/static_intervals.h"
#include "experiments/logs/user_intervals.h"

namespace mpcal::experiments {

// A log that cannot be calibrated as asked: the fit fails, or the positions do not
// determine the parameters. The CLI exits 1 on it (the input was readable).
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a calibration ran with: the request's decisions (calibration_request.h) and
// the log's scale, given or estimated from the log.
struct CalibrationSetup {
  LogSensor sensor = LogSensor::kAccelerometer;
  estimators::Method method = estimators::Method::kNorm;
  // K [SI]: local gravity (accelerometer) or the turntable's rate (gyroscope, MMPM).
  double reference = 0.0;
  bool reference_default = false;  // standard gravity, not given
  LogScale scale;
  // The norm method only, not with reject_outliers: after the intervals are chosen
  // (by the diagonal fit's sigma0, as above), fit them again weighted by the
  // covariance of their means under white noise and the random walk measured in the
  // initial static stretch (drift_weight.h).
  FitWeighting weighting = FitWeighting::kDiagonal;
  // MSPM with the sensor's rotation in its fixture (request.mounting).
  estimators::MountingRotation mounting = estimators::MountingRotation::kNone;
};

// The mounting rotation of an MSPM fit that estimated it (mounting_rotation.h): phi,
// its reported covariance (the same max(1, sigma0^2) times the bound's as the nine),
// and the bound of the twelve at the estimate (mounted_crlb.h), whose xi block is
// then the nine's bound.
struct MountingResult {
  Eigen::Vector3d phi_rad = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // [rad^2]
  estimators::MountedCrlb bound;
};

// One candidate threshold of the detector and what its intervals gave.
struct ThresholdCandidate {
  double multiplier = 0.0;
  int intervals = 0;
  std::optional<double> variance_factor;  // sigma0^2 of its fit, if it converged
  std::string note;                       // why it was not usable
};

struct CalibrationResult {
  CalibrationSetup setup;
  std::vector<LogInterval> intervals;  // every interval found, used or not (reason)
  std::vector<std::size_t> used;       // indices into intervals, in fit order
  std::vector<ThresholdCandidate> candidates;
  std::optional<double> multiplier;  // the chosen one (none with user intervals)
  std::string choice;                // why, in words
  double sigma = 0.0;                // (P) [SI]
  std::vector<estimators::StaticObservation> observations;  // [SI], one per used
  estimators::Estimate estimate;                            // [SI]
  estimators::FitDiagnostics diagnostics;
  // The design of this calibration (fitted or given directions, K, sigma, N_i) and
  // its bound at the estimate: the a-priori covariance the a-posteriori one is
  // sigma0^2 times.
  estimators::Design design;
  estimators::Crlb bound;
  // The covariance reported: max(1, sigma0^2) times the bound's. sigma0 < 1 is no
  // evidence of less noise than the within-interval scatter measured (3 sum (N_i -
  // 1) degrees of freedom against sigma0's n - 9), and the threshold is chosen for
  // the smallest sigma0, which biases it low; sigma0 > 1 is misclosure the noise
  // does not explain (motion in an interval, a model error), and inflates it.
  estimators::ParamMatrix covariance = estimators::ParamMatrix::Zero();
  // With the mounting rotation estimated: the calibrated output is in the fixture's
  // frame, (M2); bound.covariance and bound.std are then the twelve's bound restricted
  // to the nine (bound.fisher, rank and observable stay the nine's, which decided
  // estimability).
  std::optional<MountingResult> mounting;
  int outliers_removed = 0;
  // With the full weight: the random walk of the initial stretch (drift_weight.h) and
  // the full-weight fit's sigma0^2 (FullWeightVarianceFactor), which scales the
  // reported covariance instead of the diagonal fit's; the design has the
  // covariance, so the bound is the full-noise one. The diagnostics (and the
  // threshold's choice) stay those of the diagonal fit.
  std::optional<RandomWalkFit> random_walk;
  std::optional<double> full_weight_variance_factor;
  // What the log contradicted and what the calibration did about it (an initial
  // stretch cut at its first motion, intervals rejected as not a pose of the sensor,
  // glitches dropped), one sentence each: `mpcal calibrate` prints them and writes
  // them to calibration.json ("log_notes") and report.md. Empty for a clean log.
  std::vector<std::string> notes;
};

// Calibrates one sensor (request.sensor accelerometer or gyroscope; an imu's is
// CalibrateImuLog's: std::invalid_argument) from the log's time column t [s] and the
// sensor's readings (in the log's units). The detector runs once: on the readings in
// SI, or, when the nominal scale is estimated (NeedsNominalScaleEstimate), on the
// counts, whose intervals give the scale and then, read in SI
// (MovingVarianceDetector::WithSamples), the fit. Throws ConfigError for a request
// Validate refuses and for requests the log cannot meet as given (too few intervals,
// a positions count that differs from the intervals' — naming both), and
// CalibrationError for a fit that fails or leaves parameters undetermined.
CalibrationResult CalibrateLog(std::span<const double> t,
                               std::span<const Eigen::Vector3d> readings,
                               const CalibrationRequest& request,
                               const std::string& source);

}  // namespace mpcal::experiments
