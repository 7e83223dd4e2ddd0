// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/imu_calibration_study.h"

#include <cmath>
#include <utility>
#include <vector>

#include "estimators/gyro/gyro_frame_model.h"
#include "estimators/gyro/stream_offset.h"
#include "experiments/commands/calibration_study.h"

namespace mpcal::experiments {
namespace {

// The RMS of |w| over the rows that move: the scale of the gyroscope's design
// scores (the reference the integration itself does not use).
double MovingRmsRate(const sim::RecordedMotion& motion) {
  double sum = 0.0;
  std::size_t rows = 0;
  for (const Eigen::Vector3d& w : motion.rate_radps) {
    if (w.isZero(0.0)) continue;
    sum += w.squaredNorm();
    ++rows;
  }
  return rows > 0 ? std::sqrt(sum / static_cast<double>(rows)) : 0.0;
}

}  // namespace

sim::RecordedMotion CalibrationMotion(std::span<const double> t,
                                      std::span<const Eigen::Vector3d> accelerometer_si,
                                      std::span<const Eigen::Vector3d> gyroscope_si,
                                      const ImuCalibrationResult& result,
                                      const std::string& name) {
  const CalibrationResult& accel = result.accelerometer;
  const GyroCalibrationResult& gyro = result.gyroscope;
  const estimators::CalibrationModel accel_model(accel.estimate.xi);
  const estimators::GyroFrameModel gyro_model(gyro.estimate.xi);
  std::vector<Eigen::Vector3d> shifted;
  if (gyro.time_offset.applied_s != 0.0) {
    shifted = estimators::ShiftedRate(t, gyroscope_si, gyro.time_offset.applied_s);
    gyroscope_si = shifted;
  }
  const std::vector<estimators::SampleRange> rests = UsedRests(accel);
  const std::size_t first = rests.front().begin;
  const std::size_t rows = rests.back().end - first;
  sim::RecordedMotion motion{.name = name};
  motion.t.assign(t.begin() + static_cast<std::ptrdiff_t>(first),
                  t.begin() + static_cast<std::ptrdiff_t>(first + rows));
  motion.specific_force_mps2.resize(rows);
  motion.rate_radps.resize(rows);
  for (std::size_t k = 0; k < rows; ++k) {  // the motions' rows, calibrated
    motion.specific_force_mps2[k] = accel_model.Inverse(accelerometer_si[first + k]);
    motion.rate_radps[k] = gyro_model.Inverse(gyroscope_si[first + k]);
  }
  for (const estimators::SampleRange& rest : rests) {
    motion.rests.push_back({rest.begin - first, rest.end - first});
  }
  sim::CloseRests(motion, accel.setup.reference);
  return motion;
}

StudyConfig CalibrationImuStudy(const ImuCalibrationResult& result, double sample_rate_hz,
                                const std::string& positions_csv,
                                std::shared_ptr<const sim::RecordedMotion> motion,
                                int trials, const std::string& made_by) {
  StudyConfig study = CalibrationStudy(result.accelerometer, sample_rate_hz,
                                       positions_csv, trials, made_by);
  const GyroCalibrationResult& gyro = result.gyroscope;
  const estimators::GyroFrameModel model(gyro.estimate.xi);
  study.noise_generation = sim::NoiseGeneration::kRaw;  // the integration's samples
  SensorStudyConfig gyroscope;
  gyroscope.kind = sim::SensorKind::kGyroscope;
  gyroscope.integration = true;
  gyroscope.reference = MovingRmsRate(*motion);
  gyroscope.truth = model.paper();
  gyroscope.frame_rotation_rad = model.rho_rad();
  gyroscope.noise.white_sigma = gyro.sigma;
  // calibrate's fixed bias (initial rest) has no study: the nearest, which observes
  // it at the same rest, says so in report.md.
  if (gyro.bias == estimators::GyroBiasSource::kAllRests) {
    gyroscope.integration_bias = estimators::GyroBiasSource::kAllRests;
  }
  study.sensors.push_back(gyroscope);
  study.log.motion = MotionFile{std::move(motion)};
  for (std::size_t k = 0; k < gyro.motions.size(); ++k) {
    if (gyro.motions[k].left_out)
      study.log.motions_left_out.push_back(static_cast<int>(k));
  }
  Validate(study);
  return study;
}

}  // namespace mpcal::experiments
