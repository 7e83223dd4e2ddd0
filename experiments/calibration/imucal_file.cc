// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/imucal_file.h"

#include <Eigen/LU>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <utility>

#include "estimators/base/config_error.h"
#include "estimators/base/units.h"

namespace mpcal::experiments {
namespace {

using nlohmann::ordered_json;

constexpr char kCalType[] = "Ferraris";
constexpr char kAccUnit[] = "m/s^2";
constexpr char kGyrUnit[] = "deg/s";  // what imucal writes
constexpr char kGyrUnitSi[] = "rad/s";
// imucal indents by 4 (json.dumps(..., indent=4)).
constexpr int kIndent = 4;

// mpcal's log unit names (log_units.h) as imucal's users write them ("a.u.": raw).
constexpr std::array<std::pair<std::string_view, std::string_view>, 6> kFromUnits = {{
    {"counts", "a.u."},
    {"mps2", "m/s^2"},
    {"g", "g"},
    {"mg", "mg"},
    {"dps", "deg/s"},
    {"rps", "rad/s"},
}};

std::string FromUnitOf(const std::string& log_unit) {
  for (const auto& [ours, theirs] : kFromUnits) {
    if (ours == log_unit) return std::string(theirs);
  }
  return log_unit;
}

// F = M^-1 = K R: K the row norms of F, R = K^-1 F.                     (header)
ImucalSensor SensorOf(const AppliedCalibration& c, double output_per_si,
                      const char* unit) {
  const Eigen::Matrix3d forward = (output_per_si * c.matrix).inverse();
  ImucalSensor s;
  s.K = forward.rowwise().norm().asDiagonal();
  s.R = s.K.diagonal().cwiseInverse().asDiagonal() * forward;
  s.b = c.offset;
  s.unit = unit;
  s.from_unit = FromUnitOf(c.log_unit);
  return s;
}

ordered_json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

ordered_json Matrix(const Eigen::Matrix3d& m) {
  ordered_json rows = ordered_json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(Vector(m.row(r).transpose()));
  return rows;
}

ordered_json TextOrNull(const std::optional<std::string>& text) {
  return text ? ordered_json(*text) : ordered_json(nullptr);
}

struct Reader {
  const std::string& source;
  [[noreturn]] void Fail(const std::string& what) const {
    throw ConfigError("imucal calibration file '" + source + "': " + what);
  }
  const ordered_json& At(const ordered_json& j, const char* key) const {
    if (!j.contains(key)) Fail(std::string("no key '") + key + "'");
    return j.at(key);
  }
  double Finite(const ordered_json& j, const std::string& what) const {
    if (!j.is_number() || !std::isfinite(j.get<double>())) {
      Fail(what + " must be a finite number");
    }
    return j.get<double>();
  }
  Eigen::Vector3d Vector3(const ordered_json& j, const std::string& what) const {
    if (!j.is_array() || j.size() != 3) Fail(what + " must be a list of 3 numbers");
    return {Finite(j[0], what), Finite(j[1], what), Finite(j[2], what)};
  }
  Eigen::Matrix3d Matrix3(const ordered_json& j, const char* key) const {
    if (!j.is_array() || j.size() != 3)
      Fail(std::string(key) + " must be 3 rows of 3 numbers");
    Eigen::Matrix3d m;
    for (std::size_t r = 0; r < 3; ++r) {
      m.row(static_cast<int>(r)) =
          Vector3(j[r], std::string(key) + " row " + std::to_string(r)).transpose();
    }
    return m;
  }
  std::optional<std::string> TextOrNull(const ordered_json& j, const char* key) const {
    if (!j.contains(key) || j.at(key).is_null()) return std::nullopt;
    if (!j.at(key).is_string()) Fail(std::string(key) + " must be a string or null");
    return j.at(key).get<std::string>();
  }
};

void CheckScale(const Reader& r, const Eigen::Matrix3d& K, const char* key) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if ((i == j && !(K(i, j) > 0.0)) || (i != j && K(i, j) != 0.0)) {
        r.Fail(std::string(key) + " must be diagonal with positive entries (row " +
               std::to_string(i) + ", column " + std::to_string(j) + ")");
      }
    }
  }
}

ImucalSensor ParseSensor(const Reader& r, const ordered_json& j, const char* K,
                         const char* R, const char* b, const char* unit,
                         const char* from_unit) {
  ImucalSensor s;
  s.K = r.Matrix3(r.At(j, K), K);
  CheckScale(r, s.K, K);
  s.R = r.Matrix3(r.At(j, R), R);
  const double determinant = (s.K * s.R).determinant();
  if (!std::isfinite(determinant) || determinant == 0.0) {
    r.Fail(std::string(K) + " " + R + " is singular or its determinant overflows");
  }
  s.b = r.Vector3(r.At(j, b), b);
  s.unit = r.TextOrNull(j, unit);
  s.from_unit = r.TextOrNull(j, from_unit);
  return s;
}

// x = (K R)^-1 (l - b) in SI: `si_per_unit` of the file's output unit.
AppliedCalibration Applied(const ImucalSensor& s, LogSensor sensor, double si_per_unit,
                           const char* columns) {
  return AppliedCalibration{.sensor = sensor,
                            .columns = columns,
                            .log_unit = s.from_unit.value_or("the raw unit"),
                            .offset = s.b,
                            .matrix = si_per_unit * (s.K * s.R).inverse(),
                            .gravity_mps2 = std::nullopt};
}

}  // namespace

ImucalCalibration ImucalFromCalibrations(
    std::span<const AppliedCalibration> calibrations) {
  ImucalCalibration out;
  std::string calibrated;
  for (const AppliedCalibration& c : calibrations) {
    if (c.sensor == LogSensor::kAccelerometer) {
      out.acc = SensorOf(c, 1.0, kAccUnit);
    } else {
      out.gyr = SensorOf(c, kDegPerRad, kGyrUnit);
    }
    calibrated += (calibrated.empty() ? "" : " and ") +
                  std::string(LogSensorName(c.sensor)) + " on columns " + c.columns;
  }
  out.comment = "written by mpcal calibrate: the " + calibrated +
                "; a sensor with null units is not calibrated (K = R = I, b = 0); K_ga "
                "= 0: no g-sensitivity is modelled";
  return out;
}

std::string ImucalJson(const ImucalCalibration& c) {
  const ordered_json j = {{"acc_unit", TextOrNull(c.acc.unit)},
                          {"gyr_unit", TextOrNull(c.gyr.unit)},
                          {"from_acc_unit", TextOrNull(c.acc.from_unit)},
                          {"from_gyr_unit", TextOrNull(c.gyr.from_unit)},
                          {"comment", TextOrNull(c.comment)},
                          {"K_a", Matrix(c.acc.K)},
                          {"R_a", Matrix(c.acc.R)},
                          {"b_a", Vector(c.acc.b)},
                          {"K_g", Matrix(c.gyr.K)},
                          {"R_g", Matrix(c.gyr.R)},
                          {"K_ga", Matrix(c.K_ga)},
                          {"b_g", Vector(c.gyr.b)},
                          {"cal_type", kCalType},
                          {"_format_version", c.format_version}};
  return j.dump(kIndent) + "\n";
}

bool IsImucalJson(const std::string& text) {
  const ordered_json j = ordered_json::parse(text, nullptr, false);
  return j.is_object() && j.contains("cal_type");
}

ImucalCalibration ParseImucalJson(const std::string& text, const std::string& source) {
  const Reader r{source};
  ordered_json j;
  try {
    j = ordered_json::parse(text);
  } catch (const ordered_json::exception& e) {
    r.Fail(std::string("not JSON: ") + e.what());
  }
  if (!j.is_object()) r.Fail("not a JSON object");
  if (const ordered_json& type = r.At(j, "cal_type"); type != kCalType) {
    r.Fail("cal_type must be \"Ferraris\" (the calibration this file form holds)");
  }
  ImucalCalibration c;
  const ordered_json& version = r.At(j, "_format_version");
  if (!version.is_string() || !version.get<std::string>().starts_with("2.")) {
    r.Fail("_format_version must be a version 2.x.y, as a string (\"2.0.0\")");
  }
  c.format_version = version.get<std::string>();
  c.acc = ParseSensor(r, j, "K_a", "R_a", "b_a", "acc_unit", "from_acc_unit");
  c.gyr = ParseSensor(r, j, "K_g", "R_g", "b_g", "gyr_unit", "from_gyr_unit");
  c.K_ga = r.Matrix3(r.At(j, "K_ga"), "K_ga");
  c.comment = r.TextOrNull(j, "comment");
  if (c.acc.unit && *c.acc.unit != kAccUnit) {
    r.Fail("acc_unit '" + *c.acc.unit + "' must be m/s^2");
  }
  if (c.gyr.unit && *c.gyr.unit != kGyrUnit && *c.gyr.unit != kGyrUnitSi) {
    r.Fail("gyr_unit '" + *c.gyr.unit + "' must be deg/s or rad/s");
  }
  return c;
}

std::vector<AppliedCalibration> AppliedFromImucal(const ImucalCalibration& c,
                                                  const std::string& source) {
  const Reader r{source};
  if (!c.K_ga.isZero(0.0)) {
    r.Fail(
        "K_ga is not zero: the gyroscope's g-sensitivity ties its correction to the "
        "accelerometer's, which mpcal apply does not do (each sensor's columns are "
        "corrected alone)");
  }
  std::vector<AppliedCalibration> out;
  if (c.acc.unit)
    out.push_back(Applied(c.acc, LogSensor::kAccelerometer, 1.0, "0,1,2,3"));
  if (c.gyr.unit) {
    const double si = *c.gyr.unit == kGyrUnit ? DegToRad(1.0) : 1.0;
    out.push_back(
        Applied(c.gyr, LogSensor::kGyroscope, si, c.acc.unit ? "0,4,5,6" : "0,1,2,3"));
  }
  if (out.empty()) r.Fail("acc_unit and gyr_unit are both null: nothing is calibrated");
  return out;
}

}  // namespace mpcal::experiments
