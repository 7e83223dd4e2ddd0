// SPDX-License-Identifier: BSD-3-Clause
// `mpcal plan` as a user runs it: its files read back as the study and positions it
// chose, its exit status for bad targets and flags (2) and for targets out of reach
// (1, naming each), and the folder rules of every command with --out.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "estimators/base/units.h"
#include "experiments/config/study_yaml.h"
#include "experiments/studies/study_bound.h"
#include "sim/position_set.h"
#include "tests/experiments/commands/mpcal_binary.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

const std::string kTable1 =
    std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/table1.yaml";

std::vector<std::string> PlanArgs(std::vector<std::string> more) {
  std::vector<std::string> args = {"plan", kTable1, "--trials", "20"};
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

TEST(PlanCommand, WritesAProcedureAStudyAndItsPositions) {
  const TempDir dir = FreshTempDir("plan_out");
  const MpcalOutcome o =
      RunMpcalBinary(PlanArgs({"--target", "accelerometer.nonorthogonality<=0.01deg",
                               "--target", "gyroscope.bias.z<=0.02dps", "--max-tilt-deg",
                               "135", "--remount-s", "5", "--out", dir.path().string()}));
  ASSERT_EQ(o.status, 0) << o.error;
  const StudyConfig study = LoadStudyConfig((dir.path() / "plan.yaml").string());
  EXPECT_EQ(study.trials, 20);
  EXPECT_EQ(study.transition_s, 5.0);
  EXPECT_FALSE(StudyCrlbRows(study).empty());
  const sim::PositionSet positions =
      sim::ReadPositionSetCsv((dir.path() / "positions.csv").string());
  ASSERT_EQ(positions.directions.size(), study.positions.directions.size());
  for (std::size_t k = 0; k < positions.directions.size(); ++k) {
    EXPECT_EQ(positions.directions[k], study.positions.directions[k]) << k;
  }
  const std::string md = ReadFile(dir.path() / "plan.md");
  for (const char* part : {"roll [deg]", "pitch [deg]", "Turntable: 30 deg/s",
                           "nearest-neighbour order", "Total time on the rig"}) {
    EXPECT_NE(md.find(part), std::string::npos) << part;
  }
  EXPECT_NE(ReadFile(dir.path() / "manifest.json").find("plan.md"), std::string::npos);
}

// --max-rate-dps: plan.yaml turns the table at the fastest rate allowed, in the
// study's sense and with the senses chosen, and plan.md says so.
TEST(PlanCommand, TurnsTheTableAtTheFastestRateAllowed) {
  const TempDir dir = FreshTempDir("plan_rate");
  const MpcalOutcome o = RunMpcalBinary(
      PlanArgs({"--target", "gyroscope.scale_factor<=300ppm", "--max-rate-dps", "60",
                "--reverse-s", "5", "--out", dir.path().string()}));
  ASSERT_EQ(o.status, 0) << o.error;
  const StudyConfig study = LoadStudyConfig((dir.path() / "plan.yaml").string());
  const SensorStudyConfig* gyro = FindSensor(study, sim::SensorKind::kGyroscope);
  ASSERT_NE(gyro, nullptr);
  EXPECT_DOUBLE_EQ(gyro->reference, DegToRad(60.0));
  const std::string md = ReadFile(dir.path() / "plan.md");
  EXPECT_NE(md.find("Turntable: 60 deg/s, the fastest within --max-rate-dps 60"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find(gyro->rig.both_directions ? "both senses at every position"
                                              : "counter-clockwise at every position"),
            std::string::npos)
      << md;
}

// --rig handheld with a gyroscope target, on the handheld IMU's study: the gyroscope
// by integration; plan.yaml an integration study that crlb and run accept (the
// check's default 100 trials for it) with --transition-s as its moves, plan.md the
// poses by hand with the first rest and the moves. Within 200 s, for short logs.
TEST(PlanCommand, PlansTheGyroscopeByHandAsAnIntegrationStudy) {
  const std::string log_imu =
      std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/log_imu.yaml";
  const TempDir dir = FreshTempDir("plan_handheld");
  const MpcalOutcome o = RunMpcalBinary(
      {"plan", log_imu, "--rig", "handheld", "--target", "gyroscope.bias<=0.01dps",
       "--transition-s", "3", "--max-total-s", "200", "--out", dir.path().string()});
  ASSERT_EQ(o.status, 0) << o.error;
  const std::string yaml = (dir.path() / "plan.yaml").string();
  const StudyConfig study = LoadStudyConfig(yaml);
  EXPECT_EQ(study.trials, 100);
  const SensorStudyConfig* gyro = FindSensor(study, sim::SensorKind::kGyroscope);
  ASSERT_NE(gyro, nullptr);
  EXPECT_TRUE(gyro->integration);
  EXPECT_EQ(study.log.motion_s, 3.0);
  const std::string md = ReadFile(dir.path() / "plan.md");
  for (const char* part :
       {"roll [deg]", "pitch [deg]", "Start: hold the sensor still in the first pose",
        "for log.initial_static_s (45 s", "move by hand to the next pose within "}) {
    EXPECT_NE(md.find(part), std::string::npos) << part << " in: " << md;
  }
  EXPECT_EQ(md.find("Turntable:"), std::string::npos) << md;
  EXPECT_EQ(RunMpcalBinary({"crlb", yaml}).status, 0);
  const TempDir run = FreshTempDir("plan_handheld_run");
  const MpcalOutcome ran =
      RunMpcalBinary({"run", yaml, "--set", "trials=5", "--out", run.path().string()});
  EXPECT_EQ(ran.status, 0) << ran.error;
}

TEST(PlanCommand, RefusesAFileOfTheUsersOwnInItsFolder) {
  const TempDir dir = FreshTempDir("plan_own_file");
  fs::create_directories(dir.path());
  std::ofstream(dir.path() / "plan.md") << "my notes\n";
  const MpcalOutcome o = RunMpcalBinary(
      PlanArgs({"--target", "accelerometer.bias<=0.5mg", "--out", dir.path().string()}));
  EXPECT_EQ(o.status, 2) << o.error;
  EXPECT_NE(o.error.find("plan.md"), std::string::npos) << o.error;
  EXPECT_EQ(ReadFile(dir.path() / "plan.md"), "my notes\n");
}

TEST(PlanCommand, ExitsOneNamingEachTargetOutOfReach) {
  const TempDir dir = FreshTempDir("plan_unreachable");
  const MpcalOutcome o =
      RunMpcalBinary(PlanArgs({"--target", "accelerometer.bias<=0.001mg", "--target",
                               "gyroscope.bias<=0.00001dps", "--max-total-s", "600",
                               "--out", dir.path().string()}));
  EXPECT_EQ(o.status, 1) << o.error;
  for (const char* part :
       {"no plan meets the targets on --rig turntable within --max-total-s 600",
        "accelerometer.bias<=0.001mg: not met; alone, the closest any plan gets is",
        "gyroscope.bias<=0.00001dps: not met"}) {
    EXPECT_NE(o.error.find(part), std::string::npos) << part << " in: " << o.error;
  }
  EXPECT_FALSE(fs::exists(dir.path() / "plan.yaml"));
  const MpcalOutcome fixture = RunMpcalBinary(
      PlanArgs({"--target", "gyroscope.bias<=0.02dps", "--rig", "fixture"}));
  EXPECT_EQ(fixture.status, 1) << fixture.error;
  EXPECT_NE(fixture.error.find("no method of --rig fixture calibrates the gyroscope"),
            std::string::npos)
      << fixture.error;
}

TEST(PlanCommand, RefusesBadTargetsAndFlagsWithExitTwo) {
  struct Case {
    std::vector<std::string> args;
    std::string part;
  };
  const std::vector<Case> cases = {
      {PlanArgs({"--target", "accelerometer.bais<=0.5mg"}),
       "did you mean 'accelerometer.bias'"},
      {PlanArgs({"--target", "gyroscope.bias<=5"}), "no unit: gyroscope.bias takes dps"},
      {PlanArgs({"--target", "accelerometer.bias=0.5mg"}), "no '<='"},
      {PlanArgs({"--target", "accelerometer.bias<=0.5dps"}), "not a number with a unit"},
      {PlanArgs({"--target", "accelerometer.bias<=0.5mg", "--rig", "turntabel"}),
       "turntabel"},
      {PlanArgs({"--target", "accelerometer.bias<=0.5mg", "--max-tilt-deg", "0"}),
       "--max-tilt-deg"},
      {PlanArgs({"--target", "accelerometer.bias<=0.5mg", "--remount-s", "-1"}),
       "--remount-s"},
      {PlanArgs({"--target", "accelerometer.bias<=0.5mg", "--transition-s", "-1"}),
       "--transition-s"},
      {PlanArgs({"--target", "accelerometer.bias<=0.5mg", "--transition-s", "1s"}),
       "--transition-s"},
      {PlanArgs({"--target", "gyroscope.bias<=0.01dps", "--rig", "handheld",
                 "--transition-s", "0"}),
       "--transition-s 0 must be > 0 on --rig handheld"},
      {PlanArgs({"--target", "gyroscope.bias<=0.01dps", "--rig", "handheld", "--set",
                 "gyroscope.population_sd.bias_dps=[0.1,0.1,0.1]"}),
       "gyroscope.population_sd"},
      {PlanArgs({"--target", "accelerometer.bias<=0.5mg", "--yield", "100"}),
       "--yield 100 must be in (0, 100) %"},
      {PlanArgs({"--target", "accelerometer.bias<=0.5mg", "--yield", "0"}),
       "--yield 0 must be in (0, 100) %"},
      {PlanArgs({"--target", "accelerometer.bias<=0.5mg", "--yield", "101"}), "--yield"},
      {PlanArgs({"--target", "accelerometer.bias<=0.5mg", "--yield", "95%"}), "--yield"},
      {PlanArgs({"--target", "gyroscope.bias<=0.02dps", "--max-rate-dps", "0"}),
       "--max-rate-dps"},
      {PlanArgs({"--target", "gyroscope.bias<=0.02dps", "--max-rate-dps", "-30"}),
       "--max-rate-dps"},
      {PlanArgs({"--target", "gyroscope.bias<=0.02dps", "--max-rate-dps", "60dps"}),
       "--max-rate-dps"},
      {PlanArgs({"--target", "gyroscope.bias<=0.02dps", "--max-rate-dps", "200000"}),
       "--max-rate-dps"},
      {PlanArgs({"--target", "gyroscope.bias<=0.02dps", "--reverse-s", "-1"}),
       "--reverse-s"},
      {PlanArgs({"--target", "gyroscope.bias<=0.02dps", "--max-rate-dps", "60", "--set",
                 "log.gyroscope_full_scale_dps=0.01"}),
       "the gyroscope's bias reaches log.gyroscope_full_scale_dps 0.01"},
      {PlanArgs({}), "--target"},
      {PlanArgs({"--taget", "accelerometer.bias<=0.5mg"}), "did you mean '--target'"},
  };
  for (const Case& c : cases) {
    const MpcalOutcome o = RunMpcalBinary(c.args);
    EXPECT_EQ(o.status, 2) << c.part << ": " << o.error;
    EXPECT_NE(o.error.find(c.part), std::string::npos) << c.part << " in: " << o.error;
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
