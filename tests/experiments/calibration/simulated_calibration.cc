// SPDX-License-Identifier: BSD-3-Clause
#include "tests/experiments/calibration/simulated_calibration.h"

#include <sstream>

#include "estimators/base/units.h"
#include "experiments/calibration/calibration_file.h"
#include "experiments/commands/simulate_log_command.h"
#include "experiments/config/study_yaml.h"
#include "sim/sensor_truth.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

using nlohmann::json;

// Three consecutive entries of a parameter vector from a list of 3 numbers.
void Put(const json& list, int first, estimators::ParamVector& v) {
  for (int a = 0; a < 3; ++a) v[first + a] = list.at(static_cast<std::size_t>(a));
}

estimators::ParamVector Group(const json& g, const char* sf, const char* bias,
                              const char* theta) {
  estimators::ParamVector v;
  Put(g.at(sf), estimators::kSfX, v);
  Put(g.at(bias), estimators::kBiasX, v);
  Put(g.at(theta), estimators::kThetaYz, v);
  return v;
}

estimators::ParamVector Group(const json& g) {
  return Group(g, "scale_factor", "bias", "nonorthogonality_deg");
}

// log_imu.yaml in units (no ADC: simulate-log writes the shortest text that reads
// back as the same double) at half the ADIS16354's own rate, 409.6 Hz, 16 poses of
// 3 s after 8 s static (calibrate with --init-static-s 6), with every noise taken
// away (the study file needs a white noise > 0). Small, for the sanitizer suite.
std::string NoiseFreeImuYaml() {
  return Concat({R"(
study: monte_carlo
name: noise_free_imu
trials: 1
seed: 7
noise_generation: raw
positions: fibonacci:16
samples_per_position: 1229
sample_rate_hz: 409.6
log: { initial_static_s: 8.0, motion_s: 2.0, handheld_deg: 5.0, twist_deg: 30.0,
       timestamp_jitter: 0.1 }
)",
                 kLogAccelerometerYaml, LogGyroscopeYaml("mspm"),
                 "  frame_rotation_deg: [0.5, -0.8, 0.3]\n"});
}

}  // namespace

StudyConfig ExampleStudy(const std::string& file,
                         const std::vector<std::string>& overrides) {
  return LoadStudyConfig(std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/" + file,
                         overrides);
}

SimulatedRecording SimulateRecording(const StudyConfig& config, std::uint64_t seed) {
  const SimulatedLogFiles files =
      SimulateLog(config, "test.yaml", seed, "made by: a test");
  SimulatedRecording r{files.log, json::parse(files.truth_json), {}};
  r.log = ParseRecordedLog(r.text, "imu.csv", {"0,1,2,3", "0,4,5,6"});
  return r;
}

CalibrationRequest AccelerometerCountsRequest() {
  CalibrationRequest r;
  r.sensor = CalibrationSensor::kAccelerometer;
  r.units = LogUnit::kCounts;
  r.nominal_scale = Eigen::Vector3d::Constant(300.0);
  return r;
}

CalibrationRequest TurntableGyroscopeCountsRequest() {
  CalibrationRequest r;
  r.sensor = CalibrationSensor::kGyroscope;
  r.units = LogUnit::kCounts;
  r.nominal_scale = Eigen::Vector3d::Constant(100.0);
  r.nominal_unit = LogUnit::kDps;
  r.turntable_rate_radps = DegToRad(30.0);
  return r;
}

CalibrationRequest InUnits(CalibrationRequest r, LogUnit unit) {
  r.units = unit;
  r.nominal_scale.reset();
  r.nominal_unit.reset();
  return r;
}

StudyConfig NoiseFreeImuStudy() {
  StudyConfig study = ParseStudyConfig(NoiseFreeImuYaml(), "noise_free_imu.yaml");
  for (SensorStudyConfig& s : study.sensors) s.noise = sim::NoiseModel{};
  return study;
}

CalibrationRequest ImuCountsRequest() {
  CalibrationRequest r = AccelerometerCountsRequest();
  r.sensor = CalibrationSensor::kImu;
  r.gyro_nominal_scale = Eigen::Vector3d::Constant(100.0);
  return r;
}

namespace {

estimators::GyroParamVector GyroGroup(const json& g, const char* bias) {
  estimators::GyroParamVector v;
  v << Group(g, "scale_factor", bias, "nonorthogonality_deg"),
      Eigen::Vector3d(g.at("frame_rotation_deg")[0], g.at("frame_rotation_deg")[1],
                      g.at("frame_rotation_deg")[2]);
  return v;
}

}  // namespace

ReportedGyroCalibration ReadReportedGyroscope(const json& gyroscope) {
  return {GyroGroup(gyroscope.at("parameters"), "bias"),
          GyroGroup(gyroscope.at("standard_deviation"), "bias")};
}

estimators::GyroParamVector TrueGyroParameters(const json& truth) {
  return GyroGroup(truth.at("gyroscope"), "bias_log_units");
}

ReportedCalibration ReadReported(const json& calibration) {
  return {Group(calibration.at("parameters")),
          Group(calibration.at("standard_deviation")),
          Group(calibration.at("standard_deviation_a_priori"))};
}

ReportedCalibration Reported(const CalibrationResult& result) {
  return ReadReported(json::parse(CalibrationJson(result, {})));
}

estimators::ParamVector TrueParameters(const json& truth, const std::string& sensor) {
  return Group(truth.at(sensor), "scale_factor", "bias_log_units",
               "nonorthogonality_deg");
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream s(line);
  for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
  return fields;
}

std::vector<std::string> DataLines(const std::string& text) {
  std::vector<std::string> out;
  for (const std::string& line : Lines(text)) {
    if (!line.empty() && line[0] != '#') out.push_back(line);
  }
  return out;
}

}  // namespace mpcal::experiments::testing
