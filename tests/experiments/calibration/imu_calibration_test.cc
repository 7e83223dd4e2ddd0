// SPDX-License-Identifier: BSD-3-Clause
// CalibrateImuLog on logs of `mpcal simulate-log` without a turntable: the truth of
// both sensors recovered from a noise-free log, and apply's two corrections.
#include "experiments/calibration/imu_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "experiments/calibration/apply_calibration.h"
#include "experiments/calibration/calibration_file.h"
#include "sim/sensor_truth.h"
#include "tests/experiments/calibration/simulated_calibration.h"

namespace mpcal::experiments::testing {
namespace {

using nlohmann::json;

CalibrationRequest ImuInUnits() {
  CalibrationRequest r = InUnits(ImuCountsRequest(), LogUnit::kMps2);
  r.gyro_units = LogUnit::kDps;
  r.gyro_nominal_scale.reset();
  return r;
}

// The gyroscope's truth to 1e-9 of each parameter's scale (1 for SF and angles
// [rad], 1 rad/s for the bias). The integration's error, fourth order in the sample
// period (estimators/internal/rotation_integration.h), was 6.5e-9 at 200 Hz on such moves
// (gyro_integration_test), so 6.5e-9 / (409.6 / 200)^4 = 4e-10 here; exact readings
// leave the rounding of the means and the accelerometer's 1e-11
// (log_calibration_test). The truth's own parameters are >= 1.7e-3 (5e-4 rad for
// the smallest angle), so a fit that missed them fails by 1e5 or more.
//
// Then apply with the IMU file: both sensors' columns corrected by their own matrix
// and offset. At rest the accelerometer's corrected norm is g and the gyroscope's
// corrected reading the Earth-free zero: its bias removed to the fit's 1e-9 rad/s,
// times |matrix| ~ 1, and %.9g's rounding (5e-9 relative).
TEST(NoiseFreeImuLog, RecoversBothSensorsTruthAndApplyCorrectsBoth) {
  const StudyConfig study = NoiseFreeImuStudy();
  const SimulatedRecording rec = SimulateRecording(study, study.seed);
  CalibrationRequest request = ImuInUnits();
  request.detection.init_static_s = 6.0;
  const ImuCalibrationResult result =
      CalibrateImuLog(rec.log.t, rec.log.series[0], rec.log.series[1], request, "imu");
  EXPECT_EQ(result.gyroscope.poses, 16);
  const estimators::GyroFrameModel truth(study.sensors[1].truth,
                                         study.sensors[1].frame_rotation_rad);
  for (int j = 0; j < estimators::kNumGyroParams; ++j) {
    EXPECT_NEAR(result.gyroscope.estimate.xi[j], truth.xi()[j], 1e-9)
        << estimators::GyroParamName(j);
  }
  for (int j = 0; j < estimators::kNumParams; ++j) {
    const double scale =
        j >= estimators::kBiasX && j <= estimators::kBiasZ ? 9.80665 : 1.0;
    EXPECT_NEAR(result.accelerometer.estimate.xi[j], study.sensors[0].truth.xi()[j],
                1e-11 * scale)
        << estimators::ParamName(j);
  }
  CalibrationProvenance provenance;
  provenance.columns = "0,1,2,3";
  const std::vector<AppliedCalibration> both = ParseCalibrationFile(
      ImuCalibrationJson(result, provenance, "0,4,5,6"), "calibration.json");
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[1].columns, "0,4,5,6");
  const std::string applied =
      ApplyCalibration(both, rec.text, "imu.csv", "", "made by: a test");
  const RecordedLog out =
      ParseRecordedLog(applied, "applied.csv", {"0,1,2,3", "0,4,5,6"});
  const double g = 9.80665;
  for (std::size_t k = 0; k < 1000; ++k) {  // the initial static stretch
    EXPECT_NEAR(out.series[0][k].norm(), g, 1e-8 * g) << k;
    EXPECT_LT(out.series[1][k].norm(), 1e-8) << k;
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
