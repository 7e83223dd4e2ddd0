#include "experiments/commands/calibrate_command.h"

#include <omp.h>

#include <algorithm>
#include <iostream>
#include <optional>

#include "estimators/number_text.h"
#include "experiments/calibration/calibration_file.h"
#include "experiments/calibration/calibration_report.h"
#include "experiments/calibration/log_calibration.h"
#include "experiments/calibration/nominal_scale.h"
#include "experiments/commands/calibration_study.h"
#include "experiments/config/activity.h"
#include "experiments/config/config_error.h"
#include "experiments/config/units.h"
#include "experiments/logs/recorded_log.h"
#include "experiments/logs/user_intervals.h"
#include "experiments/output/build_info.h"
#include "experiments/output/number_format.h"
#include "experiments/output/output_files.h"
#include "sim/position_set.h"

namespace mpcal::experiments {

CLI::App* AddCalibrateCommand(CLI::App& app, CalibrateArgs& args) {
  CLI::App* c = app.add_subcommand(
      "calibrate",
      "calibrate a sensor from a recorded log: find its static (or turntable) "
      "intervals, fit them with the same estimators as the Monte Carlo, write "
      "calibration.json and the study (design.yaml) that predicts how good this very "
      "calibration is; see README 'Calibrating your own sensor'");
  c->add_option("LOG", args.log,
                "text log: one row per sample, a time [s] and three axes; comma or "
                "blanks, '#' comments, an optional header of names")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--sensor", args.sensor,
                "accelerometer, gyroscope, or imu: both from one log of 7 columns "
                "(t,ax,ay,az,gx,gy,gz), the accelerometer by mpm, then the gyroscope "
                "by the rotations between its static intervals (no turntable)")
      ->required()
      ->check(CLI::IsMember({"accelerometer", "gyroscope", "imu"}));
  c->add_option("--units", args.units,
                "the log's units, declared, never guessed: counts, mps2, g, mg "
                "(accelerometer), dps, rps (gyroscope)")
      ->required()
      ->check(CLI::IsMember({"counts", "mps2", "g", "mg", "dps", "rps"}));
  c->add_option("--method", args.method,
                "mpm (default, accelerometer), mmpm (default, gyroscope on a "
                "turntable), mspm or spm (with --positions)")
      ->check(CLI::IsMember({"mpm", "mmpm", "mspm", "spm"}));
  c->add_option("--out", args.out, "output folder (required)")
      ->required()
      ->check(NonEmpty());
  c->add_option("--columns", args.columns,
                "the time and three axes: indices (0,4,5,6) or header names "
                "(time,gx,gy,gz); default: the first four columns. imu: the time "
                "and six axes, accelerometer first (default 0,1,2,3,4,5,6)");
  c->add_option("--nominal-scale", args.nominal_scale,
                "counts per --nominal-unit (one value, or three: x,y,z); the fit then "
                "gives SF relative to it. An accelerometer in counts without it: S "
                "from the radius of the static readings' sphere (said in the output); "
                "a gyroscope in counts needs it")
      ->delimiter(',')
      ->expected(1, 3);
  c->add_option("--nominal-unit", args.nominal_unit,
                "the unit of --nominal-scale (default mps2 or dps)")
      ->check(CLI::IsMember({"mps2", "g", "mg", "dps", "rps"}));
  c->add_option("--gravity-mps2", args.gravity_mps2,
                "local gravity (default 9.80665, said in the output)")
      ->check(DecimalInRange(1.0, 100.0));
  c->add_option("--turntable-rate-dps", args.turntable_rate_dps,
                "the turntable's rate (MMPM's reference)")
      ->check(DecimalInRange(1e-3, 1e5));
  c->add_option("--init-static-s", args.init_static_s,
                "the stretch at the start known to be static: the detector's noise "
                "reference (default 30)")
      ->check(DecimalInRange(1.0, 3600.0));
  c->add_option("--min-interval-s", args.min_interval_s,
                "the shortest interval used (default 1)")
      ->check(DecimalInRange(0.0, 3600.0));
  c->add_option("--window-s", args.window_s, "the moving-variance window (default 1)")
      ->check(DecimalInRange(0.01, 60.0));
  c->add_option("--threshold", args.threshold,
                "a fixed threshold multiplier instead of choosing it by the fit")
      ->check(DecimalInRange(1.0, 1e6));
  c->add_option("--intervals", args.intervals_csv,
                "the intervals instead of detecting them: CSV t_start_s,t_end_s")
      ->check(CLI::ExistingFile);
  c->add_option("--positions", args.positions_csv,
                "the nominal direction of each interval, in order (SPM, MSPM): a "
                "positions CSV x,y,z")
      ->check(CLI::ExistingFile);
  c->add_flag("--reject-outliers", args.reject_outliers,
              "fit again without the intervals the outlier test flags");
  c->add_option("--weighting", args.weighting,
                "diagonal (default: the paper's G, white noise) or full: fit the chosen "
                "intervals again weighted by their means' covariance under the random "
                "walk measured in the initial static stretch (mpm, mmpm; not with "
                "--reject-outliers)")
      ->check(CLI::IsMember({"diagonal", "full"}));
  c->add_option("--trials", args.trials,
                "trials of the Monte Carlo that predicts this calibration's spread "
                "(default 2000; 0: none)")
      ->check(CLI::Range(0, 10000000));
  c->add_option("--gyro-units", args.gyro_units,
                "imu: the gyroscope's units, counts, dps or rps (default: counts when "
                "--units counts)")
      ->check(CLI::IsMember({"counts", "dps", "rps"}));
  c->add_option("--gyro-nominal-scale", args.gyro_nominal_scale,
                "imu: the gyroscope's counts per --gyro-nominal-unit (one value, or "
                "three: x,y,z), needed for a gyroscope in counts")
      ->delimiter(',')
      ->expected(1, 3);
  c->add_option("--gyro-nominal-unit", args.gyro_nominal_unit,
                "imu: the unit of --gyro-nominal-scale (default dps)")
      ->check(CLI::IsMember({"dps", "rps"}));
  c->add_option("--gyro-bias", args.gyro_bias,
                "imu: the gyroscope's bias from the first static interval (first, "
                "default: the initial stretch) or jointly from every one (joint)")
      ->check(CLI::IsMember({"first", "joint"}));
  args.threads = omp_get_max_threads();
  c->add_option("--threads", args.threads, "threads of that Monte Carlo")
      ->check(CLI::Range(1, 1024));
  return c;
}

namespace {

LogSensor SensorOf(const CalibrateArgs& a) {
  return a.sensor == "accelerometer" ? LogSensor::kAccelerometer : LogSensor::kGyroscope;
}

estimators::Method MethodOf(const CalibrateArgs& a) {
  if (a.method.empty()) return estimators::Method::kNorm;
  const auto gravity =
      estimators::ParseMethodName(a.method, estimators::Reference::kGravity);
  const auto table =
      estimators::ParseMethodName(a.method, estimators::Reference::kTurntableRate);
  return gravity ? *gravity : *table;
}

}  // namespace

std::optional<Eigen::Vector3d> NominalScaleOf(const std::vector<double>& values,
                                              const std::string& flag) {
  if (values.empty()) return std::nullopt;
  if (values.size() == 1) return Eigen::Vector3d::Constant(values[0]);
  if (values.size() != 3) throw ConfigError(flag + " takes one value or three (x,y,z)");
  return Eigen::Vector3d(values[0], values[1], values[2]);
}

namespace {

std::optional<Eigen::Vector3d> NominalScale(const CalibrateArgs& a) {
  return NominalScaleOf(a.nominal_scale, "--nominal-scale");
}

// The reference K [SI], and whether the default gravity is used.
std::pair<double, bool> Reference(const CalibrateArgs& a, estimators::Method method) {
  if (SensorOf(a) == LogSensor::kAccelerometer) {
    if (a.turntable_rate_dps)
      throw ConfigError("--turntable-rate-dps is for a gyroscope");
    return {a.gravity_mps2.value_or(kStandardGravityMps2), !a.gravity_mps2};
  }
  if (a.gravity_mps2) throw ConfigError("--gravity-mps2 is for an accelerometer");
  if (method == estimators::Method::kNorm && !a.turntable_rate_dps) {
    throw ConfigError("--sensor gyroscope with mmpm needs --turntable-rate-dps");
  }
  return {DegToRad(a.turntable_rate_dps.value_or(0.0)), false};
}

// The log's scale: as declared, or for an accelerometer in counts without
// --nominal-scale the one its static intervals give (calibration/nominal_scale.h).
LogScale ScaleOf(const CalibrateArgs& a, const CalibrationRequest& r,
                 const RecordedLog& log) {
  const LogUnit unit = *ParseLogUnit(a.units);
  std::optional<LogUnit> nominal_unit;
  if (!a.nominal_unit.empty()) nominal_unit = ParseLogUnit(a.nominal_unit);
  std::optional<Eigen::Vector3d> nominal = NominalScale(a);
  const bool estimate =
      !nominal && unit == LogUnit::kCounts && r.sensor == LogSensor::kAccelerometer;
  if (estimate) {
    if (nominal_unit) throw ConfigError("--nominal-unit needs --nominal-scale");
    const double strictest =
        *std::min_element(r.multipliers.begin(), r.multipliers.end());
    nominal = Eigen::Vector3d::Constant(EstimateNominalScale(log.t, log.series.front(),
                                                             r.detection, strictest,
                                                             r.reference, a.log)
                                            .counts_per_mps2);
  }
  LogScale scale = MakeLogScale(r.sensor, unit, nominal, nominal_unit);
  scale.nominal_scale_estimated = estimate;
  return scale;
}

}  // namespace

CalibrationRequest MakeCalibrationRequest(const CalibrateArgs& a,
                                          const RecordedLog& log) {
  CalibrationRequest r;
  r.sensor = SensorOf(a);
  r.method = MethodOf(a);
  if (r.sensor == LogSensor::kAccelerometer && a.method == "mmpm") {
    throw ConfigError("--method mmpm is the gyroscope's; use mpm for the accelerometer");
  }
  std::tie(r.reference, std::ignore) = Reference(a, r.method);
  r.detection = {a.window_s, a.init_static_s, a.min_interval_s};
  if (a.threshold) r.multipliers = {*a.threshold};
  r.scale = ScaleOf(a, r, log);
  if (!a.intervals_csv.empty()) r.user_intervals = ReadUserIntervals(a.intervals_csv);
  const bool known = r.method != estimators::Method::kNorm;
  if (known && a.positions_csv.empty()) {
    throw ConfigError("--method " + a.method +
                      " needs --positions: the nominal direction of each interval");
  }
  if (!a.positions_csv.empty()) {
    if (!known)
      throw ConfigError("--positions is for mspm and spm (the norm methods need none)");
    try {
      r.positions = sim::ReadPositionSetCsv(a.positions_csv).directions;
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("--positions: ") + e.what());
    }
  }
  r.reject_outliers = a.reject_outliers;
  r.full_weight = a.weighting == "full";
  if (r.full_weight && known) {
    throw ConfigError(
        "--weighting full is the Gauss-Helmert fit's (mpm, mmpm); --method " + a.method +
        " has no weight matrix to change");
  }
  if (r.full_weight && r.reject_outliers) {
    throw ConfigError(
        "--weighting full with --reject-outliers: the outlier test reads each "
        "interval's residual under the diagonal weight; give one of them");
  }
  return r;
}

std::filesystem::path CalibrationOutDir(const CalibrateArgs& a) { return a.out; }

double MedianSampleRate(const std::vector<double>& t) {
  std::vector<double> dt;
  for (std::size_t k = 1; k < t.size(); ++k) dt.push_back(t[k] - t[k - 1]);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2),
                   dt.end());
  return 1.0 / dt[dt.size() / 2];
}

std::optional<CalibrationPrediction> WriteCalibrationStudy(
    const std::filesystem::path& dir, const std::vector<double>& t,
    std::span<const Eigen::Vector3d> readings, const CalibrationResult& result,
    const CalibrationRequest& request, const CalibrateArgs& args,
    std::optional<Activity>& activity) {
  const std::string made_by = "made by: " + args.command_line;
  WriteFileAtomically(dir / "intervals.csv", IntervalsCsv(result, request.scale));
  WriteFileAtomically(dir / "norm.csv", NormCsv(t, readings, result, request.scale));
  WriteFileAtomically(dir / "positions.csv", CalibrationPositionsCsv(result, made_by));
  WriteFileAtomically(
      dir / "design.yaml",
      CalibrationDesignYaml(result, request, "calibration_study", MedianSampleRate(t),
                            dir / "positions.csv", std::max(args.trials, 1), made_by));
  if (args.trials == 0) return std::nullopt;
  activity.emplace("predicting the " + std::string(LogSensorName(request.sensor)) +
                   "'s accuracy (--trials " + std::to_string(args.trials) + ")");
  const CalibrationPrediction prediction =
      PredictCalibration(dir / "design.yaml", dir / "prediction", args.threads);
  activity.emplace("writing the report to '" + dir.string() + "'");
  return prediction;
}

void PrintCalibrationSummary(const CalibrationResult& r, const CalibrationRequest& q) {
  const estimators::ParamMatrix& reported = r.covariance;
  std::cout << LogSensorName(q.sensor) << " calibrated from " << r.used.size() << " of "
            << r.intervals.size() << " intervals; " << r.choice << "; sigma0 "
            << FormatNumber(std::sqrt(r.diagnostics.variance_factor.value_or(1.0)))
            << "\n";
  for (int j = 0; j < estimators::kNumParams; ++j) {
    const double f = j <= estimators::kSfZ ? 1.0
                     : j <= estimators::kBiasZ
                         ? 1.0 / q.scale.gain[j - estimators::kBiasX]
                         : kDegPerRad;
    std::cout << "  " << estimators::ParamName(j) << " = "
              << FormatNumber(r.estimate.xi[j] * f) << " +- "
              << FormatNumber(std::sqrt(reported(j, j)) * f) << "\n";
  }
}

int CalibrateCommand(const CalibrateArgs& args) {
  if (args.sensor == "imu") return CalibrateImuCommand(args);
  if (!args.gyro_units.empty() || !args.gyro_nominal_scale.empty() ||
      !args.gyro_nominal_unit.empty() || args.gyro_bias != "first") {
    throw ConfigError(
        "--gyro-units, --gyro-nominal-scale, --gyro-nominal-unit and "
        "--gyro-bias are for --sensor imu");
  }
  const std::string columns = args.columns.empty() ? "0,1,2,3" : args.columns;
  std::optional<Activity> activity;
  activity.emplace("reading the log '" + args.log + "' (--columns " + columns + ")");
  const RecordedLog log = ReadRecordedLog(args.log, {columns});
  activity.emplace("calibrating the log '" + args.log + "' (" +
                   std::to_string(log.t.size()) + " rows)");
  const CalibrationRequest request = MakeCalibrationRequest(args, log);
  const CalibrationResult result =
      CalibrateLog(log.t, log.series.front(), request, args.log);
  activity.emplace("writing the calibration to '" + CalibrationOutDir(args).string() +
                   "'");
  const std::filesystem::path dir = CalibrationOutDir(args);
  const CalibrationProvenance provenance{log.path,
                                         log.bytes,
                                         log.sha256,
                                         columns,
                                         Reference(args, request.method).second,
                                         args.command_line,
                                         std::string(Version()),
                                         std::string(GitRevision())};
  EnsureDirectory(dir);
  const std::string made_by = "made by: " + args.command_line;
  WriteFileAtomically(dir / "calibration.json",
                      CalibrationJson(result, request, provenance));
  const std::optional<CalibrationPrediction> prediction = WriteCalibrationStudy(
      dir, log.t, log.series.front(), result, request, args, activity);
  WriteFileAtomically(dir / "report.md",
                      CalibrationReport(result, request, provenance, prediction,
                                        AlternativeProcedures(result, request)));
  PrintCalibrationSummary(result, request);
  std::cout << "wrote " << (dir / "calibration.json").string() << ", "
            << (dir / "report.md").string() << ", design.yaml\n";
  return kExitOk;
}

}  // namespace mpcal::experiments
