// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The calibration layer's tests run it on logs of `mpcal simulate-log` (SimulateLog:
// the very text the command writes, and its truth.json), read back as a recorded log
// (ParseRecordedLog) and calibrated (CalibrateLog) as `mpcal calibrate` would, and
// compare what calibration.json reports with the truth in the file's own units.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimators/gyro/gyro_frame_model.h"
#include "estimators/model/calibration_model.h"
#include "experiments/calibration/imu_calibration.h"
#include "experiments/calibration/log_calibration.h"
#include "experiments/config/study_config.h"
#include "experiments/logs/recorded_log.h"

namespace mpcal::experiments::testing {

// log_handheld.yaml's overrides for a short log of the same kind (raw counts, the
// hand's motion, +-10 % jitter): 20 poses of 400 samples after a 35 s rest.
inline const std::vector<std::string> kShortHandheld = {
    "positions=fibonacci:20", "samples_per_position=400", "log.initial_static_s=35"};

// The study files of the worked examples (experiments/configs/), with overrides.
StudyConfig ExampleStudy(const std::string& file,
                         const std::vector<std::string>& overrides = {});

// One simulated log: its text, truth.json, and the text read back with the
// accelerometer's columns (series[0]: 0,1,2,3) and the gyroscope's (series[1]:
// 0,4,5,6).
struct SimulatedRecording {
  std::string text;
  nlohmann::json truth;
  RecordedLog log;
};
SimulatedRecording SimulateRecording(const StudyConfig& config, std::uint64_t seed);

// The request `mpcal calibrate` makes of a count log of the examples' ADC:
// accelerometer --units counts --nominal-scale 300 (counts per m/s^2), MPM at
// standard gravity; gyroscope --units counts --nominal-scale 100 --nominal-unit dps,
// MMPM at 30 deg/s.
CalibrationRequest AccelerometerCountsRequest();
CalibrationRequest TurntableGyroscopeCountsRequest();
// `calibrate --sensor imu --units counts --nominal-scale 300 --gyro-nominal-scale
// 100`: the accelerometer's settings above and the gyroscope's count scale.
CalibrationRequest ImuCountsRequest();
// The request with the sensor's columns in `unit` (no nominal scale).
CalibrationRequest InUnits(CalibrationRequest request, LogUnit unit);
// log_imu.yaml's sensors in units (mps2, dps) at 409.6 Hz, 16 poses of 3 s by hand
// after 8 s static (calibrate it with init_static_s 6), every noise taken away: a
// log of the true readings.
StudyConfig NoiseFreeImuStudy();

// A parameter vector of calibration.json: the order of estimators::ParamIndex, in
// truth.json's units (SF relative to the nominal scale, the bias in the log's units:
// the file's bias_mg or bias_dps converted by the scale its "units" record, the
// angles in degrees).
struct ReportedCalibration {
  estimators::ParamVector parameters;
  estimators::ParamVector standard_deviation;  // a posteriori
  estimators::ParamVector standard_deviation_a_priori;
};
// The three groups of calibration.json as written by CalibrationJson.
ReportedCalibration ReadReported(const nlohmann::json& calibration);
ReportedCalibration Reported(const CalibrationResult& result);

// The true parameters of `sensor` ("accelerometer" | "gyroscope") in truth.json, in
// calibration.json's units: scale_factor, bias_log_units, nonorthogonality_deg.
estimators::ParamVector TrueParameters(const nlohmann::json& truth,
                                       const std::string& sensor);

// The gyroscope's twelve of an IMU's calibration.json (its "gyroscope" object) and
// of truth.json, in truth.json's units as above (rho = frame_rotation_deg last).
struct ReportedGyroCalibration {
  estimators::GyroParamVector parameters, standard_deviation;
};
ReportedGyroCalibration ReadReportedGyroscope(const nlohmann::json& gyroscope);
estimators::GyroParamVector TrueGyroParameters(const nlohmann::json& truth);

// The comma-separated fields of one line of an applied log.
std::vector<std::string> Fields(const std::string& line);
// The lines of `text` that are not comments.
std::vector<std::string> DataLines(const std::string& text);

}  // namespace mpcal::experiments::testing
