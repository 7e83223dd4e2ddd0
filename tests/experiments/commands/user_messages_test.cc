// SPDX-License-Identifier: BSD-3-Clause
// What a user's mistake prints: the mpcal binary run on bad flags and bad studies of
// each command exits 2 with a message naming the flag or key and its value, and no
// message shows an internal name (a function or type such as MakeRandomKey, a
// member such as LogOptions.positions or IntegrationData.poses).
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "tests/experiments/commands/mpcal_binary.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

const std::string kConfigs = std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/";

// The first internal name in `message`: a word of two capitalised humps or more
// (MakeRandomKey, LogOptions) or a capitalised word with a member (Design.samples);
// "" when there is none. "README.md", "MPM", "SF" and "Cramer-Rao" are no such names.
std::string InternalName(const std::string& message) {
  static const std::regex name(
      R"(\b([A-Z][a-z0-9]+[A-Z][A-Za-z0-9]*|[A-Z][a-z0-9]+\.[a-z_]+)\b)");
  std::smatch match;
  return std::regex_search(message, match, name) ? match.str(0) : "";
}

TEST(UserMessages, TheInternalNameCheckFindsWhatItLooksFor) {
  EXPECT_EQ(InternalName("MakeRandomKey: seed 18446744073709551615"), "MakeRandomKey");
  EXPECT_EQ(InternalName("a: LogOptions.positions = 40 positions"), "LogOptions");
  EXPECT_EQ(InternalName("Design.samples has 3"), "Design.samples");
  EXPECT_EQ(InternalName("see README.md: MPM, SF_x and the Cramer-Rao bound"), "");
}

struct Case {
  std::vector<std::string> args;
  std::vector<std::string> parts;  // each in the message
};

TEST(UserMessages, BadFlagsAndStudiesExit2NamingTheFlagOrKey) {
  const TempDir dir = FreshTempDir("user_messages");
  fs::create_directories(dir);
  const std::string out = (dir / "out").string(), log = (dir / "log.csv").string();
  const std::string table1 = kConfigs + "table1.yaml", drift = kConfigs + "drift.yaml";
  const std::string handheld = kConfigs + "log_handheld.yaml";
  const std::string integration = kConfigs + "turntable_or_not.yaml";
  const std::string example = kConfigs + "example.yaml";
  const auto integer = [](const std::string& value, const std::string& range) {
    return "'" + value + "' must be an integer in " + range;
  };
  const std::vector<Case> cases = {
      // Integer flags: a fraction, hex, a negative, beyond the range, each command.
      {{"run", table1, "--threads", "1.5", "--out", out},
       {"--threads", integer("1.5", "[1, 1024]")}},
      {{"run", table1, "--threads", "0x10", "--out", out},
       {"--threads", "'0x10' is hex", "an integer in [1, 1024]"}},
      {{"run", table1, "--block-size", "2.5", "--out", out},
       {"--block-size", integer("2.5", "[1, 65536]")}},
      {{"run", table1, "--trials", "1.5", "--out", out},
       {"--trials 1.5", "must be an integer in [1, 4294967296]"}},
      {{"run", table1, "--trials", "0x10", "--out", out}, {"--trials 0x10", "is hex"}},
      {{"run", table1, "--seed", "-1", "--out", out},
       {"--seed -1", "must be an integer in [0, 4294967295]"}},
      {{"calibrate", table1, "--sensor", "accelerometer", "--trials", "1.5", "--out",
        out},
       {"--trials", integer("1.5", "[0, 10000000]")}},
      {{"calibrate", table1, "--sensor", "accelerometer", "--threads", "-2", "--out",
        out},
       {"--threads", integer("-2", "[1, 1024]")}},
      {{"allan", table1, "--samples", "1.5", "--out", out},
       {"--samples", integer("1.5", "[16, 1073741824]")}},
      {{"allan", table1, "--seed", "-1", "--out", out},
       {"--seed", integer("-1", "[0, 4294967295]")}},
      {{"allan", table1, "--seed", "4294967296", "--out", out},
       {"--seed", integer("4294967296", "[0, 4294967295]")}},
      {{"design", "--positions", "1.5"}, {"--positions", integer("1.5", "[1, 100000]")}},
      {{"design", "--positions", "9", "--starts", "1e30"},
       {"--starts", integer("1e30", "[1, 100000]")}},
      {{"design", "--positions", "9", "--seed", "-1"},
       {"--seed", integer("-1", "[0, 4294967295]")}},
      {{"order", drift, "--passes", "2.5"}, {"--passes", integer("2.5", "[1, 1000]")}},
      {{"order", drift, "--random-orders", "-3"},
       {"--random-orders", integer("-3", "[0, 100000]")}},
      {{"order", drift, "--seed", "18446744073709551616"},
       {"--seed", integer("18446744073709551616", "[0, 4294967295]")}},
      {{"simulate-log", handheld, "--seed", "-1", "--out", log},
       {"--seed", integer("-1", "[0, 4294967295]")}},
      {{"simulate-log", handheld, "--seed", "1.5", "--out", log},
       {"--seed", integer("1.5", "[0, 4294967295]")}},
      // A gyroscope without a turntable: the rate, and the way out by --sensor imu.
      {{"calibrate", table1, "--sensor", "gyroscope", "--units", "dps", "--out", out},
       {"--sensor gyroscope with mmpm needs --turntable-rate-dps",
        "without a turntable, is calibrated by --sensor imu"}},
      {{"calibrate", table1, "--sensor", "gyroscope", "--units", "counts",
        "--nominal-scale", "100", "--nominal-unit", "dps", "--out", out},
       {"needs --turntable-rate-dps", "--sensor imu", "rotations between"}},
      // The gyroscope stream's offset: a word or seconds within 0.25 s, for an imu.
      {{"calibrate", table1, "--sensor", "imu", "--units", "counts",
        "--gyro-nominal-scale", "100", "--gyro-time-offset", "later", "--out", out},
       {"--gyro-time-offset 'later'", "estimate, none, or the gyroscope stream's delay"}},
      {{"calibrate", table1, "--sensor", "imu", "--units", "counts",
        "--gyro-nominal-scale", "100", "--gyro-time-offset", "0.3", "--out", out},
       {"--gyro-time-offset '0.3'", "within +-0.25"}},
      {{"simulate-log", handheld, "--set", "log.gyroscope_late_s=2", "--out", log},
       {"key 'log.gyroscope_late_s'", "must be in [-1, 1] s"}},
      // A log the study's keys do not allow: the key, not the log's member.
      {{"simulate-log", handheld, "--set", "log.motion_s=0.001", "--out", log},
       {"key 'log.motion_s': value '0.001'", "must round to at least one sample"}},
      {{"simulate-log", handheld, "--set", "log.initial_static_s=1e9", "--out", log},
       {"key 'log.initial_static_s'"}},
      {{"simulate-log", handheld, "--set", "samples_per_position=2000000000", "--out",
        log},
       {}},
      // The mounting rotation: estimated by mspm only; simulated by simulate-log only;
      // a section list of the six faces only.
      {{"calibrate", table1, "--sensor", "accelerometer", "--method", "mpm", "--units",
        "mps2", "--mounting-rotation", "estimate", "--out", out},
       {"--mounting-rotation estimate is for --method mspm", "not observable"}},
      {{"calibrate", table1, "--sensor", "accelerometer", "--method", "spm", "--units",
        "mps2", "--mounting-rotation", "estimate", "--out", out},
       {"--mounting-rotation estimate is for --method mspm", "second order"}},
      {{"calibrate", table1, "--sensor", "imu", "--units", "counts",
        "--mounting-rotation", "estimate", "--out", out},
       {"--mounting-rotation estimate is for --method mspm"}},
      {{"calibrate", table1, "--method", "mspm", "--mounting-rotation", "fixture",
        "--out", out},
       {"--mounting-rotation", "fixture"}},
      {{"run", example, "--set", "accelerometer.mounting_rotation_deg=[0.8,0,0]", "--out",
        out},
       {"accelerometer.mounting_rotation_deg", "only simulate-log"}},
      {{"crlb", example, "--set", "accelerometer.mounting_rotation_deg=[0.8,0,0]"},
       {"accelerometer.mounting_rotation_deg", "only simulate-log"}},
      {{"crlb", example, "--set", "accelerometer.mounting_rotation_deg=[0,12,0]"},
       {"key 'accelerometer.mounting_rotation_deg[1]'", "(-10, 10) deg"}},
      {{"simulate-log", handheld, "--sections", (dir / "s.json").string(), "--out", log},
       {"simulate-log --sections", "position 0", "not one of the six faces"}},
      {{"simulate-log", handheld, "--set",
        "positions=[[1,0,0],[1,0,0],[0,1,0],[0,-1,0],[0,0,1],[0,0,-1]]", "--sections",
        (dir / "s.json").string(), "--out", log},
       {"simulate-log --sections", "the face x_p twice"}},
      // --sections over the log or its truth, spelt as given or otherwise.
      {{"simulate-log", handheld, "--set", "positions=six", "--sections", log, "--out",
        log},
       {"--sections '" + log + "' is the file", "this command writes too"}},
      {{"simulate-log", handheld, "--set", "positions=six", "--sections",
        (dir / "out" / ".." / "log.truth.json").string(), "--out", log},
       {"is the file '" + (dir / "log.truth.json").string() + "'"}},
      // The gyroscope by integration: poses that cannot determine it, a bad log.
      {{"crlb", integration, "--set", "positions=six"},
       {"study 'turntable_or_not': key 'positions': value 'six' (6 directions)",
        "do not determine its"}},
      {{"run", integration, "--set", "positions=[[0,0,1],[0,0,-1]]", "--out", out},
       {"key 'positions'", "(2 directions)"}},
      {{"crlb", integration, "--set", "log.motion_s=0.001"},
       {"study 'turntable_or_not': key 'log.motion_s': value '0.001'"}},
      {{"run", integration, "--set", "log.initial_static_s=1e9", "--out", out},
       {"key 'log.initial_static_s'"}},
      // The gyroscope by known angles: no turns, poses without the fixture's axes,
      // in crlb and in run.
      {{"crlb", integration, "--set", "gyroscope.method=known_angle"},
       {"key 'log.known_angle_turn_deg'", "gyroscope.method: known_angle"}},
      {{"run", integration, "--set", "gyroscope.method=known_angle", "--out", out},
       {"key 'log.known_angle_turn_deg'"}},
      {{"crlb", integration, "--set", "gyroscope.method=known_angle", "--set",
        "log.known_angle_turn_deg=360"},
       {"study 'turntable_or_not': key 'positions': value 'fibonacci:36'"}},
      {{"run", integration, "--set", "gyroscope.method=known_angle", "--set",
        "log.known_angle_turn_deg=360", "--set", "positions=[[1,0,0],[0,1,0]]", "--out",
        out},
       {"key 'positions'"}},
      {{"crlb", integration, "--set", "gyroscope.method=known_angle", "--set",
        "log.known_angle_turn_deg=360", "--set", "positions=six", "--set",
        "noise_generation=aggregate"},
       {"key 'gyroscope.method': value 'known_angle'", "noise_generation: raw"}},
      // Sections documented as non-empty.
      {{"crlb", example, "--set", "accelerometer.population_sd={}"},
       {"key 'accelerometer.population_sd': the section is empty"}},
      {{"run", example, "--set", "gyroscope.spec={}", "--out", out},
       {"key 'gyroscope.spec': the section is empty"}},
  };
  for (const Case& c : cases) {
    std::string line;
    for (const std::string& a : c.args) line += " " + a;
    SCOPED_TRACE(line);
    const MpcalOutcome o = RunMpcalBinary(c.args);
    EXPECT_EQ(o.status, 2) << o.error;
    EXPECT_FALSE(o.error.empty());
    for (const std::string& part : c.parts) {
      EXPECT_NE(o.error.find(part), std::string::npos) << part << " in: " << o.error;
    }
    EXPECT_EQ(InternalName(o.error), "") << o.error;
    EXPECT_FALSE(fs::exists(out)) << o.error;
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
