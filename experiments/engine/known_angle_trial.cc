// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/engine/known_angle_trial.h"

#include <stdexcept>
#include <vector>

#include "estimators/gyro/known_angle.h"
#include "estimators/gyro/known_angle_data.h"

namespace mpcal::experiments {
namespace {

void CheckDesign(const KnownAngleDesign& design) {
  if (!design.log.known_angle_turns) {
    throw std::invalid_argument(
        "KnownAngleDesign.log.known_angle_turns: the known-angle method needs turns");
  }
  if (!design.log.mounting_rotation_rad.isZero(0.0)) {
    throw std::invalid_argument(
        "KnownAngleDesign.log.mounting_rotation_rad: not 0 (the bound's rho is the "
        "gyroscope's rotation against the accelerometer's frame, the fixture's)");
  }
  if (!(design.log.gyroscope.noise.white_sigma > 0.0)) {
    throw std::invalid_argument(
        "KnownAngleDesign.log: the gyroscope needs a white sigma > 0 (the fit weighs "
        "by it)");
  }
}

// (ROT) of the header: each turn from the rest before to the rest after.
std::vector<estimators::RotationRange> TurnRanges(const sim::SyntheticLog& log) {
  std::vector<estimators::RotationRange> turns;
  for (const sim::LogSegment& segment : log.segments) {
    if (segment.kind != sim::LogSegment::kTurn) continue;
    int axis = 0;
    segment.turn_rad.cwiseAbs().maxCoeff(&axis);
    turns.push_back({.samples = {static_cast<std::size_t>(segment.begin - 1),
                                 static_cast<std::size_t>(segment.end + 1)},
                     .axis = axis,
                     .angle_rad = segment.turn_rad[axis]});
  }
  return turns;
}

// The rests and turns of one log, weighted by the design's white sigma.
estimators::KnownAngleData DataOf(const KnownAngleDesign& design,
                                  const sim::SyntheticLog& log) {
  const std::vector<estimators::SampleRange> rests = sim::RestRanges(log);
  const std::vector<estimators::RotationRange> turns = TurnRanges(log);
  return estimators::KnownAngleDataFromRanges(log.t, log.gyroscope, rests, turns,
                                              design.log.gyroscope.noise.white_sigma);
}

}  // namespace

estimators::GyroEstimate RunKnownAngleTrial(const KnownAngleDesign& design,
                                            std::uint64_t seed, std::uint64_t trial) {
  CheckDesign(design);
  return estimators::CalibrateGyroByKnownAngles(
      DataOf(design, sim::GenerateLog(design.log, seed, trial)));
}

estimators::GyroParamMatrix KnownAngleTrialBound(const KnownAngleDesign& design,
                                                 std::uint64_t seed) {
  CheckDesign(design);
  sim::LogOptions noise_free = design.log;
  noise_free.accelerometer.noise = {};
  noise_free.gyroscope.noise = {};
  return estimators::KnownAngleBound(
      DataOf(design, sim::GenerateLog(noise_free, seed)),
      estimators::GyroFrameModel(design.log.gyroscope.model,
                                 design.log.gyroscope_rotation_rad));
}

}  // namespace mpcal::experiments
