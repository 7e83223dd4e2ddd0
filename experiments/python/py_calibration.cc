// SPDX-License-Identifier: BSD-3-Clause
// mpcal.calibrate: `mpcal calibrate`'s library (experiments/calibration) on arrays
// instead of a log file: the same glitch removal, request, fit and calibration.json;
// mpcal.Calibration applies it as `mpcal apply` does (x = matrix (l - offset)).

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "experiments/calibration/calibration_file.h"
#include "experiments/calibration/calibration_request.h"
#include "experiments/calibration/imu_calibration.h"
#include "experiments/calibration/log_calibration.h"
#include "experiments/commands/calibrate_command.h"
#include "experiments/logs/glitches.h"
#include "experiments/output/build_info.h"
#include "experiments/python/py_common.h"

namespace mpcal::python {
namespace {

namespace ex = experiments;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

constexpr char kSource[] = "calibrate";  // what messages name: the arrays' call

// Readings of shape (n, 3), each finite.
std::vector<Eigen::Vector3d> Readings(const Array& a, const char* argument,
                                      std::size_t rows) {
  if (a.ndim() != 2 || a.shape(1) != 3 || static_cast<std::size_t>(a.shape(0)) != rows) {
    throw ConfigError(std::string(kSource) + ": " + argument +
                      " must have the shape (n, 3) of t's n = " + std::to_string(rows) +
                      " samples");
  }
  std::vector<Eigen::Vector3d> out(rows);
  const auto v = a.unchecked<2>();
  for (std::size_t k = 0; k < rows; ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      const double x = v(static_cast<py::ssize_t>(k), axis);
      if (!std::isfinite(x)) {
        throw ConfigError(std::string(kSource) + ": " + argument + "[" +
                          std::to_string(k) + ", " + std::to_string(axis) +
                          "] is not a finite number");
      }
      out[k][axis] = x;
    }
  }
  return out;
}

// Time of shape (n,), finite and strictly increasing, as a log's must be.
std::vector<double> Times(const Array& t) {
  if (t.ndim() != 1 || t.shape(0) < 2) {
    throw ConfigError(std::string(kSource) + ": t must be a 1-D array of the times [s]");
  }
  std::vector<double> out(t.data(), t.data() + t.shape(0));
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (!std::isfinite(out[k]) || (k > 0 && !(out[k] > out[k - 1]))) {
      throw ConfigError(std::string(kSource) + ": t[" + std::to_string(k) +
                        "] must be finite and greater than t[" +
                        std::to_string(k > 0 ? k - 1 : 0) +
                        "] (time increases strictly)");
    }
  }
  return out;
}

// The arrays as the log reader would give them of a log t,ax,ay,az[,gx,gy,gz]: one
// series per sensor, rows numbered from 1 (what a glitch's note calls its line).
ex::RecordedLog LogOf(std::vector<double> t,
                      std::vector<std::vector<Eigen::Vector3d>> series) {
  ex::RecordedLog log;
  log.path = kSource;
  log.line.resize(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) log.line[k] = static_cast<int>(k) + 1;
  log.t = std::move(t);
  log.series = std::move(series);
  log.columns = {{.time = 0, .axes = {1, 2, 3}}, {.time = 0, .axes = {4, 5, 6}}};
  log.columns.resize(log.series.size());
  return log;
}

std::optional<Eigen::Vector3d> ScaleOf(const py::object& value, const char* argument) {
  if (value.is_none()) return std::nullopt;
  if (PyFloat_Check(value.ptr()) || PyLong_Check(value.ptr())) {
    return Eigen::Vector3d::Constant(value.cast<double>());
  }
  const auto v = value.cast<std::vector<double>>();
  if (v.size() != 3) {
    throw ConfigError(std::string(kSource) + ": " + argument +
                      " takes one value or three (x, y, z)");
  }
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

template <class T>
std::optional<T> Optional(const py::object& value) {
  if (value.is_none()) return std::nullopt;
  return value.cast<T>();
}

std::optional<ex::LogUnit> UnitOf(const char* argument, const py::object& name) {
  if (name.is_none()) return std::nullopt;
  using U = ex::LogUnit;
  return ChoiceOf(argument, name.cast<std::string>(),
                  {U::kCounts, U::kMps2, U::kG, U::kMg, U::kDps, U::kRps},
                  ex::LogUnitName);
}

// The arguments of calibrate(), named as `mpcal calibrate`'s flags are.
struct CalibrateKwargs {
  std::string sensor, units;
  py::object method, nominal_scale, nominal_unit, gravity_mps2, turntable_rate_dps,
      init_static_s, min_interval_s, window_s, threshold;
  bool reject_outliers = false;
  std::string weighting;
  py::object gyro_units, gyro_nominal_scale, gyro_nominal_unit, gyro_bias,
      gyro_time_offset, latitude_deg;
};

ex::CalibrationRequest RequestOf(const CalibrateKwargs& a) {
  using S = ex::CalibrationSensor;
  using M = ex::CalibrationMethod;
  ex::CalibrationRequest q;
  q.sensor = ChoiceOf("sensor", a.sensor, {S::kAccelerometer, S::kGyroscope, S::kImu},
                      ex::CalibrationSensorName);
  q.units = *UnitOf("units", py::str(a.units));
  if (!a.method.is_none()) {
    q.method =
        ChoiceOf("method", a.method.cast<std::string>(),
                 {M::kMpm, M::kMmpm, M::kMspm, M::kSpm}, ex::CalibrationMethodName);
  }
  q.nominal_scale = ScaleOf(a.nominal_scale, "nominal_scale");
  q.nominal_unit = UnitOf("nominal_unit", a.nominal_unit);
  q.gravity_mps2 = Optional<double>(a.gravity_mps2);
  if (const auto rate = Optional<double>(a.turntable_rate_dps)) {
    q.turntable_rate_radps = DegToRad(*rate);
  }
  if (const auto s = Optional<double>(a.init_static_s)) q.detection.init_static_s = *s;
  if (const auto s = Optional<double>(a.min_interval_s)) q.detection.min_interval_s = *s;
  if (const auto s = Optional<double>(a.window_s)) q.detection.window_s = *s;
  q.threshold = Optional<double>(a.threshold);
  q.reject_outliers = a.reject_outliers;
  q.weighting = ChoiceOf("weighting", a.weighting,
                         {ex::FitWeighting::kDiagonal, ex::FitWeighting::kFull},
                         ex::FitWeightingName);
  q.gyro_units = UnitOf("gyro_units", a.gyro_units);
  q.gyro_nominal_scale = ScaleOf(a.gyro_nominal_scale, "gyro_nominal_scale");
  q.gyro_nominal_unit = UnitOf("gyro_nominal_unit", a.gyro_nominal_unit);
  if (!a.gyro_bias.is_none()) {
    using B = estimators::GyroBiasSource;
    q.gyro_bias = ChoiceOf("gyro_bias", a.gyro_bias.cast<std::string>(),
                           {B::kInitialRest, B::kAllRests}, [](B b) {
                             // the --gyro-bias names
                             return b == B::kInitialRest ? "initial-rest" : "all-rests";
                           });
  }
  // "estimate", "none", or seconds, by --gyro-time-offset's rule and message.
  if (!a.gyro_time_offset.is_none()) {
    q.gyro_time_offset =
        ex::ParseGyroTimeOffset(py::isinstance<py::str>(a.gyro_time_offset)
                                    ? a.gyro_time_offset.cast<std::string>()
                                    : NumberText(a.gyro_time_offset.cast<double>()));
  }
  if (const auto latitude = Optional<double>(a.latitude_deg)) {
    q.latitude_rad = DegToRad(*latitude);
  }
  return q;
}

struct PyCalibration {
  std::string sensor;
  std::string json;
  std::vector<ex::AppliedCalibration> corrections;  // accelerometer first
  std::vector<std::string> notes;
};

// The arrays as the columns of a log t,ax,ay,az,gx,gy,gz.
constexpr char kAccelerometerColumns[] = "0,1,2,3";
constexpr char kGyroscopeColumns[] = "0,4,5,6";

ex::CalibrationProvenance Provenance(const char* columns) {
  return {.log_path = kSource,
          .log_bytes = 0,
          .log_sha256 = "",
          .columns = columns,
          .command = "mpcal Python module: calibrate()",
          .version = std::string(ex::Version()),
          .revision = std::string(ex::GitRevision())};
}

PyCalibration Calibrate(const Array& t_array, const py::object& acc,
                        const py::object& gyro, const CalibrateKwargs& kwargs) {
  const ex::CalibrationRequest request = RequestOf(kwargs);
  ex::Validate(request);
  std::vector<double> t = Times(t_array);
  const std::size_t rows = t.size();
  const auto series = [&](const py::object& a, const char* name) {
    if (a.is_none()) {
      throw ConfigError(std::string(kSource) + ": sensor='" + kwargs.sensor +
                        "' needs the " + name + " readings");
    }
    return Readings(a.cast<Array>(), name, rows);
  };
  PyCalibration out{.sensor = kwargs.sensor, .json = "", .corrections = {}, .notes = {}};
  if (request.sensor == ex::CalibrationSensor::kImu) {
    ex::RecordedLog log = LogOf(std::move(t), {series(acc, "acc"), series(gyro, "gyro")});
    const std::vector<ex::Glitch> glitches = ex::DropGlitches(log);
    py::gil_scoped_release release;
    ex::ImuCalibrationResult r =
        ex::CalibrateImuLog(log.t, log.series[0], log.series[1], request, kSource);
    for (const ex::Glitch& g : glitches)
      r.accelerometer.notes.push_back(ex::GlitchNote(g));
    out.json =
        ex::ImuCalibrationJson(r, Provenance(kAccelerometerColumns), kGyroscopeColumns);
    out.notes = r.accelerometer.notes;
  } else {
    const bool accelerometer = request.sensor == ex::CalibrationSensor::kAccelerometer;
    ex::RecordedLog log =
        LogOf(std::move(t), {accelerometer ? series(acc, "acc") : series(gyro, "gyro")});
    const std::vector<ex::Glitch> glitches = ex::DropGlitches(log);
    py::gil_scoped_release release;
    ex::CalibrationResult r = ex::CalibrateLog(log.t, log.series[0], request, kSource);
    for (const ex::Glitch& g : glitches) r.notes.push_back(ex::GlitchNote(g));
    out.json = ex::CalibrationJson(
        r, Provenance(accelerometer ? kAccelerometerColumns : kGyroscopeColumns));
    out.notes = r.notes;
  }
  out.corrections = ex::ParseCalibrationFile(out.json, kSource);
  return out;
}

// x = matrix (l - offset) of every row.
py::array_t<double> Corrected(const ex::AppliedCalibration& c, const Array& readings,
                              const char* argument) {
  if (readings.ndim() != 2 || readings.shape(1) != 3) {
    throw ConfigError(std::string("apply: ") + argument + " must have the shape (n, 3)");
  }
  const py::ssize_t n = readings.shape(0);
  py::array_t<double> out({n, py::ssize_t{3}});
  const auto in = readings.unchecked<2>();
  auto x = out.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < n; ++k) {
    const Eigen::Vector3d l(in(k, 0), in(k, 1), in(k, 2));
    const Eigen::Vector3d v = c.matrix * (l - c.offset);
    for (int axis = 0; axis < 3; ++axis) x(k, axis) = v[axis];
  }
  return out;
}

py::array_t<double> CovarianceOf(const py::object& sensor_json) {
  return py::array_t<double>(sensor_json["covariance"]);
}

}  // namespace

void BindCalibration(py::module_& m) {
  py::class_<PyCalibration>(m, "Calibration",
                            "A calibration from calibrate(): calibration.json's "
                            "numbers, and its correction applied to readings.")
      .def_readonly("sensor", &PyCalibration::sensor, "accelerometer, gyroscope or imu.")
      .def_readonly("notes", &PyCalibration::notes,
                    "What the log contradicted and what the calibration did about it "
                    "(calibration.json's log_notes).")
      .def(
          "to_json", [](const PyCalibration& c) { return c.json; },
          "calibration.json's text, as `mpcal calibrate` writes it (with this call "
          "as its log and command).")
      .def_property_readonly(
          "json", [](const PyCalibration& c) { return JsonValue(c.json); },
          "calibration.json as Python values (json.loads of to_json()).")
      .def_property_readonly(
          "covariance",
          [](const PyCalibration& c) -> py::object {
            const py::object j = JsonValue(c.json);
            if (c.sensor != "imu") return CovarianceOf(j);
            return py::make_tuple(CovarianceOf(j["accelerometer"]),
                                  CovarianceOf(j["gyroscope"]));
          },
          "calibration.json's covariance (9 x 9, in the order and units of its "
          "parameters); for an imu, the accelerometer's and the gyroscope's (12 x 12).")
      .def(
          "apply",
          [](const PyCalibration& c, const Array& readings,
             const py::object& gyro) -> py::object {
            if (c.sensor != "imu")
              return Corrected(c.corrections[0], readings, "readings");
            if (gyro.is_none()) {
              throw ConfigError(
                  "apply: an imu calibration corrects acc and gyro: give both");
            }
            return py::make_tuple(
                Corrected(c.corrections[0], readings, "acc"),
                Corrected(c.corrections[1], gyro.cast<Array>(), "gyro"));
          },
          py::arg("readings"), py::arg("gyro") = py::none(),
          "The readings (n, 3), in the calibrated log's units, corrected as `mpcal "
          "apply` does: x = matrix (l - offset), in m/s^2 or rad/s. For an imu: "
          "apply(acc, gyro) -> (acc, gyro).");

  m.def(
      "calibrate",
      [](const Array& t, const py::object& acc, const py::object& gyro,
         const py::object& sensor, const std::string& units, const py::object& method,
         const py::object& nominal_scale, const py::object& nominal_unit,
         const py::object& gravity_mps2, const py::object& turntable_rate_dps,
         const py::object& init_static_s, const py::object& min_interval_s,
         const py::object& window_s, const py::object& threshold, bool reject_outliers,
         const std::string& weighting, const py::object& gyro_units,
         const py::object& gyro_nominal_scale, const py::object& gyro_nominal_unit,
         const py::object& gyro_bias, const py::object& gyro_time_offset,
         const py::object& latitude_deg) {
        const std::string sensor_name = !sensor.is_none() ? sensor.cast<std::string>()
                                        : !gyro.is_none()
                                            ? (acc.is_none() ? "gyroscope" : "imu")
                                            : "accelerometer";
        return Calibrate(t, acc, gyro,
                         {.sensor = sensor_name,
                          .units = units,
                          .method = method,
                          .nominal_scale = nominal_scale,
                          .nominal_unit = nominal_unit,
                          .gravity_mps2 = gravity_mps2,
                          .turntable_rate_dps = turntable_rate_dps,
                          .init_static_s = init_static_s,
                          .min_interval_s = min_interval_s,
                          .window_s = window_s,
                          .threshold = threshold,
                          .reject_outliers = reject_outliers,
                          .weighting = weighting,
                          .gyro_units = gyro_units,
                          .gyro_nominal_scale = gyro_nominal_scale,
                          .gyro_nominal_unit = gyro_nominal_unit,
                          .gyro_bias = gyro_bias,
                          .gyro_time_offset = gyro_time_offset,
                          .latitude_deg = latitude_deg});
      },
      py::arg("t"), py::arg("acc") = py::none(), py::arg("gyro") = py::none(),
      py::kw_only(), py::arg("sensor") = py::none(), py::arg("units") = "counts",
      py::arg("method") = py::none(), py::arg("nominal_scale") = py::none(),
      py::arg("nominal_unit") = py::none(), py::arg("gravity_mps2") = py::none(),
      py::arg("turntable_rate_dps") = py::none(), py::arg("init_static_s") = py::none(),
      py::arg("min_interval_s") = py::none(), py::arg("window_s") = py::none(),
      py::arg("threshold") = py::none(), py::arg("reject_outliers") = false,
      py::arg("weighting") = "diagonal", py::arg("gyro_units") = py::none(),
      py::arg("gyro_nominal_scale") = py::none(),
      py::arg("gyro_nominal_unit") = py::none(), py::arg("gyro_bias") = py::none(),
      py::arg("gyro_time_offset") = py::none(), py::arg("latitude_deg") = py::none(),
      "Calibrates a sensor from arrays as `mpcal calibrate` does from a log: t (n,) "
      "[s], acc and/or gyro (n, 3) in `units`. sensor: accelerometer (acc alone), "
      "gyroscope (gyro alone) or imu (both). The other arguments are the flags of "
      "`mpcal calibrate` (--gravity-mps2 is gravity_mps2, ...), with their defaults "
      "and rules; its messages name the flags. No prediction Monte Carlo is run (run "
      "the study of the design for it). Raises ConfigError for a bad argument and "
      "CalibrationError when the log cannot be calibrated.");
}

}  // namespace mpcal::python
