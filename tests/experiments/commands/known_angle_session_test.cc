// SPDX-License-Identifier: BSD-3-Clause
// A six-face session with turns of known angle [Ferraris1995], as a lab records it
// (log_imu.yaml's sensors: raw counts, the hand's wobble and twist between the faces,
// +-10 % jitter, 35 s static first), the IMU held 1.97 deg rotated in its fixture, a
// full turn of 4 s about each fixture axis, and simulate-log's section list with
// x_rot, y_rot, z_rot. `calibrate --sensor imu --method mspm` with the list takes the
// gyroscope by known angles (automatically: the list has turns); without a list,
// `--gyro-method known-angle` finds the turns between the rests, both senses too.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "estimators/base/units.h"
#include "estimators/model/so3.h"
#include "experiments/calibration/log_calibration.h"
#include "experiments/commands/calibrate_command.h"
#include "experiments/commands/simulate_log_command.h"
#include "tests/experiments/calibration/simulated_calibration.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

StudyConfig TurnSession(const std::vector<std::string>& more = {}) {
  std::vector<std::string> overrides = {
      "positions=six", "samples_per_position=400", "log.initial_static_s=35",
      "accelerometer.mounting_rotation_deg=[1.2,-1.0,1.2]",
      "log.known_angle_turn_deg=360"};
  overrides.insert(overrides.end(), more.begin(), more.end());
  return ExampleStudy("log_imu.yaml", overrides);
}

struct Session {
  fs::path log, sections;
  json truth;
};

Session WriteSession(const fs::path& dir, const StudyConfig& study, bool sections) {
  const SimulatedLogFiles files =
      SimulateLog(study, "turns.yaml", study.seed, "made by: a test");
  fs::create_directories(dir);
  WriteFileAtomically(dir / "session.csv", files.log);
  if (sections) {
    WriteFileAtomically(dir / "sections.json",
                        RestSectionsJson(study, "turns.yaml", study.seed));
  }
  return {dir / "session.csv", dir / "sections.json", json::parse(files.truth_json)};
}

CalibrateArgs ImuArgs(const Session& s, const fs::path& out) {
  CalibrateArgs a;
  a.log = s.log.string();
  a.request.sensor = CalibrationSensor::kImu;
  a.units = LogUnit::kCounts;
  a.nominal_scale = {300.0};
  a.gyro_nominal_scale = {100.0};
  a.out = out.string();
  a.trials = 0;
  a.command_line = "mpcal calibrate " + a.log;
  return a;
}

CalibrateArgs SectionArgs(const Session& s, const fs::path& out) {
  CalibrateArgs a = ImuArgs(s, out);
  a.request.method = CalibrationMethod::kMspm;
  a.request.mounting = estimators::MountingRotation::kEstimate;
  a.intervals_csv = s.sections.string();
  return a;
}

// The gyroscope's truth in the fixture's frame: T, b and rho' = log(exp(phi)
// exp(rho)) (calibration_coverage_test.cc).
estimators::GyroParamVector FixtureTruth(const json& truth) {
  estimators::GyroParamVector t = TrueGyroParameters(truth);
  Eigen::Vector3d phi, rho;
  for (int a = 0; a < 3; ++a) {
    phi[a] =
        truth["accelerometer"]["mounting_rotation_deg"][a].get<double>() * kRadPerDeg;
    rho[a] = truth["gyroscope"]["frame_rotation_deg"][a].get<double>() * kRadPerDeg;
  }
  t.tail<3>() = estimators::RotationLog(estimators::RotationExp(phi) *
                                        estimators::RotationExp(rho)) *
                kDegPerRad;
  return t;
}

// Each of the twelve within 5 reported sd of the truth (a 6e-7 chance each when the
// sd is right), which a scale off by the trapezoid's error would not move.
void ExpectNearTruth(const json& gyro, const json& truth) {
  const ReportedGyroCalibration r = ReadReportedGyroscope(gyro);
  const estimators::GyroParamVector t = FixtureTruth(truth);
  for (int j = 0; j < estimators::kNumGyroParams; ++j) {
    EXPECT_NEAR(r.parameters[j], t[j], 5.0 * r.standard_deviation[j])
        << estimators::GyroParamName(j);
  }
}

TEST(KnownAngleSession, TheSectionListsTurnsCalibrateTheGyroscope) {
  const TempDir dir = FreshTempDir("known_angle_sections");
  const Session s = WriteSession(dir.path(), TurnSession(), true);
  ASSERT_EQ(CalibrateCommand(SectionArgs(s, dir / "cal")), kExitOk);
  const json cal = json::parse(ReadFile(dir / "cal/calibration.json"));
  const json& gyro = cal.at("gyroscope");
  EXPECT_EQ(gyro.at("method"), "known_angle");
  EXPECT_EQ(gyro.at("frame"), "fixture");
  EXPECT_EQ(gyro.at("correction").at("frame"), "fixture");
  EXPECT_EQ(gyro.at("segments_from"), "given (--intervals)");
  ASSERT_EQ(gyro.at("segments").size(), 3u);
  const char* names[] = {"x_rot", "y_rot", "z_rot"};
  for (int k = 0; k < 3; ++k) {
    const json& seg = gyro.at("segments")[k];
    EXPECT_EQ(seg.at("name"), names[k]);
    EXPECT_EQ(seg.at("axis"), std::string(1, "xyz"[k]));
    EXPECT_DOUBLE_EQ(std::abs(seg.at("angle_deg").get<double>()), 360.0);
  }
  EXPECT_EQ(gyro.at("residuals"), 27);
  // sigma0^2 ~ chi^2_15 / 15: between 0.3 and 2 but for a 1e-3 chance.
  EXPECT_GT(gyro.at("sigma0").get<double>(), std::sqrt(0.3));
  EXPECT_LT(gyro.at("sigma0").get<double>(), std::sqrt(2.0));
  ExpectNearTruth(gyro, s.truth);
  const std::string notes = cal.at("accelerometer").at("log_notes").dump();
  EXPECT_NE(notes.find("as the gyroscope's turns of known angle"), std::string::npos)
      << notes;
  const std::string report = ReadFile(dir / "cal/report.md");
  EXPECT_NE(report.find("Gyroscope: by turns of known angle"), std::string::npos);
}

// No section list: the turns are found between the gyroscope's rests, each sense a
// turn of its own (the accelerometer, by MSPM on its six detected faces, cannot see
// them: gravity stays put); the twelve are recovered as with the list.
TEST(KnownAngleSession, TurnsAreFoundBetweenTheRestsInBothSenses) {
  for (const bool both : {false, true}) {
    const TempDir dir = FreshTempDir(both ? "known_angle_found2" : "known_angle_found");
    const StudyConfig study = TurnSession(
        {std::string("log.known_angle_both_senses=") + (both ? "true" : "false")});
    const Session s = WriteSession(dir.path(), study, false);
    WriteFileAtomically(dir / "six.csv",
                        "x,y,z\n1,0,0\n-1,0,0\n0,1,0\n0,-1,0\n0,0,1\n0,0,-1\n");
    CalibrateArgs a = ImuArgs(s, dir / "cal");
    a.request.method = CalibrationMethod::kMspm;
    a.request.mounting = estimators::MountingRotation::kEstimate;
    a.positions_csv = (dir / "six.csv").string();
    a.request.gyro_method = GyroMethod::kKnownAngle;
    ASSERT_EQ(CalibrateCommand(a), kExitOk) << "both " << both;
    const json gyro = json::parse(ReadFile(dir / "cal/calibration.json")).at("gyroscope");
    EXPECT_EQ(gyro.at("segments_from"), "found between the static intervals");
    const json& segments = gyro.at("segments");
    ASSERT_EQ(segments.size(), both ? 6u : 3u);
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const double sense = both && k % 2 == 1 ? -1.0 : 1.0;
      EXPECT_EQ(segments[k].at("axis"), std::string(1, "xyz"[both ? k / 2 : k]));
      EXPECT_DOUBLE_EQ(segments[k].at("angle_deg").get<double>(), sense * 360.0);
    }
    ExpectNearTruth(gyro, s.truth);
  }
}

void ExpectConfigError(const CalibrateArgs& a, const std::string& text) {
  try {
    CalibrateCommand(a);
    ADD_FAILURE() << "accepted; expected: " << text;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

// The rules of the known angles, each naming its flag.
TEST(KnownAngleSession, TheMethodsFlagsAreChecked) {
  const TempDir dir = FreshTempDir("known_angle_flags");
  const Session s = WriteSession(dir.path(), TurnSession(), true);
  CalibrateArgs bias = SectionArgs(s, dir / "cal");
  bias.request.gyro_bias = estimators::GyroBiasSource::kInitialRest;
  ExpectConfigError(bias, "--gyro-bias is the integration method's");
  CalibrateArgs integration = SectionArgs(s, dir / "cal");
  integration.request.gyro_method = GyroMethod::kIntegration;
  ExpectConfigError(integration, "--gyro-method known-angle");
  CalibrateArgs angle = ImuArgs(s, dir / "cal");
  angle.rotation_angle_deg = 180.0;
  ExpectConfigError(angle, "--rotation-angle-deg");
  CalibrateArgs one = ImuArgs(s, dir / "cal");
  one.request.sensor = CalibrationSensor::kAccelerometer;
  one.gyro_nominal_scale.clear();
  one.request.gyro_method = GyroMethod::kKnownAngle;
  ExpectConfigError(one, "are for --sensor imu");
}

// A log without turns: the axes without one are named (exit 1, nothing written);
// a section list whose rotations are named the other way round names the section
// and the axis it turned about (exit 2).
TEST(KnownAngleSession, MissingOrWrongTurnsAreNamed) {
  const TempDir dir = FreshTempDir("known_angle_missing");
  const Session s = WriteSession(
      dir.path(),
      ExampleStudy("log_imu.yaml", {"positions=six", "samples_per_position=400",
                                    "log.initial_static_s=35"}),
      false);
  WriteFileAtomically(dir / "six.csv",
                      "x,y,z\n1,0,0\n-1,0,0\n0,1,0\n0,-1,0\n0,0,1\n0,0,-1\n");
  CalibrateArgs a = ImuArgs(s, dir / "cal");
  a.request.method = CalibrationMethod::kMspm;
  a.positions_csv = (dir / "six.csv").string();
  a.request.gyro_method = GyroMethod::kKnownAngle;
  try {
    CalibrateCommand(a);
    ADD_FAILURE() << "calibrated without turns";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("about the fixture's x, y, z axis (none found"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "cal/calibration.json"));
  const Session turns = WriteSession(dir / "turns", TurnSession(), true);
  std::string list = ReadFile(turns.sections);
  for (const auto& [from, to] :
       {std::pair{"\"x_rot\"", "\"TMP\""}, std::pair{"\"y_rot\"", "\"x_rot\""},
        std::pair{"\"TMP\"", "\"y_rot\""}}) {
    list.replace(list.find(from), std::string(from).size(), to);
  }
  WriteFileAtomically(turns.sections, list);
  ExpectConfigError(SectionArgs(turns, dir / "cal"),
                    "section 'y_rot' of --intervals: the gyroscope turned most about x");
}

// simulate-log names the study's key for turns it cannot make: no face along an
// axis (positions), a turn shorter than a sample.
TEST(KnownAngleSession, SimulateLogNamesTheKeyOfATurnItCannotMake) {
  const auto expect = [](const StudyConfig& study, const std::string& text) {
    try {
      SimulateLog(study, "turns.yaml", 1, "made by: a test");
      ADD_FAILURE() << "simulated; expected: " << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  expect(ExampleStudy("log_imu.yaml",
                      {"positions=fibonacci:8", "log.known_angle_turn_deg=360"}),
         "key 'positions': value 'fibonacci:8': needs a position along the fixture's x");
  expect(
      TurnSession({"log.known_angle_turn_s=0.001"}),
      "key 'log.known_angle_turn_s': value '0.001': must round to at least one sample");
}

// A study whose gyroscope takes its own log (method: known_angle, integration) is
// simulated as its trials are: the dwells at rest, not on the turntable its kNorm
// method would otherwise put them on; the known-angle study with its three turns.
TEST(KnownAngleSession, SimulateLogKeepsAGyroscopeFromItsOwnLogAtRest) {
  const auto kinds = [](const StudyConfig& study) {
    std::map<std::string, int> count;
    const json truth =
        json::parse(SimulateLog(study, "turns.yaml", 1, "made by: a test").truth_json);
    for (const json& segment : truth.at("segments")) ++count[segment.at("kind")];
    return count;
  };
  std::map<std::string, int> known_angle =
      kinds(ExampleStudy("turntable_or_not.yaml",
                         {"gyroscope.method=known_angle", "accelerometer.method=mspm",
                          "positions=six", "samples_per_position=100",
                          "log.initial_static_s=5", "log.known_angle_turn_deg=360"}));
  EXPECT_EQ(known_angle["turn"], 3);
  EXPECT_EQ(known_angle["rotating"], 0);
  EXPECT_EQ(known_angle["static"], 10);  // the initial rest, 6 faces, 3 after turns
  std::map<std::string, int> integration = kinds(ExampleStudy(
      "turntable_or_not.yaml",
      {"positions=fibonacci:12", "samples_per_position=100", "log.initial_static_s=5"}));
  EXPECT_EQ(integration["rotating"], 0);
  EXPECT_EQ(integration["static"], 13);  // the initial rest and 12 dwells
}

}  // namespace
}  // namespace mpcal::experiments::testing
