// SPDX-License-Identifier: BSD-3-Clause
#include "tests/experiments/calibration/simulated_calibration.h"

#include <optional>
#include <sstream>
#include <stdexcept>

#include "estimators/base/units.h"
#include "experiments/calibration/calibration_file.h"
#include "experiments/calibration/log_units.h"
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

// The unit of `name` in calibration.json ("counts", "mps2", ...).
LogUnit UnitNamed(const std::string& name) {
  for (const LogUnit u : {LogUnit::kCounts, LogUnit::kMps2, LogUnit::kG, LogUnit::kMg,
                          LogUnit::kDps, LogUnit::kRps}) {
    if (LogUnitName(u) == name) return u;
  }
  throw std::invalid_argument("calibration.json names no unit '" + name + "'");
}

// The log's units per unit of the file's bias (mg or deg/s), per axis: from the
// scale the file's "units" record (the nominal scale of a count log).
Eigen::Vector3d LogUnitsPerBiasUnit(const json& units, LogSensor sensor) {
  const LogUnit unit = UnitNamed(units.at("log"));
  std::optional<Eigen::Vector3d> nominal;
  std::optional<LogUnit> nominal_unit;
  if (unit == LogUnit::kCounts) {
    const json& s = units.at("nominal_scale");
    nominal = Eigen::Vector3d(s[0], s[1], s[2]);
    nominal_unit = UnitNamed(units.at("nominal_unit"));
  }
  const LogScale scale = MakeLogScale(sensor, unit, nominal, nominal_unit);
  return (scale.gain * BiasUnitPerSi(sensor)).cwiseInverse();
}

// A group of nine in the log's units: the file's bias (named with its unit) times
// `per_bias_unit`.
estimators::ParamVector Group(const json& g, LogSensor sensor,
                              const Eigen::Vector3d& per_bias_unit) {
  const std::string bias = "bias_" + std::string(BiasUnitName(sensor));
  estimators::ParamVector v =
      Group(g, "scale_factor", bias.c_str(), "nonorthogonality_deg");
  v.segment<3>(estimators::kBiasX) =
      v.segment<3>(estimators::kBiasX).cwiseProduct(per_bias_unit);
  return v;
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

estimators::GyroParamVector GyroGroup(const estimators::ParamVector& nine,
                                      const json& g) {
  estimators::GyroParamVector v;
  v << nine, Eigen::Vector3d(g.at("frame_rotation_deg")[0], g.at("frame_rotation_deg")[1],
                             g.at("frame_rotation_deg")[2]);
  return v;
}

estimators::GyroParamVector ReadGyroGroup(const json& g, const Eigen::Vector3d& per) {
  return GyroGroup(Group(g, LogSensor::kGyroscope, per), g);
}

}  // namespace

ReportedGyroCalibration ReadReportedGyroscope(const json& gyroscope) {
  const Eigen::Vector3d per =
      LogUnitsPerBiasUnit(gyroscope.at("units"), LogSensor::kGyroscope);
  return {ReadGyroGroup(gyroscope.at("parameters"), per),
          ReadGyroGroup(gyroscope.at("standard_deviation"), per)};
}

estimators::GyroParamVector TrueGyroParameters(const json& truth) {
  const json& g = truth.at("gyroscope");
  return GyroGroup(Group(g, "scale_factor", "bias_log_units", "nonorthogonality_deg"), g);
}

ReportedCalibration ReadReported(const json& calibration) {
  const LogSensor sensor = calibration.at("sensor") == "accelerometer"
                               ? LogSensor::kAccelerometer
                               : LogSensor::kGyroscope;
  const Eigen::Vector3d per = LogUnitsPerBiasUnit(calibration.at("units"), sensor);
  return {Group(calibration.at("parameters"), sensor, per),
          Group(calibration.at("standard_deviation"), sensor, per),
          Group(calibration.at("standard_deviation_a_priori"), sensor, per)};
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
