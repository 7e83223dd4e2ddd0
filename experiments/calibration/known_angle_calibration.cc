// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/known_angle_calibration.h"

#include <algorithm>
#include <cmath>

#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "estimators/gyro/known_angle.h"
#include "estimators/gyro/known_angle_data.h"
#include "experiments/calibration/known_angle_turns.h"

namespace mpcal::experiments {
namespace {

// Which of the fixture's axes have no turn, as "x, z"; empty when all have one.
std::string AxesWithoutTurns(const std::vector<KnownAngleTurn>& turns) {
  std::string missing;
  for (int axis = 0; axis < 3; ++axis) {
    const bool turned = std::any_of(turns.begin(), turns.end(), [&](const auto& turn) {
      return turn.range.axis == axis;
    });
    if (!turned) missing += (missing.empty() ? "" : ", ") + std::string(1, "xyz"[axis]);
  }
  return missing;
}

// The axes without a turn, named: CalibrationError.
void CheckEveryAxisTurned(const std::vector<KnownAngleTurn>& turns, bool given,
                          double angle, const std::string& source) {
  const std::string missing = AxesWithoutTurns(turns);
  if (missing.empty()) return;
  throw CalibrationError(
      source + ": no turn of " + NumberText(RadToDeg(angle)) +
      " deg about the fixture's " + missing + " axis (" +
      (given ? "the section list has none"
             : "none found between two rests of the gyroscope: give the turns as "
               "intervals, x_rot, y_rot, z_rot of --intervals") +
      "): the known-angle method needs one about each");
}

}  // namespace

void CalibrateGyroscopeByKnownAngles(std::span<const double> t,
                                     std::span<const Eigen::Vector3d> gyro_si,
                                     std::span<const estimators::SampleRange> rests,
                                     const CalibrationRequest& request,
                                     const std::string& source,
                                     GyroCalibrationResult& gyro) {
  gyro.method = GyroMethod::kKnownAngle;
  gyro.segments_given = !request.rotation_intervals.empty();
  const double angle = RotationAngle(request);
  std::vector<estimators::SampleRange> rest_list(rests.begin(), rests.end());
  std::vector<KnownAngleTurn> turns;
  if (gyro.segments_given) {
    turns = GivenTurns(t, gyro_si, request.rotation_intervals,
                       RestRate(gyro_si, rest_list), angle, source);
  } else {
    FoundTurnSet found = FoundTurns(t, gyro_si, request.detection, angle, source);
    rest_list = std::move(found.rests);
    turns = std::move(found.turns);
  }
  CheckEveryAxisTurned(turns, gyro.segments_given, angle, source);
  gyro.poses = static_cast<int>(rest_list.size());
  gyro.sigma = PooledGyroSigma(t, gyro_si, rest_list);
  std::vector<estimators::RotationRange> ranges;
  for (const KnownAngleTurn& turn : turns) ranges.push_back(turn.range);
  const estimators::KnownAngleData data =
      estimators::KnownAngleDataFromRanges(t, gyro_si, rest_list, ranges, gyro.sigma);
  gyro.estimate = estimators::CalibrateGyroByKnownAngles(data);
  if (!gyro.estimate.ok()) {
    throw CalibrationError(source + ": the gyroscope's fit by known angles failed (" +
                           std::string(estimators::StatusName(gyro.estimate.status)) +
                           "): " + gyro.estimate.message);
  }
  CheckGyroDetermined(gyro.estimate, "the turns of known angle", source);
  gyro.covariance =
      std::max(1.0, gyro.estimate.variance_factor) * gyro.estimate.covariance;
  const std::vector<estimators::KnownAngleResidual> residuals =
      estimators::KnownAngleResiduals(data, estimators::GyroFrameModel(gyro.estimate.xi));
  for (std::size_t i = 0; i < turns.size(); ++i) {
    const KnownAngleTurn& turn = turns[i];
    gyro.segments.push_back({.name = turn.name,
                             .start_s = turn.start_s,
                             .end_s = turn.end_s,
                             .axis = turn.range.axis,
                             .angle_rad = turn.range.angle_rad,
                             .chi2 = residuals[rest_list.size() + i].chi2});
  }
}

}  // namespace mpcal::experiments
