// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/imu_calibration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "estimators/gyro/integration_data.h"
#include "estimators/gyro/stream_offset.h"
#include "experiments/calibration/known_angle_calibration.h"

namespace mpcal::experiments {
namespace {

// The limits of log_calibration.h, for the gyroscope's a-priori deviations [SI].
constexpr double kMaxScaleFactorSd = 0.1;
constexpr double kMaxBiasSdRadps = 0.1;
constexpr double kMaxAngleSdRad = 5.0 * kRadPerDeg;
// The white noise given to the fit of a noise-free log [rad/s].
constexpr double kNoiseFreeSigmaRadps = 1e-12;

std::vector<GyroRestTimes> RestTimes(std::span<const double> t,
                                     const std::vector<estimators::SampleRange>& rests) {
  std::vector<GyroRestTimes> times;
  for (const estimators::SampleRange& r : rests) {
    times.push_back({.start_s = t[r.begin], .end_s = t[r.end - 1]});
  }
  return times;
}

// The rests that do not read zero (gyro_rests.h), as one note.
std::vector<std::string> RestNotes(const std::vector<GyroRest>& rests) {
  int off = 0;
  for (const GyroRest& r : rests) off += r.reads_zero ? 0 : 1;
  if (off == 0) return {};
  return {"the corrected gyroscope does not read zero at rest in " + std::to_string(off) +
          " of " + std::to_string(rests.size()) +
          " static intervals (its mean beyond 3 sigma of that mean plus the Earth's "
          "rate on some axis; rests.csv): a bias that drifts between the rests, or "
          "motion the model does not explain"};
}

// The motions that may clip (gyro_saturation.h), found and said; CalibrationError
// when too few are left for the twelve. Returns whether each motion is used.
std::vector<bool> UsedMotions(std::span<const double> t,
                              std::span<const Eigen::Vector3d> readings,
                              std::span<const Eigen::Vector3d> si,
                              const std::vector<estimators::SampleRange>& rests,
                              const CalibrationRequest& request,
                              GyroCalibrationResult& gyro, const std::string& source) {
  const SaturationOptions options{.units = GyroscopeUnits(request),
                                  .full_scale_radps = request.gyro_full_scale_radps};
  gyro.clipped = FindClippedMotions(t, readings, si, rests, options);
  std::vector<bool> used(rests.size() - 1, true);
  if (gyro.clipped.empty()) return used;
  for (const ClippedMotion& c : gyro.clipped) {
    used[static_cast<std::size_t>(c.motion)] = false;
  }
  const int motions = static_cast<int>(used.size());
  gyro.notes.push_back(ClippedMotionsNote(gyro.clipped, motions, options));
  const int kept = motions - static_cast<int>(gyro.clipped.size());
  const int bias_rows = gyro.bias == estimators::GyroBiasSource::kAllRests
                            ? 3 * static_cast<int>(rests.size())
                            : 3;
  if (2 * kept + bias_rows < estimators::kNumGyroParams) {
    throw CalibrationError(source + ": " + gyro.notes.back() + "; " +
                           std::to_string(kept) +
                           " motions are too few to calibrate the gyroscope: turn it "
                           "more slowly");
  }
  return used;
}

}  // namespace

// (P) of log_calibration.h over the rests, for the gyroscope's readings.
double PooledGyroSigma(std::span<const double> t, std::span<const Eigen::Vector3d> si,
                       const std::vector<estimators::SampleRange>& rests) {
  double sum = 0.0, dof = 0.0;
  for (const estimators::SampleRange& r : rests) {
    const LogInterval in = IntervalOf(t, si, r.begin, r.end);
    const double n1 = static_cast<double>(in.samples) - 1.0;
    sum += n1 * in.std.squaredNorm();
    dof += 3.0 * n1;
  }
  const double sigma = dof > 0.0 ? std::sqrt(sum / dof) : 0.0;
  return std::max(sigma, kNoiseFreeSigmaRadps);
}

void CheckGyroDetermined(const estimators::GyroEstimate& e, const std::string& data,
                         const std::string& source) {
  std::string names;
  for (int j = 0; j < estimators::kNumGyroParams; ++j) {
    const double limit = j <= estimators::kSfZ     ? kMaxScaleFactorSd
                         : j <= estimators::kBiasZ ? kMaxBiasSdRadps
                                                   : kMaxAngleSdRad;
    const double sd = std::sqrt(e.covariance(j, j));
    if (!(sd > 0.0 && sd <= limit)) {
      names += (names.empty() ? "" : ", ") + std::string(estimators::GyroParamName(j));
    }
  }
  if (!names.empty()) {
    throw CalibrationError(source + ": " + data + " do not determine the gyroscope's " +
                           names +
                           " (an a-priori standard deviation beyond SF 0.1, bias 0.1 "
                           "rad/s, angle 5 deg): turn the IMU about every axis");
  }
}

ImuCalibrationResult CalibrateImuLog(std::span<const double> t,
                                     std::span<const Eigen::Vector3d> accelerometer,
                                     std::span<const Eigen::Vector3d> gyroscope,
                                     const CalibrationRequest& request,
                                     const std::string& source) {
  if (request.sensor != CalibrationSensor::kImu) {
    throw std::invalid_argument("CalibrateImuLog: sensor " +
                                std::string(CalibrationSensorName(request.sensor)) +
                                ": that is CalibrateLog's");
  }
  Validate(request);
  ImuCalibrationResult result;
  GyroCalibrationResult& gyro = result.gyroscope;
  gyro.scale = GyroscopeScale(request);
  gyro.bias = GyroBias(request);
  result.accelerometer =
      CalibrateLog(t, accelerometer, AccelerometerRequest(request), source);
  const CalibrationResult& accel = result.accelerometer;
  const std::vector<Eigen::Vector3d> accel_si =
      ReadingsToSi(accelerometer, accel.setup.scale);
  const std::vector<Eigen::Vector3d> gyro_si = ReadingsToSi(gyroscope, gyro.scale);
  const std::vector<estimators::SampleRange> rests = UsedRests(accel);
  gyro.poses = static_cast<int>(rests.size());
  if (GyroMethodOf(request) == GyroMethod::kKnownAngle) {
    CalibrateGyroscopeByKnownAngles(t, gyro_si, rests, request, source, gyro);
    return result;
  }
  gyro.sigma = PooledGyroSigma(t, gyro_si, rests);
  const std::vector<bool> used =
      UsedMotions(t, gyroscope, gyro_si, rests, request, gyro, source);
  const estimators::CalibrationModel accel_model(accel.estimate.xi);
  gyro.time_offset =
      GyroStreamOffset(t, accel_si, gyro_si, accel_model, rests, used,
                       request.gyro_time_offset.value_or(GyroTimeOffsetRequest{}));
  // The fit reads the gyroscope aligned with the accelerometer (its white noise, the
  // samples' as recorded: gyro.sigma above).
  std::vector<Eigen::Vector3d> aligned;
  std::span<const Eigen::Vector3d> rate = gyro_si;
  if (gyro.time_offset.applied_s != 0.0) {
    aligned = estimators::ShiftedRate(t, gyro_si, gyro.time_offset.applied_s);
    rate = aligned;
  }
  estimators::IntegrationData data = estimators::IntegrationDataFromIntervals(
      t, accel_si, rate, rests, accel.sigma, gyro.sigma);
  for (std::size_t m = 0; m < used.size(); ++m) data.motions[m].left_out = !used[m];
  gyro.latitude_rad = request.latitude_rad;
  estimators::IntegrationOptions options{
      .bias = gyro.bias, .latitude_rad = request.latitude_rad, .solver = {}};
  if (options.latitude_rad) options.solver.max_iterations = kEarthRateFitSteps;
  gyro.estimate = estimators::CalibrateGyroByIntegration(data, accel_model,
                                                         accel.setup.reference, options);
  if (!gyro.estimate.ok()) {
    throw CalibrationError(source + ": the gyroscope's fit by integration failed (" +
                           std::string(estimators::StatusName(gyro.estimate.status)) +
                           "): " + gyro.estimate.message +
                           (gyro.clipped.empty() ? "" : "; " + gyro.notes.front()));
  }
  CheckGyroDetermined(gyro.estimate, "the rotations between the static intervals",
                      source);
  gyro.covariance =
      std::max(1.0, gyro.estimate.variance_factor) * gyro.estimate.covariance;
  gyro.rests = CheckGyroRests(data, RestTimes(t, rests), gyro.estimate.xi,
                              gyro.covariance, gyro.bias, gyro.estimate.earth_rate);
  for (std::string& note : RestNotes(gyro.rests)) gyro.notes.push_back(note);
  gyro.g_sensitivity = CheckGSensitivity(data, accel_model, gyro.estimate);
  if (gyro.g_sensitivity && gyro.g_sensitivity->p_value < kGSensitivityP) {
    gyro.notes.push_back(
        "the gyroscope's rests follow the specific force beyond their noise "
        "(g-sensitivity: chi2 " +
        FormatNumber(gyro.g_sensitivity->chi2) +
        " over 9 terms, p = " + FormatNumber(gyro.g_sensitivity->p_value) +
        "); the fit does not model it, so it is in the bias and the rotations");
  }
  gyro.motions = CheckGyroMotions(data, accel_model, accel.setup.reference,
                                  gyro.estimate.xi, options, gyro.estimate.heading_rad);
  if (std::string note = MisfitMotionsNote(gyro.motions); !note.empty()) {
    gyro.notes.push_back(std::move(note));
  }
  return result;
}

std::string GyroBiasFrom(const GyroCalibrationResult& gyro) {
  if (gyro.method == GyroMethod::kKnownAngle) {
    return "the means of the " + std::to_string(gyro.poses) +
           " static intervals, each an observation of zero rate (the Earth's rate not "
           "modelled), fitted jointly with the turns (which see it too when an axis "
           "is turned both ways)";
  }
  if (gyro.bias == estimators::GyroBiasSource::kAllRests && gyro.latitude_rad) {
    return "estimated jointly with the rotations, each of the " +
           std::to_string(gyro.rests.size()) +
           " static intervals an observation of the Earth's rate at latitude " +
           FormatNumber(RadToDeg(*gyro.latitude_rad)) +
           " deg, with north's heading "
           "fitted (" +
           std::to_string(gyro.estimate.heading_rad.size()) +
           " heading(s), one for each run of poses the used motions join) "
           "(--gyro-bias all-rests --latitude-deg)";
  }
  if (gyro.bias == estimators::GyroBiasSource::kAllRests) {
    return "estimated jointly with the rotations, each of the " +
           std::to_string(gyro.rests.size()) +
           " static intervals an observation of zero rate (the Earth's rate not "
           "modelled) (--gyro-bias all-rests)";
  }
  const GyroRest& first = gyro.rests.front();
  return "fixed to the mean of the first static interval used (t = " +
         NumberText(first.start_s) + " to " + NumberText(first.end_s) + " s, " +
         std::to_string(first.samples) +
         " samples), not fitted; the other nine parameters fitted at it "
         "(--gyro-bias initial-rest)";
}

std::vector<estimators::SampleRange> UsedRests(const CalibrationResult& accel) {
  std::vector<estimators::SampleRange> ranges;
  for (const std::size_t i : accel.used) {
    ranges.push_back({accel.intervals[i].begin, accel.intervals[i].end});
  }
  std::sort(ranges.begin(), ranges.end(),
            [](const auto& a, const auto& b) { return a.begin < b.begin; });
  return ranges;
}

}  // namespace mpcal::experiments
