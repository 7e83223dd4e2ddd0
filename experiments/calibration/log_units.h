// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The units of a recorded log, declared by the user, never guessed, and the one
// conversion of its readings to SI (m/s^2, rad/s) that the fit works in.
//
//   physical units    l_SI = f_u l                     f_u the SI value of 1 unit
//   raw ADC counts    l_SI,j = (f_n / S_j) l_j         S_j counts per nominal unit n
//
// A count log is fitted relative to its nominal scale: its SF is the departure from
// S (near 0 for a datasheet S), its angles as for a log in units, its bias the
// offset (near 32768 counts for a 16-bit ADC), reported back in counts.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mpcal::experiments {

// The sensor a log's columns hold (a real log's own vocabulary: this layer never
// uses the simulator).
enum class LogSensor { kAccelerometer, kGyroscope };
// "accelerometer" | "gyroscope".
std::string_view LogSensorName(LogSensor sensor);

enum class LogUnit { kCounts, kMps2, kG, kMg, kDps, kRps };

// "counts", "mps2", "g", "mg", "dps", "rps".
std::string_view LogUnitName(LogUnit unit);
// "m/s^2" or "rad/s".
std::string_view SiUnitName(LogSensor sensor);

// The unit a calibration's files give a bias in, whatever the log's unit: the study
// file's (bias_mg, bias_dps), so that calibration.json, report.md, design.yaml, `mpcal
// crlb` on it and the prediction's report give one bias in one unit. "mg" or "dps",
// and its factor from SI. (The correction's offset, what a tool subtracts from the
// log's readings, stays in the log's unit.)
std::string_view BiasUnitName(LogSensor sensor);
double BiasUnitPerSi(LogSensor sensor);

// How the readings of one log become SI: l_SI = gain .* l (per axis), and back.
struct LogScale {
  LogSensor sensor = LogSensor::kAccelerometer;
  LogUnit unit = LogUnit::kMps2;
  // Counts only: S_j [counts per nominal_unit] and that unit.
  Eigen::Vector3d nominal_scale = Eigen::Vector3d::Ones();
  LogUnit nominal_unit = LogUnit::kMps2;
  // Counts only: S was estimated from the log (calibration/nominal_scale.h), not
  // given.
  bool nominal_scale_estimated = false;
  Eigen::Vector3d gain = Eigen::Vector3d::Ones();  // SI per log unit, per axis

  Eigen::Vector3d ToSi(const Eigen::Vector3d& log_value) const;
  Eigen::Vector3d FromSi(const Eigen::Vector3d& si_reading) const;
};

// Every reading of a log in SI, once (l_SI = gain .* l).
std::vector<Eigen::Vector3d> ReadingsToSi(std::span<const Eigen::Vector3d> readings,
                                          const LogScale& scale);

// The flags a scale's messages name: one sensor's, or an imu's gyroscope's
// (--gyro-units, --gyro-nominal-scale, --gyro-nominal-unit).
struct ScaleFlags {
  std::string_view units = "--units";
  std::string_view nominal_scale = "--nominal-scale";
  std::string_view nominal_unit = "--nominal-unit";
};

// Throws ConfigError naming the flag for a scale MakeLogScale refuses: a unit of the
// other sensor, counts without a nominal scale, a nominal scale not finite and > 0,
// a nominal scale for a log in units, a nominal unit not a physical unit of the
// sensor.
void CheckLogScale(LogSensor sensor, LogUnit unit,
                   const std::optional<Eigen::Vector3d>& nominal_scale,
                   std::optional<LogUnit> nominal_unit, const ScaleFlags& flags = {});

// The scale of a log of `sensor` in `unit`; for counts, nominal_scale (one value for
// every axis or three) in counts per nominal_unit (default mps2 or dps). Throws what
// CheckLogScale throws.
LogScale MakeLogScale(LogSensor sensor, LogUnit unit,
                      const std::optional<Eigen::Vector3d>& nominal_scale,
                      std::optional<LogUnit> nominal_unit, const ScaleFlags& flags = {});

}  // namespace mpcal::experiments
