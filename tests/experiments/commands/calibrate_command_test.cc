// SPDX-License-Identifier: BSD-3-Clause
// `mpcal calibrate` on logs of `mpcal simulate-log`: the a-priori standard deviations
// are the bound of the design it writes; the reader's and the flags' rejections name
// what is wrong and write nothing; SPM and MSPM with --positions.
#include "experiments/commands/calibrate_command.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "estimators/base/units.h"
#include "experiments/calibration/calibration_file.h"
#include "experiments/commands/simulate_log_command.h"
#include "experiments/config/study_yaml.h"
#include "experiments/studies/sensor_setup.h"
#include "sim/position_set.h"
#include "tests/experiments/calibration/simulated_calibration.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Writes one simulated log as `mpcal simulate-log` does, into dir/imu.csv and
// dir/truth.json; returns the log's path.
fs::path WriteSimulatedLog(const fs::path& dir, const StudyConfig& study) {
  const SimulatedLogFiles files =
      SimulateLog(study, "test.yaml", study.seed, "made by: a test");
  fs::create_directories(dir);
  WriteFileAtomically(dir / "imu.csv", files.log);
  WriteFileAtomically(dir / "truth.json", files.truth_json);
  return dir / "imu.csv";
}

// `mpcal calibrate LOG --sensor accelerometer --units counts --nominal-scale 300
// --out OUT --trials 0`.
CalibrateArgs CountsArgs(const fs::path& log, const fs::path& out) {
  CalibrateArgs a;
  a.log = log.string();
  a.request.sensor = CalibrationSensor::kAccelerometer;
  a.units = LogUnit::kCounts;
  a.nominal_scale = {300.0};
  a.out = out.string();
  a.trials = 0;
  a.command_line = "mpcal calibrate " + a.log;
  return a;
}

json ReadJson(const fs::path& path) { return json::parse(ReadFile(path)); }

// The a-priori standard deviations of calibration.json are the bound of design.yaml
// as `mpcal crlb design.yaml` computes it (LoadStudyConfig, SensorCrlb: what
// WriteStudyBound prints), in the same units: the bias in mg or deg/s in both files,
// whatever the log's unit (`bias_unit`, with `bias_per_si` its factor from SI).
// design.yaml and positions.csv write every number in the shortest text that reads
// back as the same double; the mg and degree conversions and the directions'
// normalisation move the inputs by a few eps, and the bound is smooth in them: 1e-12
// relative bounds the difference (calibration.json itself holds doubles exactly:
// nlohmann writes the shortest round-trip text).
void ExpectAPrioriIsTheBound(const CalibrateArgs& args, const std::string& bias_unit,
                             double bias_per_si) {
  ASSERT_EQ(CalibrateCommand(args), kExitOk);
  const fs::path out(args.out);
  const json a_priori =
      ReadJson(out / "calibration.json").at("standard_deviation_a_priori");
  const StudyConfig design = LoadStudyConfig((out / "design.yaml").string());
  ASSERT_EQ(design.sensors.size(), 1u);
  const estimators::Crlb bound = SensorCrlb(design, design.sensors[0]);
  for (int j = 0; j < estimators::kNumParams; ++j) {
    const bool bias = j >= estimators::kBiasX && j <= estimators::kBiasZ;
    const double to_file = j <= estimators::kSfZ ? 1.0 : bias ? bias_per_si : kDegPerRad;
    const std::string group = j <= estimators::kSfZ ? "scale_factor"
                              : bias                ? "bias_" + bias_unit
                                                    : "nonorthogonality_deg";
    const double in_file = a_priori.at(group).at(static_cast<std::size_t>(j % 3));
    EXPECT_NEAR(in_file, bound.std[j] * to_file, 1e-12 * bound.std[j] * to_file)
        << estimators::ParamName(j);
  }
}

TEST(CalibrateCommand, TheAPrioriDeviationsAreTheBoundOfTheWrittenDesign) {
  const TempDir dir = FreshTempDir("calibrate_bound");
  const fs::path handheld = WriteSimulatedLog(
      dir / "handheld", ExampleStudy("log_handheld.yaml", kShortHandheld));
  ExpectAPrioriIsTheBound(CountsArgs(handheld, dir / "accelerometer"), "mg",
                          MpsToMilliG(1.0));
  // log_turntable.yaml's gyroscope as its comment calibrates it: --columns 0,4,5,6
  // --nominal-scale 100 --nominal-unit dps --turntable-rate-dps 30.
  const fs::path table =
      WriteSimulatedLog(dir / "turntable", ExampleStudy("log_turntable.yaml"));
  CalibrateArgs gyro = CountsArgs(table, dir / "gyroscope");
  gyro.request.sensor = CalibrationSensor::kGyroscope;
  gyro.nominal_scale = {100.0};
  gyro.request.nominal_unit = LogUnit::kDps;
  gyro.columns = "0,4,5,6";
  gyro.turntable_rate_dps = 30.0;
  ExpectAPrioriIsTheBound(gyro, "dps", kDegPerRad);
}

// design.yaml is the study the prediction ran, as the one writer writes it: read
// back, it is the study the prediction's manifest records, and written again, the
// same text (after its comment lines). It names positions.csv relative to its own
// folder, which the loader resolves from here.
TEST(CalibrateCommand, TheDesignIsTheStudyThePredictionRan) {
  const TempDir dir = FreshTempDir("calibrate_design");
  const fs::path handheld = WriteSimulatedLog(
      dir / "handheld", ExampleStudy("log_handheld.yaml", kShortHandheld));
  CalibrateArgs args = CountsArgs(handheld, dir / "out");
  args.trials = 24;
  ASSERT_EQ(CalibrateCommand(args), kExitOk);
  const std::string text = ReadFile(dir / "out" / "design.yaml");
  StudyConfig design = LoadStudyConfig((dir / "out" / "design.yaml").string());
  EXPECT_EQ(design.positions.name, (dir / "out" / "positions.csv").string());
  design.positions.name = "positions.csv";
  const json manifest = ReadJson(dir / "out" / "prediction" / "manifest.json");
  EXPECT_EQ(manifest.at("config_resolved").get<std::string>(), WriteStudyYaml(design));
  EXPECT_TRUE(text.ends_with(WriteStudyYaml(design))) << text;
  EXPECT_EQ(design.trials, 24);
  EXPECT_EQ(StudyInputs(design).size(), 1u);  // positions.csv, with its digest
}

// A small log t,ax,ay,az in counts; line 4 (the third row) is replaced by `row`.
std::string LogWithRow(const std::string& row) {
  std::string text = "t,ax,ay,az\n0.00,32768,32770,35710\n0.01,32767,32771,35709\n";
  text += row + "\n";
  for (int k = 3; k < 10; ++k) text += "0.0" + std::to_string(k) + ",32768,32769,35711\n";
  return text;
}

bool AbsentOrEmpty(const fs::path& dir) { return !fs::exists(dir) || fs::is_empty(dir); }

// Runs calibrate on `args`, expecting ConfigError (exit 2) whose message holds each
// of `parts`, and nothing written to --out.
void ExpectConfigError(const CalibrateArgs& args, const std::vector<std::string>& parts) {
  try {
    CalibrateCommand(args);
    ADD_FAILURE() << "no error; expected one naming " << parts.front();
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    for (const std::string& p : parts) EXPECT_NE(what.find(p), std::string::npos) << what;
  }
  EXPECT_TRUE(AbsentOrEmpty(args.out)) << args.out;
}

TEST(CalibrateCommand, AnUnreadableLogNamesItsFileAndLineAndWritesNothing) {
  const TempDir dir = FreshTempDir("calibrate_reader");
  fs::create_directories(dir.path());
  const std::vector<std::pair<std::string, std::string>> rows = {
      {"0.02,32768,32769", "expected 4 fields"},
      {"0.02,32768,oops,35711", "(ay): 'oops' is not a decimal number"},
      {"0.02,nan,32769,35711", "(ax): 'nan' must be finite"},
      {"0.02,32768,32769,inf", "(az): 'inf' must be finite"},
      {"0.005,32768,32769,35711", "goes backwards"},
      {"0.01,32768,32769,35711", "duplicate timestamp"}};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const fs::path log = dir / ("bad" + std::to_string(k) + ".csv");
    WriteFileAtomically(log, LogWithRow(rows[k].first));
    SCOPED_TRACE(rows[k].first);
    ExpectConfigError(CountsArgs(log, dir / "out"),
                      {log.string() + ":4:", rows[k].second});
  }
}

TEST(CalibrateCommand, BadFlagsNameTheFlagAndWriteNothing) {
  const TempDir dir = FreshTempDir("calibrate_flags");
  fs::create_directories(dir.path());
  const fs::path log = dir / "log.csv";
  WriteFileAtomically(log, LogWithRow("0.02,32768,32769,35711"));
  CalibrateArgs args = CountsArgs(log, dir / "out");
  args.units = LogUnit::kDps;
  ExpectConfigError(args, {"--units dps", "not a unit of the accelerometer"});
  args = CountsArgs(log, dir / "out");
  args.units = LogUnit::kMps2;
  ExpectConfigError(args, {"--units mps2", "--nominal-scale is for a log in counts"});
  args = CountsArgs(log, dir / "out");
  args.request.method = CalibrationMethod::kMspm;
  ExpectConfigError(args, {"--method mspm needs --positions"});
  args = CountsArgs(log, dir / "out");
  args.request.weighting = FitWeighting::kFull;
  args.request.reject_outliers = true;
  ExpectConfigError(args, {"--weighting full with --reject-outliers"});
  args = CountsArgs(log, dir / "out");
  args.request.method = CalibrationMethod::kMspm;
  args.positions_csv = (dir / "positions.csv").string();
  WriteFileAtomically(dir / "positions.csv", "x,y,z\n1,0,0\n");
  args.request.weighting = FitWeighting::kFull;
  ExpectConfigError(args, {"--weighting full is the Gauss-Helmert fit's", "mspm"});
}

// An unknown unit is refused by the parser (CLI::ParseError: exit 2), before any run,
// with the choices; so is the enum's integer, which CheckedTransformer alone would
// take. The same line with a known unit parses.
TEST(CalibrateCommand, AnUnknownUnitIsAParseError) {
  const TempDir dir = FreshTempDir("calibrate_unit");
  fs::create_directories(dir.path());
  const fs::path log = dir / "log.csv";
  WriteFileAtomically(log, LogWithRow("0.02,32768,32769,35711"));
  const std::string line = "calibrate " + log.string() +
                           " --sensor accelerometer --out " + (dir / "cal").string();
  {
    CLI::App app;
    CalibrateArgs args;
    AddCalibrateCommand(app, args);
    EXPECT_NO_THROW(app.parse(line + " --units counts", false));
    EXPECT_EQ(args.units, LogUnit::kCounts);
  }
  for (const std::string value : {"furlongs", "0"}) {
    CLI::App app;
    CalibrateArgs args;
    AddCalibrateCommand(app, args);
    try {
      app.parse(line + " --units " + value, false);
      ADD_FAILURE() << "--units " << value << " accepted";
    } catch (const CLI::ParseError& e) {
      EXPECT_EQ(std::string(e.what()),
                "--units: " + value + " not in {counts,mps2,g,mg,dps,rps}");
    }
  }
}

// Every flag with a few values parses to its enum (commands/internal/flag_choices.h),
// and --help lists each one's names.
TEST(CalibrateCommand, FlagsParseToTheirEnumsAndTheHelpListsTheNames) {
  CLI::App app;
  CalibrateArgs args;
  CLI::App* calibrate = AddCalibrateCommand(app, args);
  const fs::path log = fs::path(MPCAL_SOURCE_DIR) / "README.md";  // any existing file
  app.parse("calibrate " + log.string() +
                " --sensor imu --units mg --method mpm --nominal-unit g "
                "--weighting full --gyro-units rps --gyro-nominal-unit rps "
                "--gyro-bias initial-rest --time-unit us --out /tmp/unused",
            false);
  const CalibrationRequest& q = args.request;
  EXPECT_EQ(q.sensor, CalibrationSensor::kImu);
  EXPECT_EQ(args.units, LogUnit::kMg);
  EXPECT_EQ(args.time_unit, TimeUnit::kMicroseconds);
  EXPECT_EQ(q.method, CalibrationMethod::kMpm);
  EXPECT_EQ(q.nominal_unit, LogUnit::kG);
  EXPECT_EQ(q.weighting, FitWeighting::kFull);
  EXPECT_EQ(q.gyro_units, LogUnit::kRps);
  EXPECT_EQ(q.gyro_nominal_unit, LogUnit::kRps);
  EXPECT_EQ(q.gyro_bias, estimators::GyroBiasSource::kInitialRest);
  CalibrateArgs defaults;
  CLI::App other;
  AddCalibrateCommand(other, defaults);
  other.parse("calibrate " + log.string() + " --sensor gyroscope --units dps --out x",
              false);
  EXPECT_EQ(defaults.request.sensor, CalibrationSensor::kGyroscope);
  EXPECT_FALSE(defaults.request.method.has_value());
  EXPECT_EQ(defaults.request.weighting, FitWeighting::kDiagonal);
  EXPECT_FALSE(defaults.request.gyro_bias.has_value());
  EXPECT_FALSE(defaults.time_unit.has_value());
  const std::string help = calibrate->help();
  for (const std::string names :
       {"{accelerometer,gyroscope,imu}", "{counts,mps2,g,mg,dps,rps}",
        "{mpm,mmpm,mspm,spm}", "{mps2,g,mg,dps,rps}", "{diagonal,full}",
        "{counts,dps,rps}", "{dps,rps}", "{initial-rest,all-rests}", "{s,ms,us,ns}"}) {
    EXPECT_NE(help.find(names), std::string::npos) << names << " in\n" << help;
  }
}

// The six faces by hand (raw counts, the hand's wobble and twist, jitter), 6 s each.
StudyConfig SixFaces() {
  return ExampleStudy("log_handheld.yaml", {"positions=six", "samples_per_position=600",
                                            "log.initial_static_s=35"});
}

fs::path WritePositions(const fs::path& path, std::size_t count) {
  std::vector<Eigen::Vector3d> d = sim::MakePositionSet("six").directions;
  d.resize(count);
  WriteFileAtomically(path, sim::PositionSetCsv(d, "the faces in the order visited"));
  return path;
}

// --positions with another count than the intervals found: refused, both counts said.
TEST(CalibrateCommand, APositionsCountMismatchNamesBothCounts) {
  const TempDir dir = FreshTempDir("calibrate_positions_count");
  CalibrateArgs args = CountsArgs(WriteSimulatedLog(dir, SixFaces()), dir / "out");
  args.request.method = CalibrationMethod::kMspm;
  args.positions_csv = WritePositions(dir / "five.csv", 5).string();
  ExpectConfigError(args, {"6 intervals, the positions file lists 5"});
}

// SPM and MSPM from the six faces with --positions: the truth of truth.json within
// 5 reported standard deviations (a posteriori for MSPM, r = 3 * 6 - 9 = 9; SPM has
// no redundancy and reports its bound); SPM estimates no angles and reports them 0.
TEST(CalibrateCommand, SixFacesCalibrateWithPositions) {
  const TempDir dir = FreshTempDir("calibrate_positions");
  const fs::path log = WriteSimulatedLog(dir, SixFaces());
  const estimators::ParamVector truth =
      TrueParameters(ReadJson(dir / "truth.json"), "accelerometer");
  for (const auto& [method, named] :
       {std::pair<std::string, CalibrationMethod>{"mspm", CalibrationMethod::kMspm},
        {"spm", CalibrationMethod::kSpm}}) {
    SCOPED_TRACE(method);
    CalibrateArgs args = CountsArgs(log, dir / method);
    args.request.method = named;
    args.positions_csv = WritePositions(dir / "six.csv", 6).string();
    ASSERT_EQ(CalibrateCommand(args), kExitOk);
    const json cal = ReadJson(dir / method / "calibration.json");
    EXPECT_EQ(cal.at("method"), method);
    EXPECT_EQ(cal.at("intervals_used"), 6);
    const ReportedCalibration r = ReadReported(cal);
    for (int j = 0; j < estimators::kNumParams; ++j) {
      if (method == "spm" && j >= estimators::kThetaYz) {
        EXPECT_EQ(r.parameters[j], 0.0);
        continue;
      }
      EXPECT_GT(r.standard_deviation[j], 0.0) << estimators::ParamName(j);
      EXPECT_NEAR(r.parameters[j], truth[j], 5.0 * r.standard_deviation[j])
          << estimators::ParamName(j);
    }
  }
}

// `mpcal calibrate LOG --sensor imu --units mps2 --gyro-units dps --init-static-s 6`
// on a noise-free log (NoiseFreeImuStudy: 409.6 Hz, the integration's error 4e-10): the
// gyroscope's twelve parameters of calibration.json against truth.json's to 1e-9 of
// each one's scale (1 for SF, 1 deg/s for the bias in the log's deg/s, and 1e-9 rad
// = 5.7e-8 deg for the angles), and its correction maps into the accelerometer's
// frame: an IMU file of two objects that `apply` reads.
TEST(CalibrateCommand, ImuRecoversTheGyroscopeWithoutATurntable) {
  const TempDir dir = FreshTempDir("calibrate_imu");
  CalibrateArgs args =
      CountsArgs(WriteSimulatedLog(dir.path(), NoiseFreeImuStudy()), dir.path() / "out");
  args.request.sensor = CalibrationSensor::kImu;
  args.units = LogUnit::kMps2;
  args.nominal_scale.clear();
  args.request.gyro_units = LogUnit::kDps;
  args.request.detection.init_static_s = 6.0;
  ASSERT_EQ(CalibrateCommand(args), kExitOk);
  const json calibration = ReadJson(dir.path() / "out" / "calibration.json");
  EXPECT_EQ(calibration.at("sensor"), "imu");
  EXPECT_EQ(calibration.at("gyroscope").at("method"), "integration");
  EXPECT_EQ(calibration.at("gyroscope").at("correction").at("frame"), "accelerometer");
  const estimators::GyroParamVector reported =
      ReadReportedGyroscope(calibration.at("gyroscope")).parameters;
  const estimators::GyroParamVector truth =
      TrueGyroParameters(ReadJson(dir.path() / "truth.json"));
  for (int j = 0; j < estimators::kNumGyroParams; ++j) {
    const double scale = j >= estimators::kThetaYz ? kDegPerRad : 1.0;
    EXPECT_NEAR(reported[j], truth[j], 1e-9 * scale) << estimators::GyroParamName(j);
  }
  EXPECT_EQ(
      ParseCalibrationFile(ReadFile(dir.path() / "out" / "calibration.json"), "c").size(),
      2u);
}

TEST(CalibrateCommand, ImuFlagsThatDoNotApplyNameThemselves) {
  const TempDir dir = FreshTempDir("calibrate_imu_flags");
  const fs::path log = WriteSimulatedLog(dir.path(), ExampleStudy("log_imu.yaml"));
  CalibrateArgs args = CountsArgs(log, dir.path() / "out");
  args.request.sensor = CalibrationSensor::kImu;
  ExpectConfigError(args, {"--gyro-nominal-scale"});  // counts need it
  args.gyro_nominal_scale = {100.0};
  args.request.method = CalibrationMethod::kMspm;
  ExpectConfigError(args, {"--method mspm"});
  args.request.method.reset();
  args.turntable_rate_dps = 30.0;
  ExpectConfigError(args, {"--turntable-rate-dps"});
  args.turntable_rate_dps.reset();
  args.columns = "0,1,2,3";
  ExpectConfigError(args, {"--columns '0,1,2,3'", "six axes"});
  args = CountsArgs(log, dir.path() / "out");
  args.request.gyro_bias = estimators::GyroBiasSource::kAllRests;
  ExpectConfigError(args, {"--gyro-bias", "--sensor imu"});
}

// The used rows of an intervals.csv of calibrate: "start_s,end_s" as written.
std::vector<std::string> UsedTimes(const fs::path& intervals_csv) {
  std::vector<std::string> times;
  for (const std::string& line : DataLines(ReadFile(intervals_csv))) {
    const std::vector<std::string> f = Fields(line);
    if (f.size() > 11 && f[11] == "true") times.push_back(f[2] + "," + f[3]);
  }
  return times;
}

// The times of a log as written (its first column).
std::set<std::string> LogTimes(const fs::path& log) {
  std::set<std::string> times;
  for (const std::string& line : DataLines(ReadFile(log))) {
    times.insert(Fields(line).front());
  }
  return times;
}

// calibrate's own intervals.csv given back as --intervals: the used intervals select
// the same samples (their times are written as the log's own, the shortest text that
// reads back as the same double), so the fit is the same to the bit; on a count log of
// the hand's motion with +-10 % jitter (accelerometer) and a turntable's (gyroscope:
// rotation rows).
TEST(CalibrateCommand, ItsOwnIntervalsGiveTheSameCalibrationAgain) {
  const TempDir dir = FreshTempDir("calibrate_intervals_again");
  CalibrateArgs accelerometer =
      CountsArgs(WriteSimulatedLog(dir / "handheld",
                                   ExampleStudy("log_handheld.yaml", kShortHandheld)),
                 dir / "accelerometer");
  CalibrateArgs gyroscope =
      CountsArgs(WriteSimulatedLog(dir / "turntable", ExampleStudy("log_turntable.yaml")),
                 dir / "gyroscope");
  gyroscope.request.sensor = CalibrationSensor::kGyroscope;
  gyroscope.nominal_scale = {100.0};
  gyroscope.request.nominal_unit = LogUnit::kDps;
  gyroscope.columns = "0,4,5,6";
  gyroscope.turntable_rate_dps = 30.0;
  for (CalibrateArgs args : {accelerometer, gyroscope}) {
    SCOPED_TRACE(args.out);
    ASSERT_EQ(CalibrateCommand(args), kExitOk);
    const fs::path first(args.out);
    const std::vector<std::string> used = UsedTimes(first / "intervals.csv");
    ASSERT_GE(used.size(), 10u);
    const std::set<std::string> times = LogTimes(args.log);
    for (const std::string& row : used) {
      EXPECT_TRUE(times.contains(row.substr(0, row.find(',')))) << row;
      EXPECT_TRUE(times.contains(row.substr(row.find(',') + 1))) << row;
    }
    args.intervals_csv = (first / "intervals.csv").string();
    args.out = (first.string() + "_again");
    ASSERT_EQ(CalibrateCommand(args), kExitOk);
    const json a = ReadJson(first / "calibration.json");
    const json b = ReadJson(fs::path(args.out) / "calibration.json");
    EXPECT_EQ(b.at("intervals_used"), a.at("intervals_used"));
    EXPECT_EQ(b.at("parameters"), a.at("parameters"));
    EXPECT_EQ(UsedTimes(fs::path(args.out) / "intervals.csv"), used);
  }
}

// A row of calibrate's intervals.csv set to used = false is left out; an interval that
// the log does not hold is refused at its line of the intervals' file, naming the log.
TEST(CalibrateCommand, GivenIntervalsAreNamedAtTheirOwnFileAndLine) {
  const TempDir dir = FreshTempDir("calibrate_intervals_named");
  const CalibrateArgs args = CountsArgs(
      WriteSimulatedLog(dir / "log", ExampleStudy("log_handheld.yaml", kShortHandheld)),
      dir / "cal");
  ASSERT_EQ(CalibrateCommand(args), kExitOk);
  const std::vector<std::string> lines = Lines(ReadFile(dir / "cal" / "intervals.csv"));
  std::string edited = lines[0] + "\n";
  bool dropped = false;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    std::string line = lines[k];
    const std::size_t used = line.find(",true,");
    if (!dropped && used != std::string::npos) {
      line.replace(used, 6, ",false,");
      dropped = true;
    }
    edited += line + "\n";
  }
  WriteFileAtomically(dir / "fewer.csv", edited);
  CalibrateArgs fewer = args;
  fewer.intervals_csv = (dir / "fewer.csv").string();
  fewer.out = (dir / "fewer").string();
  ASSERT_EQ(CalibrateCommand(fewer), kExitOk);
  EXPECT_EQ(
      ReadJson(dir / "fewer" / "calibration.json").at("intervals_used").get<int>(),
      ReadJson(dir / "cal" / "calibration.json").at("intervals_used").get<int>() - 1);
  // The log's time: [t_0, about 35 + 20 * (4 + 2) s]; its first samples are 10 ms apart.
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"t_start_s,t_end_s\n1,2\n5,9000\n", ":3: the interval [5, 9000] s is not within"},
      {"# by hand\n-1,2\n", ":2: the interval [-1, 2] s is not within"},
      {"1,2\n3,4\n\n5,5.001\n", ":4: the interval [5, 5.001] s holds"},
      {lines[0] + "\n0,static,-5,1,3,1,2,3,0.1,0.1,0.1,true,,,\n",
       ":2: the interval [-5, 1] s is not within"}};
  for (std::size_t k = 0; k < bad.size(); ++k) {
    const fs::path file = dir / ("bad" + std::to_string(k) + ".csv");
    WriteFileAtomically(file, bad[k].first);
    CalibrateArgs wrong = args;
    wrong.intervals_csv = file.string();
    wrong.out = (dir / "wrong").string();
    SCOPED_TRACE(bad[k].first);
    ExpectConfigError(wrong, {file.string() + bad[k].second, "the log " + args.log});
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
