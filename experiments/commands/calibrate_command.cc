// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/calibrate_command.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>

#include "estimators/base/activity.h"
#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "experiments/calibration/calibration_file.h"
#include "experiments/calibration/calibration_report.h"
#include "experiments/calibration/imucal_file.h"
#include "experiments/calibration/log_calibration.h"
#include "experiments/commands/calibration_study.h"
#include "experiments/commands/internal/flag_choices.h"
#include "experiments/commands/internal/noise_figures.h"
#include "experiments/logs/glitches.h"
#include "experiments/logs/imucal_sections.h"
#include "experiments/logs/recorded_log.h"
#include "experiments/logs/user_intervals.h"
#include "experiments/output/build_info.h"
#include "experiments/output/output_folder.h"
#include "experiments/studies/point_runner.h"
#include "sim/position_set.h"

namespace mpcal::experiments {
namespace {

// The flags' names of the gyroscope's bias source (the library names none).
const FlagChoices<estimators::GyroBiasSource> kGyroBias = {
    {"initial-rest", estimators::GyroBiasSource::kInitialRest},
    {"all-rests", estimators::GyroBiasSource::kAllRests}};

// The units a flag takes, by their names (log_units.h).
FlagChoices<LogUnit> UnitChoices(std::initializer_list<LogUnit> units) {
  return NamedChoices(units, LogUnitName);
}

}  // namespace

CLI::App* AddCalibrateCommand(CLI::App& app, CalibrateArgs& args) {
  CLI::App* c = app.add_subcommand(
      "calibrate",
      "calibrate a sensor from a recorded log: find its static (or turntable) "
      "intervals, fit them with the same estimators as the Monte Carlo, write "
      "calibration.json and the study (design.yaml) that predicts how good this very "
      "calibration is; see README 'Calibrating your own sensor'");
  c->add_option("LOG", args.log,
                "text log: one row per sample, a time and three axes; comma, ';' or "
                "blanks, '#' comments, an optional header of names with units in "
                "brackets ('ax [m s^-2]', EuRoC's '#timestamp [ns],w_RS_S_x "
                "[rad s^-1],...')")
      ->required()
      ->check(CLI::ExistingFile);
  CalibrationRequest& q = args.request;
  WithChoices(c->add_option("--sensor", q.sensor,
                            "accelerometer, gyroscope, or imu: both from one log of 7 "
                            "columns (t,ax,ay,az,gx,gy,gz), the accelerometer by mpm, "
                            "then the gyroscope by the rotations between its static "
                            "intervals (no turntable)"),
              NamedChoices({CalibrationSensor::kAccelerometer,
                            CalibrationSensor::kGyroscope, CalibrationSensor::kImu},
                           CalibrationSensorName))
      ->required();
  WithChoices(c->add_option("--units", args.units,
                            "the log's units, declared, never guessed: counts, mps2, g, "
                            "mg (accelerometer), dps, rps (gyroscope); default: those "
                            "the header declares ('[m s^-2]', '[rad s^-1]', ...)"),
              UnitChoices({LogUnit::kCounts, LogUnit::kMps2, LogUnit::kG, LogUnit::kMg,
                           LogUnit::kDps, LogUnit::kRps}));
  AddTimeUnitOption(*c, args.time_unit);
  AddSampleRateOption(*c, args.sample_rate_hz);
  WithChoices(c->add_option("--method", q.method,
                            "mpm (default, accelerometer), mmpm (default, gyroscope on "
                            "a turntable), mspm or spm (with --positions)"),
              NamedChoices({CalibrationMethod::kMpm, CalibrationMethod::kMmpm,
                            CalibrationMethod::kMspm, CalibrationMethod::kSpm},
                           CalibrationMethodName));
  c->add_option("--out", args.out, "output folder (required)")
      ->required()
      ->check(NonEmpty());
  c->add_option("--columns", args.columns,
                "the time and three axes: indices (0,4,5,6) or header names "
                "(time,gx,gy,gz); default: those the header's units name, else the "
                "first four columns. imu: the time and six axes, accelerometer first "
                "(default 0,1,2,3,4,5,6); with --gyro-log, four of LOG");
  c->add_option("--gyro-log", args.gyro_log,
                "imu: the gyroscope in a file of its own (LOG then holds the "
                "accelerometer), on the same clock: its readings are interpolated "
                "linearly onto the accelerometer's times (error <= h^2/8 max|w''| for "
                "its step h; README 'Separate files')")
      ->check(CLI::ExistingFile);
  c->add_option("--gyro-columns", args.gyro_columns,
                "imu: the time and three axes of --gyro-log (default as --columns)");
  c->add_option("--nominal-scale", args.nominal_scale,
                "counts per --nominal-unit (one value, or three: x,y,z); the fit then "
                "gives SF relative to it. An accelerometer in counts without it: S "
                "from the radius of the static readings' sphere (said in the output); "
                "a gyroscope in counts needs it")
      ->delimiter(',')
      ->expected(1, 3)
      ->check(NonEmpty());
  WithChoices(c->add_option("--nominal-unit", q.nominal_unit,
                            "the unit of --nominal-scale (default mps2 or dps)"),
              UnitChoices({LogUnit::kMps2, LogUnit::kG, LogUnit::kMg, LogUnit::kDps,
                           LogUnit::kRps}));
  c->add_option("--gravity-mps2", q.gravity_mps2,
                "local gravity (default 9.80665, said in the output)")
      ->check(DecimalInRange(1.0, 100.0));
  c->add_option("--turntable-rate-dps", args.turntable_rate_dps,
                "the turntable's rate (MMPM's reference)")
      ->check(DecimalInRange(1e-3, 1e5));
  c->add_option("--init-static-s", q.detection.init_static_s,
                "the stretch at the start known to be static: the detector's noise "
                "reference (default 30)")
      ->check(DecimalInRange(1.0, 3600.0));
  c->add_option("--min-interval-s", q.detection.min_interval_s,
                "the shortest interval used (default 1)")
      ->check(DecimalInRange(0.0, 3600.0));
  c->add_option("--window-s", q.detection.window_s,
                "the moving-variance window (default 1)")
      ->check(DecimalInRange(0.01, 60.0));
  c->add_option("--threshold", q.threshold,
                "a fixed threshold multiplier instead of choosing it by the fit")
      ->check(DecimalInRange(1.0, 1e6));
  c->add_option("--intervals", args.intervals_csv,
                "the intervals instead of detecting them: CSV t_start_s,t_end_s, or "
                "imucal's section list (JSON {\"x_p\": {\"start\": 540, \"end\": "
                "1271}, ...} in samples: its six faces, with their directions for "
                "mspm and spm, x_p +x up)")
      ->check(CLI::ExistingFile);
  c->add_option("--positions", args.positions_csv,
                "the nominal direction of each interval, in order (SPM, MSPM): a "
                "positions CSV x,y,z")
      ->check(CLI::ExistingFile);
  WithChoices(
      c->add_option("--mounting-rotation", q.mounting,
                    "none (default) or estimate: mspm fits the sensor's rotation in "
                    "its fixture with the nine, and the calibrated output is in the "
                    "fixture's frame (spm and the norm methods cannot see it)"),
      NamedChoices(
          {estimators::MountingRotation::kNone, estimators::MountingRotation::kEstimate},
          estimators::MountingRotationName));
  c->add_flag("--reject-outliers", q.reject_outliers,
              "fit again without the intervals the outlier test flags");
  WithChoices(
      c->add_option("--weighting", q.weighting,
                    "diagonal (default: the paper's G, white noise) or full: fit the "
                    "chosen intervals again weighted by their means' covariance under "
                    "the random walk measured in the initial static stretch (mpm, "
                    "mmpm; not with --reject-outliers)"),
      NamedChoices({FitWeighting::kDiagonal, FitWeighting::kFull}, FitWeightingName));
  c->add_option("--trials", args.trials,
                "trials of the Monte Carlo that predicts this calibration's spread "
                "(default 2000; with --sensor imu, whose gyroscope trials fit the "
                "whole log, 200; 0: none)")
      ->transform(IntegerInRange(0, 10000000));
  WithChoices(c->add_option("--gyro-units", q.gyro_units,
                            "imu: the gyroscope's units, counts, dps or rps (default: "
                            "counts when --units counts)"),
              UnitChoices({LogUnit::kCounts, LogUnit::kDps, LogUnit::kRps}));
  c->add_option("--gyro-nominal-scale", args.gyro_nominal_scale,
                "imu: the gyroscope's counts per --gyro-nominal-unit (one value, or "
                "three: x,y,z), needed for a gyroscope in counts")
      ->delimiter(',')
      ->expected(1, 3)
      ->check(NonEmpty());
  WithChoices(c->add_option("--gyro-nominal-unit", q.gyro_nominal_unit,
                            "imu: the unit of --gyro-nominal-scale (default dps)"),
              UnitChoices({LogUnit::kDps, LogUnit::kRps}));
  WithChoices(c->add_option("--gyro-bias", q.gyro_bias,
                            "imu: the gyroscope's bias: all-rests (default: every "
                            "static interval an observation of zero rate, fitted "
                            "jointly with the rotations) or initial-rest (fixed to the "
                            "mean of the first static interval, the initial stretch)"),
              kGyroBias);
  WithChoices(
      c->add_option("--gyro-method", q.gyro_method,
                    "imu: integration (the rotations between the static "
                    "intervals) or known-angle (turns of --rotation-angle-deg "
                    "about the fixture's axes, output in the fixture's frame); "
                    "default: known-angle when --intervals has x_rot, y_rot, "
                    "z_rot, else integration"),
      NamedChoices({GyroMethod::kIntegration, GyroMethod::kKnownAngle}, GyroMethodName));
  c->add_option("--rotation-angle-deg", args.rotation_angle_deg,
                "imu, known-angle: the angle of every turn (default 360; each turn's "
                "sense is read from its integral)")
      ->check(DecimalInRange(1.0, 36000.0));
  c->add_option("--gyro-full-scale-dps", args.gyro_full_scale_dps,
                "imu: the gyroscope's full scale; a motion with a rate at 98 % of it "
                "is left out of the fit (as is one within 2 % of the ADC's rails, in "
                "counts)")
      ->check(DecimalInRange(1e-3, 1e6));
  c->add_option("--gyro-time-offset", args.gyro_time_offset,
                "imu: how late the gyroscope's stream is against the "
                "accelerometer's: estimate (default: from how the motions tilt the "
                "accelerometer, applied when it is told from zero), none, or a "
                "known delay in seconds (0.05: the gyroscope 50 ms late)");
  c->add_option("--latitude-deg", args.latitude_deg,
                "imu, integration: the site's latitude; the Earth's rate is then "
                "modelled at every static interval and over every motion, with "
                "north's heading fitted (needs --gyro-bias all-rests); without it a "
                "rest may read up to the Earth's 0.0042 deg/s")
      ->check(DecimalInRange(-90.0, 90.0));
  args.threads = omp_get_max_threads();
  c->add_option("--threads", args.threads, "threads of that Monte Carlo")
      ->transform(IntegerInRange(1, 1024));
  return c;
}

namespace {

// One value for every axis, or three; ConfigError naming `flag` otherwise.
std::optional<Eigen::Vector3d> NominalScaleOf(const std::vector<double>& values,
                                              const std::string& flag) {
  if (values.empty()) return std::nullopt;
  if (values.size() == 1) return Eigen::Vector3d::Constant(values[0]);
  if (values.size() != 3) throw ConfigError(flag + " takes one value or three (x,y,z)");
  return Eigen::Vector3d(values[0], values[1], values[2]);
}

// The request of the flags: args.request with the nominal scales, the turntable's
// rate in rad/s, and the intervals and positions files read. Throws ConfigError
// naming the flag (a nominal scale of 2 values, an unreadable file); the rules are
// Validate's (calibration/calibration_request.h).
CalibrationRequest RequestOf(const CalibrateArgs& a) {
  CalibrationRequest q = a.request;
  q.nominal_scale = NominalScaleOf(a.nominal_scale, "--nominal-scale");
  q.gyro_nominal_scale = NominalScaleOf(a.gyro_nominal_scale, "--gyro-nominal-scale");
  if (a.turntable_rate_dps) q.turntable_rate_radps = DegToRad(*a.turntable_rate_dps);
  if (a.units) q.units = *a.units;
  if (a.gyro_full_scale_dps) q.gyro_full_scale_radps = DegToRad(*a.gyro_full_scale_dps);
  if (!a.gyro_time_offset.empty()) {
    q.gyro_time_offset = ParseGyroTimeOffset(a.gyro_time_offset);
  }
  if (a.rotation_angle_deg) q.rotation_angle_rad = DegToRad(*a.rotation_angle_deg);
  if (a.latitude_deg) q.latitude_rad = DegToRad(*a.latitude_deg);
  const bool section_list =
      !a.intervals_csv.empty() && IsSectionListFile(a.intervals_csv);
  if (!a.intervals_csv.empty() && !section_list) {
    q.user_intervals = ReadUserIntervals(a.intervals_csv);
  }
  const bool known =
      q.method == CalibrationMethod::kMspm || q.method == CalibrationMethod::kSpm;
  if (section_list) {
    const std::vector<ImucalSection> sections = ReadImucalSections(a.intervals_csv);
    if (known && a.positions_csv.empty()) q.positions = FaceDirections(sections);
    const bool turns = std::any_of(sections.begin(), sections.end(),
                                   [](const ImucalSection& s) { return s.sign == 0; });
    if (q.sensor == CalibrationSensor::kImu && turns && !q.gyro_method) {
      q.gyro_method = GyroMethod::kKnownAngle;  // GyroMethodOf's choice, before the log
    }
  }
  if (!a.positions_csv.empty()) {
    try {
      q.positions = sim::ReadPositionSetCsv(a.positions_csv).directions;
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("--positions: ") + e.what());
    }
  }
  return q;
}

// An earlier run's prediction/, which would sit beside a calibration it does not
// belong to (--trials 0), or hold an unfinished run a fresh prediction is refused
// over (an interrupted calibrate). Removed as that run's output: the files its
// record names (any other file of a run's name there is refused), its
// manifest.json, the folder when it is then empty. Whether there was one.
bool RemoveEarlierPrediction(const std::filesystem::path& prediction) {
  if (!std::filesystem::exists(prediction)) return false;
  {
    OutputFolder folder(prediction, {});
    folder.Claim(RunOutputNames());
    folder.RemoveClaimed();
    folder.Commit();
  }
  std::error_code ec;
  std::filesystem::remove(prediction / kManifestFileName, ec);
  std::filesystem::remove(prediction, ec);  // fails, as it should, when not empty
  return true;
}

}  // namespace

std::filesystem::path CalibrationOutDir(const CalibrateArgs& a) { return a.out; }

// The log's median sample rate [Hz], as its timestamps resolve it: the median period
// P rounded to the timestamps' decimal step q (at most 1 ns), its inverse to the
// digits that step carries (P is known to q/2, relative q/(2P), so ceil(log10(2P/q))
// digits): 100 for "0.0000, 0.0100, ...", never the 100.00000000009095 of the
// subtraction's rounding.
double MedianSampleRate(const std::vector<double>& t) {
  std::vector<double> dt;
  for (std::size_t k = 1; k < t.size(); ++k) dt.push_back(t[k] - t[k - 1]);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2),
                   dt.end());
  const double q = DecimalResolution(t, 9);
  const double period = std::max(q, std::round(dt[dt.size() / 2] / q) * q);
  const int digits = static_cast<int>(std::ceil(std::log10(2.0 * period / q)));
  return RoundedToSignificant(1.0 / period, std::max(digits, 1));
}

LogInput ReadCalibrationLog(const CalibrateArgs& args, CalibrationRequest& request) {
  const bool imu = request.sensor == CalibrationSensor::kImu;
  const LogSensor sensor = request.sensor == CalibrationSensor::kGyroscope
                               ? LogSensor::kGyroscope
                               : LogSensor::kAccelerometer;
  std::vector<LogSensor> sensors = {sensor};
  if (imu) sensors.push_back(LogSensor::kGyroscope);
  LogInput input = ReadLogInput({.log = args.log,
                                 .columns = args.columns,
                                 .gyro_log = args.gyro_log,
                                 .gyro_columns = args.gyro_columns,
                                 .time_unit = args.time_unit,
                                 .sample_rate_hz = args.sample_rate_hz},
                                sensors, true);
  if (!args.intervals_csv.empty() && IsSectionListFile(args.intervals_csv)) {
    const std::vector<ImucalSection> sections = ReadImucalSections(args.intervals_csv);
    request.user_intervals = FaceIntervals(sections, args.intervals_csv, input.log.t,
                                           input.log.sample_rate_hz, args.log);
    if (imu && request.gyro_method != GyroMethod::kIntegration) {
      request.rotation_intervals = RotationIntervals(
          sections, args.intervals_csv, input.log.t, input.log.sample_rate_hz, args.log);
    }
    input.notes.push_back(SectionListNote(sections, args.intervals_csv,
                                          !request.rotation_intervals.empty()));
  }
  const std::optional<LogUnit> units = UnitOf(input, 0, sensor, args.units, "--units");
  if (!units) {
    throw ConfigError("--units: not given, and the header of '" + args.log +
                      "' declares no unit of the columns " + input.specs.front() +
                      ": give --units counts|mps2|g|mg|dps|rps");
  }
  request.units = *units;
  if (imu && !request.gyro_units) {
    request.gyro_units = UnitOf(input, 1, LogSensor::kGyroscope, {}, "--gyro-units");
  }
  Validate(request);
  return input;
}

std::vector<std::filesystem::path> CalibrationInputs(const CalibrateArgs& args) {
  std::vector<std::filesystem::path> inputs = {args.log};
  if (!args.gyro_log.empty()) inputs.emplace_back(args.gyro_log);
  if (!args.intervals_csv.empty()) inputs.emplace_back(args.intervals_csv);
  if (!args.positions_csv.empty()) inputs.emplace_back(args.positions_csv);
  return inputs;
}

std::span<const std::string> CalibrationOutputNames() {
  static const std::vector<std::string> names = {
      "calibration.json", "calibration.imucal.json", "report.md",   "intervals.csv",
      "norm.csv",         "positions.csv",           "design.yaml", "imu.yaml"};
  return names;
}

double MeanSampleRate(std::span<const double> t) {
  return static_cast<double>(t.size() - 1) / (t.back() - t.front());
}

CalibrationNoise MeasuredNoise(const CalibrationResult& r, std::span<const double> t) {
  CalibrationNoise noise;
  noise.sample_rate_hz = MeanSampleRate(t);
  if (r.setup.sensor == LogSensor::kAccelerometer) {
    noise.accelerometer_sigma = r.sigma;
    if (r.random_walk) noise.accelerometer_random_walk = r.random_walk->random_walk;
  } else {
    noise.gyroscope_sigma = r.sigma;
  }
  return noise;
}

void WriteCalibrationFiles(const std::filesystem::path& dir,
                           const std::string& calibration_json) {
  WriteFileAtomically(dir / "calibration.json", calibration_json);
  const std::vector<AppliedCalibration> written =
      ParseCalibrationFile(calibration_json, (dir / "calibration.json").string());
  WriteFileAtomically(dir / "calibration.imucal.json",
                      ImucalJson(ImucalFromCalibrations(written)));
}

int CalibrationEnd(const std::filesystem::path& dir,
                   const std::optional<CalibrationPrediction>& prediction) {
  if (!StopFlag().load()) return kExitOk;
  std::cerr << "mpcal: interrupted: kept calibration.json, calibration.imucal.json, "
               "report.md, intervals.csv, "
               "norm.csv, positions.csv and design.yaml in '"
            << dir.string() << "'; ";
  if (prediction) {
    std::cerr << "the prediction in '" << prediction->study_dir << "' covers "
              << prediction->trials << " of " << prediction->of << " trials";
  } else {
    std::cerr << "the prediction was not run";
  }
  std::cerr << "; run the command again for the whole of it\n";
  return kExitInterrupted;
}

StudyConfig OneSensorStudy(const std::vector<double>& t, const CalibrationResult& result,
                           const CalibrateArgs& args) {
  return CalibrationStudy(result, MedianSampleRate(t), "positions.csv",
                          PredictionTrials(args, false), "made by: " + args.command_line);
}

int PredictionTrials(const CalibrateArgs& args, bool integration) {
  if (args.trials) return std::max(*args.trials, 1);
  return integration ? kIntegrationPredictionTrials : kPredictionTrials;
}

std::optional<CalibrationPrediction> WriteCalibrationStudy(
    const std::filesystem::path& dir, const std::vector<double>& t,
    std::span<const Eigen::Vector3d> readings, const CalibrationResult& result,
    const StudyConfig& study, const CalibrateArgs& args,
    std::optional<Activity>& activity) {
  const LogScale& scale = result.setup.scale;
  const std::string made_by = "made by: " + args.command_line;
  WriteFileAtomically(dir / "intervals.csv", IntervalsCsv(result, scale));
  WriteFileAtomically(dir / "norm.csv", NormCsv(t, readings, result, scale));
  WriteFileAtomically(dir / "positions.csv", CalibrationPositionsCsv(study, made_by));
  WriteFileAtomically(dir / "design.yaml", CalibrationDesignYaml(study, made_by));
  if (StopFlag().load()) return std::nullopt;
  const std::filesystem::path earlier = dir / "prediction";
  const bool none = args.trials == 0;
  if (RemoveEarlierPrediction(earlier) && none) {
    std::cerr << "mpcal: note: --trials 0: removed the earlier prediction in '"
              << earlier.string() << "'"
              << (std::filesystem::exists(earlier) ? " (other files there were kept)"
                                                   : "")
              << "\n";
  }
  if (none) return std::nullopt;
  if (result.mounting) {
    std::cerr << "mpcal: note: --mounting-rotation estimate: no prediction (--trials): "
                 "design.yaml is mspm's study without the rotation, which the Monte "
                 "Carlo cannot simulate yet; calibration.json's a-priori deviations "
                 "are the bound with it\n";
    return std::nullopt;
  }
  activity.emplace("predicting the " +
                   std::string(study.sensors.size() == 2
                                   ? "IMU"
                                   : LogSensorName(result.setup.sensor)) +
                   "'s accuracy (" + std::to_string(study.trials) + " trials)");
  const CalibrationPrediction prediction =
      PredictCalibration(study, dir / "design.yaml", dir / "prediction", args.threads,
                         args.command_line, &StopFlag());
  activity.emplace("writing the report to '" + dir.string() + "'");
  return prediction;
}

void PrintCalibrationSummary(const CalibrationResult& r) {
  for (const std::string& note : r.notes) std::cerr << "mpcal: note: " << note << "\n";
  const estimators::ParamMatrix& reported = r.covariance;
  std::cout << LogSensorName(r.setup.sensor) << " calibrated from " << r.used.size()
            << " of " << r.intervals.size() << " intervals; " << r.choice
            << "; sigma0 of the diagonal-weight fit "
            << ReadableNumber(std::sqrt(r.diagnostics.variance_factor.value_or(1.0)));
  if (r.random_walk) {
    std::cout << ", of the full-weight fit "
              << ReadableNumber(std::sqrt(r.full_weight_variance_factor.value_or(1.0)));
  }
  std::cout << "\n";
  if (r.mounting) {
    const Eigen::Vector3d sd = r.mounting->covariance.diagonal().cwiseSqrt() * kDegPerRad;
    std::cout << "  mounting rotation (sensor to fixture; the output is in the "
                 "fixture's frame):\n";
    for (int a = 0; a < 3; ++a) {
      std::cout << "    phi_"
                << "xyz"[a] << " = "
                << ReadableNumber(r.mounting->phi_rad[a] * kDegPerRad, sd[a]) << " +- "
                << ReadableNumber(sd[a], sd[a]) << " deg\n";
    }
  }
  for (int j = 0; j < estimators::kNumParams; ++j) {
    const bool bias = j >= estimators::kBiasX && j <= estimators::kBiasZ;
    const double f = j <= estimators::kSfZ ? 1.0
                     : bias                ? BiasUnitPerSi(r.setup.sensor)
                                           : kDegPerRad;
    const double sigma = std::sqrt(reported(j, j)) * f;
    std::cout << "  " << estimators::ParamName(j) << " = "
              << ReadableNumber(r.estimate.xi[j] * f, sigma) << " +- "
              << ReadableNumber(sigma, sigma)
              << (bias ? " " + std::string(BiasUnitName(r.setup.sensor))
                       : std::string(j > estimators::kBiasZ ? " deg" : ""))
              << "\n";
  }
}

int CalibrateCommand(const CalibrateArgs& args) {
  InstallStopHandlers();
  CalibrationRequest request = RequestOf(args);
  if (args.units) Validate(request);
  std::optional<Activity> activity;
  activity.emplace("reading the log '" + args.log + "'");
  const LogInput input = ReadCalibrationLog(args, request);
  OutputFolder folder(CalibrationOutDir(args), CalibrationInputs(args));
  folder.Claim(CalibrationOutputNames());
  if (request.sensor == CalibrationSensor::kImu) {
    return CalibrateImuCommand(args, request, input, folder);
  }
  const RecordedLog& log = input.log;
  const std::string& columns = input.specs.front();
  activity.emplace("calibrating the log '" + args.log + "' (" +
                   std::to_string(log.t.size()) + " rows)");
  CalibrationResult result = CalibrateLog(log.t, log.series.front(), request, args.log);
  result.notes.insert(result.notes.end(), input.notes.begin(), input.notes.end());
  const std::filesystem::path& dir = folder.path();
  activity.emplace("writing the calibration to '" + dir.string() + "'");
  const CalibrationProvenance provenance{.log_path = log.path,
                                         .log_bytes = log.bytes,
                                         .log_sha256 = log.sha256,
                                         .columns = columns,
                                         .command = args.command_line,
                                         .version = std::string(Version()),
                                         .revision = std::string(GitRevision())};
  WriteCalibrationFiles(dir, CalibrationJson(result, provenance));
  WriteFileAtomically(
      dir / "imu.yaml",
      CalibrationImuYaml(MeasuredNoise(result, log.t), "made by: " + args.command_line));
  const std::optional<CalibrationPrediction> prediction =
      WriteCalibrationStudy(dir, log.t, log.series.front(), result,
                            OneSensorStudy(log.t, result, args), args, activity);
  WriteFileAtomically(
      dir / "report.md",
      CalibrationReport(result, provenance, prediction, AlternativeProcedures(result)));
  folder.Commit();
  PrintCalibrationSummary(result);
  std::cout << "wrote " << (dir / "calibration.json").string() << ", "
            << (dir / "report.md").string()
            << ", calibration.imucal.json, imu.yaml, design.yaml\n";
  return CalibrationEnd(dir, prediction);
}

}  // namespace mpcal::experiments
