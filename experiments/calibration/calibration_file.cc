// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/calibration_file.h"

#include <Eigen/LU>
#include <cmath>
#include <nlohmann/json.hpp>

#include "estimators/base/config_error.h"
#include "estimators/base/number_text.h"
#include "estimators/base/text_file.h"
#include "estimators/base/units.h"
#include "estimators/model/calibration_conventions.h"
#include "estimators/model/mounting_rotation.h"
#include "experiments/calibration/imucal_file.h"

namespace mpcal::experiments {
namespace {

using nlohmann::json;

constexpr char kFormat[] = "mpcal calibration";
// 2: the bias named with its unit (bias_mg, bias_dps) and sigma0 named for its fit
// (sigma0_diagonal_weight); version 1 files, whose correction is the same, still apply.
constexpr int kFormatVersion = 2;
constexpr int kFirstFormatVersion = 1;

// A calibration file is a few KB; anything near this is not one.
constexpr TextLimits kCalibrationFileLimits{.max_bytes = std::uintmax_t{1} << 24,
                                            .max_lines = std::uintmax_t{1} << 24,
                                            .max_line_bytes = std::size_t{1} << 24,
                                            .lines_advice = {}};

json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

json Matrix(const Eigen::Matrix3d& m) {
  json rows = json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(Vector(m.row(r).transpose()));
  return rows;
}

// The factor from SI to the file's unit of each parameter: 1 for SF, mg or deg/s for
// the bias (the study file's unit, BiasUnitName), degrees for the angles.
estimators::ParamVector DisplayFactors(const LogScale& scale) {
  estimators::ParamVector f = estimators::ParamVector::Ones();
  for (int j = 0; j < 3; ++j) {
    f[estimators::kBiasX + j] = BiasUnitPerSi(scale.sensor);
    f[estimators::kThetaYz + j] = kDegPerRad;
  }
  return f;
}

// The three groups of nine values in the file's units, each named with its unit.
json Parameters(const estimators::ParamVector& display, LogSensor sensor) {
  return {{"scale_factor", Vector(display.segment<3>(estimators::kSfX))},
          {"bias_" + std::string(BiasUnitName(sensor)),
           Vector(display.segment<3>(estimators::kBiasX))},
          {"nonorthogonality_deg", Vector(display.segment<3>(estimators::kThetaYz))}};
}

// The correction in log units: x = T^-1 (G l - b_SI) = (T^-1 G) (l - G^-1 b_SI).
// R of (M2) (estimators/model/mounting_rotation.h), the sensor's frame to the
// fixture's: the identity without a mounting rotation.
Eigen::Matrix3d FixtureFromSensor(const CalibrationResult& r) {
  return r.mounting ? estimators::MountingMatrix(r.mounting->phi_rad)
                    : Eigen::Matrix3d::Identity();
}

// "fixture" when the mounting rotation is estimated (the output is then in the
// fixture's frame), else "sensor".
const char* FrameName(const CalibrationResult& r) {
  return r.mounting ? "fixture" : "sensor";
}

// x = R T^-1 (G l - b_SI) = (R T^-1 G) (l - G^-1 b_SI)                 (M2), R = I
// without the mounting rotation.
json Correction(const CalibrationResult& r) {
  const estimators::CalibrationModel model(r.estimate.xi);
  const LogScale& scale = r.setup.scale;
  const Eigen::Matrix3d g = scale.gain.asDiagonal();
  return {
      {"offset", Vector(scale.FromSi(model.bias()))},
      {"matrix", Matrix(FixtureFromSensor(r) * model.InverseJacobianObservation() * g)},
      {"frame", FrameName(r)},
      {"equation", "x = matrix (l - offset): l the log's reading, x in " +
                       std::string(SiUnitName(scale.sensor)) + " in the " + FrameName(r) +
                       "'s frame"}};
}

// The mounting rotation phi in degrees, its standard deviations (reported and a
// priori) and its equation.
json MountingJson(const MountingResult& m) {
  return {{"rotation_vector_deg", Vector(m.phi_rad * kDegPerRad)},
          {"standard_deviation_deg",
           Vector(m.covariance.diagonal().cwiseSqrt() * kDegPerRad)},
          {"standard_deviation_a_priori_deg", Vector(m.bound.std.tail<3>() * kDegPerRad)},
          {"equation",
           "l = T R^T x_fixture + b, R = exp([phi]x) the sensor's frame to the "
           "fixture's (x_fixture = R x_sensor)"}};
}

// The other tools' forms in log units: their scale absorbs the gain G (K_a G, still
// diagonal), their lower-triangular M becomes G^-1 M (still lower triangular), their
// bias the offset in log units.
// With the mounting rotation, "ours" is the fixture's frame: the upper form's
// rotation gains R (x_fixture = R x_sensor) and the intrinsics' C gains R^T (the
// sensor from the fixture: l = T R^T x_fixture + b, (M1)).
json Conventions(const CalibrationResult& r) {
  const estimators::CalibrationModel model(r.estimate.xi);
  const LogScale& scale = r.setup.scale;
  const Eigen::Matrix3d R = FixtureFromSensor(r);
  const estimators::UpperTriangularForm upper =
      estimators::ToUpperTriangularCorrection(model);
  const estimators::LowerTriangularIntrinsics lower =
      estimators::ToLowerTriangularIntrinsics(model);
  const Eigen::Vector3d offset = scale.FromSi(model.bias());
  return {
      {"upper_triangular",
       {{"reference", "Tedaldi2014"},
        {"equation", "x_U = misalignment diag(scale) (l - bias); x_ours = rotation x_U"},
        {"misalignment", Matrix(upper.correction.misalignment)},
        {"scale", Vector(upper.correction.scale.cwiseProduct(scale.gain))},
        {"bias", Vector(offset)},
        {"rotation_ours_from_theirs", Matrix(R * upper.rotation_model_from_form)}}},
      {"lower_triangular_intrinsics",
       {{"reference", "Rehder2016"},
        {"equation", r.mounting ? "l = M C x_imu + b; C the sensor's frame from the "
                                  "fixture's here: x_imu is the fixture's frame"
                                : "l = M C x_imu + b; C the identity here: x_imu is "
                                  "our frame"},
        {"M", Matrix(scale.gain.cwiseInverse().asDiagonal() * lower.M)},
        {"b", Vector(offset)},
        {"C", Matrix(lower.rotation_sensor_from_imu * R.transpose())}}}};
}

json Uncertainty(const CalibrationResult& r, const estimators::ParamVector& f) {
  const estimators::ParamMatrix& reported = r.covariance;
  json covariance = json::array();
  for (int i = 0; i < estimators::kNumParams; ++i) {
    json row = json::array();
    for (int j = 0; j < estimators::kNumParams; ++j) {
      row.push_back(reported(i, j) * f[i] * f[j]);
    }
    covariance.push_back(row);
  }
  return {
      {"standard_deviation",
       Parameters(reported.diagonal().cwiseSqrt().cwiseProduct(f), r.setup.sensor)},
      {"standard_deviation_a_priori",
       Parameters(r.bound.std.cwiseProduct(f), r.setup.sensor)},
      {"covariance", covariance},
      {"covariance_order",
       "sf_x sf_y sf_z b_x b_y b_z theta_yz theta_zy theta_zx (units as parameters)"}};
}

json Units(const CalibrationSetup& q) {
  json units = {{"log", LogUnitName(q.scale.unit)},
                {"calibrated", SiUnitName(q.scale.sensor)}};
  if (q.scale.unit == LogUnit::kCounts) {
    units["nominal_scale"] = Vector(q.scale.nominal_scale);
    units["nominal_unit"] = LogUnitName(q.scale.nominal_unit);
    units["nominal_scale_from"] =
        q.scale.nominal_scale_estimated
            ? "estimated: the radius of the sphere through the static interval means, "
              "over the reference"
            : "given (--nominal-scale)";
  }
  return units;
}

// ---- the gyroscope of an IMU --------------------------------------------------------

// SI to the file's unit of each of the twelve: as DisplayFactors, rho in degrees.
estimators::GyroParamVector GyroDisplayFactors(const LogScale& scale) {
  estimators::GyroParamVector f;
  f << DisplayFactors(scale), Eigen::Vector3d::Constant(kDegPerRad);
  return f;
}

json GyroParameters(const estimators::GyroParamVector& display) {
  json j = Parameters(display.head<estimators::kNumParams>(), LogSensor::kGyroscope);
  j["frame_rotation_deg"] = Vector(display.tail<3>());
  return j;
}

// x_a = R T^-1 (G l - b_SI) = (R T^-1 G) (l - G^-1 b_SI)                    (G)
// The frame: the accelerometer's (integration), the fixture's (known angles).
json GyroCorrection(const estimators::GyroFrameModel& model, const LogScale& scale,
                    const std::string& frame) {
  return {
      {"offset", Vector(scale.FromSi(model.paper().bias()))},
      {"matrix", Matrix(model.InverseJacobianObservation() * scale.gain.asDiagonal())},
      {"frame", frame},
      {"equation",
       "x = matrix (l - offset): l the log's gyro reading, x in rad/s in the " + frame +
           "'s frame"}};
}

// How many rests read zero after the correction (gyro_rests.h), and where each is.
json RestsJson(const std::vector<GyroRest>& rests, bool earth_modelled) {
  int zero = 0;
  for (const GyroRest& r : rests) zero += r.reads_zero ? 1 : 0;
  return {{"file", "rests.csv"},
          {"intervals", rests.size()},
          {"reading_zero", zero},
          {"rule", earth_modelled ? "|mean - Earth's rate| <= 3 sd on every axis"
                                  : "|mean| <= 3 sd + 7.292115e-5 rad/s on every axis"}};
}

// The Earth's rate of the fit (gyro_integration.h (EARTH)): the latitude, north's
// heading of each chain with its sd, in the accelerometer's frame at the chain's
// first pose (PerpendicularBasis of its up).
json EarthRateJson(const GyroCalibrationResult& g) {
  json headings = json::array();
  for (std::size_t c = 0; c < g.estimate.heading_rad.size(); ++c) {
    headings.push_back(
        {{"heading_deg", RadToDeg(g.estimate.heading_rad[c])},
         {"standard_deviation_deg", RadToDeg(g.estimate.heading_sd_rad[c])}});
  }
  return {{"latitude_deg", RadToDeg(*g.latitude_rad)},
          {"rate_radps", kEarthRateRadPerS},
          {"chains", headings}};
}

// The gyroscope stream's offset (gyro_time_offset.h): what was done, the offset the
// fit read it at [s], and the estimate with its interval when there is one.
json TimeOffsetJson(const GyroTimeOffset& offset) {
  json j = {{"from", offset.from}, {"applied_s", offset.applied_s}};
  if (const std::optional<estimators::StreamOffset>& e = offset.estimate) {
    j["estimate_s"] = e->offset_s;
    j["standard_deviation_s"] = e->sd_s;
    j["interval_95_s"] = {e->offset_s - e->half_interval_s,
                          e->offset_s + e->half_interval_s};
    j["motions"] = e->motions;
  }
  return j;
}

// The motions left out of the fit as clipped (gyro_saturation.h).
json ClippedJson(const std::vector<ClippedMotion>& clipped) {
  json motions = json::array();
  for (const ClippedMotion& c : clipped) {
    motions.push_back({{"motion", c.motion},
                       {"start_s", c.start_s},
                       {"end_s", c.end_s},
                       {"clipped_samples", c.clipped_samples},
                       {"reason", "clipped"}});
  }
  return motions;
}

// The turns of the known-angle method, each with its misfit against its noise.
json SegmentsJson(const std::vector<KnownAngleSegment>& segments) {
  json list = json::array();
  for (const KnownAngleSegment& s : segments) {
    list.push_back({{"name", s.name},
                    {"start_s", s.start_s},
                    {"end_s", s.end_s},
                    {"axis", std::string(1, "xyz"[s.axis])},
                    {"angle_deg", RadToDeg(s.angle_rad)},
                    {"chi2", s.chi2}});
  }
  return list;
}

// What only one method has: the integration's rests and clipped motions, the known
// angles' turns.
void AddMethodKeys(const GyroCalibrationResult& g, json& j) {
  if (g.method == GyroMethod::kKnownAngle) {
    j["segments_from"] =
        g.segments_given ? "given (--intervals)" : "found between the static intervals";
    j["segments"] = SegmentsJson(g.segments);
    j["segments_chi2_rule"] =
        "chi2 = |S - theta A e - D b|^2 / (sigma^2 sum a_j^2) at the estimate; 0 for "
        "the only turn about its axis (fitted exactly)";
    return;
  }
  j["rests"] = RestsJson(g.rests, g.latitude_rad.has_value());
  if (g.latitude_rad) j["earth_rate"] = EarthRateJson(g);
  if (const std::optional<GSensitivityCheck>& c = g.g_sensitivity) {
    j["g_sensitivity"] = {
        {"chi2", c->chi2},
        {"degrees_of_freedom", c->degrees_of_freedom},
        {"p_value", c->p_value},
        {"matrix_radps_per_mps2", Matrix(c->matrix)},
        {"modelled", false},
        {"rule",
         "the drop of chi2 of the rests' residuals when G f is added to the bias, "
         "chi-square with 9 degrees of freedom without g-sensitivity"}};
  }
  j["motions_left_out"] = ClippedJson(g.clipped);
  j["time_offset"] = TimeOffsetJson(g.time_offset);
}

json GyroscopeJson(const GyroCalibrationResult& g, const CalibrationLogFile& file,
                   const std::string& columns) {
  const LogScale& scale = g.scale;
  const estimators::GyroParamVector f = GyroDisplayFactors(scale);
  json covariance = json::array();
  for (int i = 0; i < estimators::kNumGyroParams; ++i) {
    json row = json::array();
    for (int j = 0; j < estimators::kNumGyroParams; ++j) {
      row.push_back(g.covariance(i, j) * f[i] * f[j]);
    }
    covariance.push_back(row);
  }
  json units = {{"log", LogUnitName(scale.unit)}, {"calibrated", "rad/s"}};
  if (scale.unit == LogUnit::kCounts) {
    units["nominal_scale"] = Vector(scale.nominal_scale);
    units["nominal_unit"] = LogUnitName(scale.nominal_unit);
  }
  const bool known_angle = g.method == GyroMethod::kKnownAngle;
  const std::string frame = known_angle ? "fixture" : "accelerometer";
  json j = {
      {"format", kFormat},
      {"format_version", kFormatVersion},
      {"sensor", "gyroscope"},
      {"method", known_angle ? "known_angle" : "integration"},
      {"frame", frame},
      {"units", units},
      {"poses_used", g.poses},
      {"bias_from", GyroBiasFrom(g)},
      {"residuals", g.estimate.residuals},
      {"sigma0", std::sqrt(g.estimate.variance_factor)},
      {"white_noise_per_sample", g.sigma},
      {"parameters", GyroParameters(g.estimate.xi.cwiseProduct(f))},
      {"standard_deviation",
       GyroParameters(g.covariance.diagonal().cwiseSqrt().cwiseProduct(f))},
      {"standard_deviation_a_priori",
       GyroParameters(g.estimate.covariance.diagonal().cwiseSqrt().cwiseProduct(f))},
      {"covariance", covariance},
      {"covariance_order",
       "sf_x sf_y sf_z b_x b_y b_z theta_yz theta_zy theta_zx rho_x rho_y rho_z (units "
       "as parameters; rho = frame_rotation_deg)"},
      {"correction",
       GyroCorrection(estimators::GyroFrameModel(g.estimate.xi), scale, frame)},
      {"log",
       {{"path", file.path},
        {"bytes", file.bytes},
        {"sha256", file.sha256},
        {"columns", columns}}}};
  AddMethodKeys(g, j);
  return j;
}

// ---- reading ---------------------------------------------------------------------

struct Reader {
  const std::string& source;
  [[noreturn]] void Fail(const std::string& what) const {
    throw ConfigError("calibration file '" + source + "': " + what);
  }
  const json& At(const json& j, const char* key) const {
    if (!j.is_object() || !j.contains(key)) Fail(std::string("no field '") + key + "'");
    return j.at(key);
  }
  double Finite(const json& j, const std::string& what) const {
    if (!j.is_number() || !std::isfinite(j.get<double>())) {
      Fail(what + " must be a finite number");
    }
    return j.get<double>();
  }
  std::string Text(const json& j, const std::string& what) const {
    if (!j.is_string()) Fail(what + " must be a string");
    return j.get<std::string>();
  }
  Eigen::Vector3d Vector3(const json& j, const std::string& what) const {
    if (!j.is_array() || j.size() != 3) Fail(what + " must be a list of 3 numbers");
    return {Finite(j[0], what), Finite(j[1], what), Finite(j[2], what)};
  }
};

}  // namespace

std::string CalibrationJson(const CalibrationResult& result,
                            const CalibrationProvenance& provenance) {
  const CalibrationSetup& request = result.setup;
  const estimators::ParamVector f = DisplayFactors(request.scale);
  const estimators::ParamVector display = result.estimate.xi.cwiseProduct(f);
  const double sigma0 = std::sqrt(result.diagnostics.variance_factor.value_or(1.0));
  json j = {{"format", kFormat},
            {"format_version", kFormatVersion},
            {"sensor", LogSensorName(request.sensor)},
            {"method", estimators::MethodName(
                           request.method, request.sensor == LogSensor::kAccelerometer
                                               ? estimators::Reference::kGravity
                                               : estimators::Reference::kTurntableRate)},
            {"units", Units(request)},
            {"reference",
             {{"kind", request.sensor == LogSensor::kAccelerometer ? "gravity"
                                                                   : "turntable_rate"},
              {"value", request.reference},
              {"unit", SiUnitName(request.scale.sensor)},
              {"default_used", request.reference_default}}},
            {"intervals_used", result.used.size()},
            {"intervals_found", result.intervals.size()},
            {"sigma0_diagonal_weight", sigma0},
            {"white_noise_per_sample", result.sigma},
            {"weighting", FitWeightingName(request.weighting)},
            {"parameters", Parameters(display, request.sensor)},
            {"frame", FrameName(result)},
            {"correction", Correction(result)},
            {"conventions", Conventions(result)},
            {"log",
             {{"path", provenance.log_path},
              {"bytes", provenance.log_bytes},
              {"sha256", provenance.log_sha256},
              {"columns", provenance.columns}}},
            {"made_by",
             {{"command", provenance.command},
              {"version", provenance.version},
              {"revision", provenance.revision}}}};
  j.update(Uncertainty(result, f));
  if (result.mounting) j["mounting_rotation"] = MountingJson(*result.mounting);
  if (!result.notes.empty()) j["log_notes"] = result.notes;
  if (result.random_walk) {
    j["random_walk_per_sqrt_s"] = result.random_walk->random_walk;  // [SI / sqrt(s)]
    j["sigma0_full_weight"] = std::sqrt(result.full_weight_variance_factor.value_or(1.0));
  }
  return j.dump(2) + "\n";
}

namespace {

// One sensor's object (the whole file, or one of an IMU file's two).
AppliedCalibration ParseSensor(const Reader& r, const json& j, const std::string& at) {
  AppliedCalibration a;
  const std::string sensor = r.Text(r.At(j, "sensor"), at + "sensor");
  if (sensor != "accelerometer" && sensor != "gyroscope") {
    r.Fail(at + "sensor '" + sensor + "' must be accelerometer or gyroscope");
  }
  a.sensor =
      sensor == "accelerometer" ? LogSensor::kAccelerometer : LogSensor::kGyroscope;
  a.columns = r.Text(r.At(r.At(j, "log"), "columns"), at + "log.columns");
  a.log_unit = r.Text(r.At(r.At(j, "units"), "log"), at + "units.log");
  const json& correction = r.At(j, "correction");
  a.offset = r.Vector3(r.At(correction, "offset"), at + "correction.offset");
  const json& matrix = r.At(correction, "matrix");
  if (!matrix.is_array() || matrix.size() != 3) {
    r.Fail(at + "correction.matrix must be 3 rows of 3 numbers");
  }
  for (int row = 0; row < 3; ++row) {
    a.matrix.row(row) = r.Vector3(matrix[static_cast<std::size_t>(row)],
                                  at + "correction.matrix row " + std::to_string(row))
                            .transpose();
  }
  const json* reference = j.contains("reference") ? &j.at("reference") : nullptr;
  if (reference && reference->is_object() && reference->contains("kind") &&
      reference->at("kind") == "gravity") {
    a.gravity_mps2 = r.Finite(r.At(*reference, "value"), at + "reference.value");
    if (!(*a.gravity_mps2 > 0.0)) r.Fail(at + "reference.value must be > 0");
  }
  const double determinant = a.matrix.determinant();
  if (!std::isfinite(determinant) || determinant == 0.0) {
    r.Fail(at + "correction.matrix is singular or its determinant overflows (" +
           NumberText(determinant) + ")");
  }
  return a;
}

}  // namespace

std::string ImuCalibrationJson(const ImuCalibrationResult& result,
                               const CalibrationProvenance& provenance,
                               const std::string& gyroscope_columns,
                               const std::optional<CalibrationLogFile>& gyroscope_file) {
  const json accelerometer =
      json::parse(CalibrationJson(result.accelerometer, provenance));
  const CalibrationLogFile file =
      gyroscope_file.value_or(CalibrationLogFile{.path = provenance.log_path,
                                                 .bytes = provenance.log_bytes,
                                                 .sha256 = provenance.log_sha256});
  json j = {{"format", kFormat},
            {"format_version", kFormatVersion},
            {"sensor", "imu"},
            {"accelerometer", accelerometer},
            {"gyroscope", GyroscopeJson(result.gyroscope, file, gyroscope_columns)},
            {"log", accelerometer.at("log")},
            {"made_by", accelerometer.at("made_by")}};
  // One file: the top level's log holds both sensors' columns; two: the
  // accelerometer's file, and the gyroscope's names its own.
  if (!gyroscope_file)
    j["log"]["columns"] = provenance.columns + " and " + gyroscope_columns;
  return j.dump(2) + "\n";
}

std::vector<AppliedCalibration> ParseCalibrationFile(const std::string& text,
                                                     const std::string& source) {
  CheckText(text, kCalibrationFileLimits, source, "calibration file");
  if (IsImucalJson(text)) return AppliedFromImucal(ParseImucalJson(text, source), source);
  const Reader r{source};
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    r.Fail(std::string("not JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat) {
    r.Fail("not an mpcal calibration (no \"format\": \"mpcal calibration\")");
  }
  if (const json& v = r.At(j, "format_version");
      !v.is_number_integer() || v < kFirstFormatVersion || v > kFormatVersion) {
    r.Fail("format_version must be " + std::to_string(kFirstFormatVersion) + " to " +
           std::to_string(kFormatVersion));
  }
  if (!(j.contains("sensor") && j["sensor"] == "imu")) return {ParseSensor(r, j, "")};
  std::vector<AppliedCalibration> both = {
      ParseSensor(r, r.At(j, "accelerometer"), "accelerometer."),
      ParseSensor(r, r.At(j, "gyroscope"), "gyroscope.")};
  if (both[0].sensor != LogSensor::kAccelerometer ||
      both[1].sensor != LogSensor::kGyroscope) {
    r.Fail("an imu file's accelerometer and gyroscope objects must be of those sensors");
  }
  return both;
}

std::vector<AppliedCalibration> ReadCalibrationFile(const std::filesystem::path& path) {
  return ParseCalibrationFile(
      ReadTextFile(path, "calibration file", kCalibrationFileLimits), path.string());
}

}  // namespace mpcal::experiments
