// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/engine/integration_trial.h"

#include <Eigen/LU>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimators/gyro/integration_data.h"
#include "estimators/solvers/method.h"

namespace mpcal::experiments {
namespace {

void CheckWhiteNoise(const sim::LogOptions& log) {
  if (!(log.accelerometer.noise.white_sigma > 0.0 &&
        log.gyroscope.noise.white_sigma > 0.0)) {
    throw std::invalid_argument(
        "IntegrationDesign.log: both sensors need a white sigma > 0 (the fits weigh "
        "by it)");
  }
}

// The log of one trial: on the design's recorded motion, or on its generated one.
sim::SyntheticLog TrialLog(const IntegrationDesign& design, const sim::LogOptions& log,
                           std::uint64_t seed, std::uint64_t trial) {
  if (design.motion) return sim::SimulateMotionReadings(log, *design.motion, seed, trial);
  return sim::GenerateLog(log, seed, trial);
}

// The poses and motions of one log, weighted by the design's white sigmas.
estimators::IntegrationData DataOf(const IntegrationDesign& design,
                                   const sim::SyntheticLog& log) {
  const std::vector<estimators::SampleRange> rests = sim::RestRanges(log);
  estimators::IntegrationData data = estimators::IntegrationDataFromIntervals(
      log.t, log.accelerometer, log.gyroscope, rests,
      design.log.accelerometer.noise.white_sigma, design.log.gyroscope.noise.white_sigma);
  for (const int k : design.motions_left_out) {
    if (k < 0 || static_cast<std::size_t>(k) >= data.motions.size()) {
      throw std::invalid_argument("IntegrationDesign.motions_left_out: motion " +
                                  std::to_string(k) + " is not one of the log's " +
                                  std::to_string(data.motions.size()));
    }
    data.motions[static_cast<std::size_t>(k)].left_out = true;
  }
  return data;
}

estimators::Estimate FitAccelerometer(const estimators::IntegrationData& data,
                                      double gravity) {
  std::vector<estimators::StaticObservation> observations;
  observations.reserve(data.poses.size());
  for (const estimators::StaticPose& pose : data.poses) {
    observations.push_back({.mean = pose.accelerometer_mean,
                            .sample_count = pose.samples,
                            .sigma = data.accelerometer_sigma,
                            .direction = std::nullopt});
  }
  return estimators::Calibrate(estimators::Method::kNorm, observations, gravity);
}

}  // namespace

IntegrationTrialResult RunIntegrationTrial(const IntegrationDesign& design,
                                           std::uint64_t seed, std::uint64_t trial) {
  CheckWhiteNoise(design.log);
  const sim::SyntheticLog log = TrialLog(design, design.log, seed, trial);
  const estimators::IntegrationData data = DataOf(design, log);
  IntegrationTrialResult result;
  result.accelerometer = FitAccelerometer(data, design.log.gravity_mps2);
  if (!result.accelerometer.ok()) {
    result.gyroscope.status = result.accelerometer.status;
    result.gyroscope.message =
        "the accelerometer's fit failed: " + result.accelerometer.message;
    return result;
  }
  result.gyroscope = estimators::CalibrateGyroByIntegration(
      data, estimators::CalibrationModel(result.accelerometer.xi),
      design.log.gravity_mps2, design.options);
  return result;
}

estimators::GyroParamMatrix IntegrationBound(const IntegrationDesign& design,
                                             std::uint64_t seed) {
  CheckWhiteNoise(design.log);
  sim::LogOptions noise_free = design.log;
  noise_free.accelerometer.noise = {};
  noise_free.gyroscope.noise = {};
  const estimators::IntegrationData data =
      DataOf(design, TrialLog(design, noise_free, seed, 0));
  const estimators::GyroParamMatrix information = estimators::IntegrationInformation(
      data, design.log.accelerometer.model,
      estimators::GyroFrameModel(design.log.gyroscope.model,
                                 design.log.gyroscope_rotation_rad),
      design.log.gravity_mps2, design.options);
  const Eigen::FullPivLU<estimators::GyroParamMatrix> lu(information);
  if (!lu.isInvertible()) {
    throw UndeterminedIntegration(
        "the rotations between the poses do not determine the gyroscope's 12 "
        "parameters (turn about every axis)");
  }
  return lu.inverse();
}

}  // namespace mpcal::experiments
