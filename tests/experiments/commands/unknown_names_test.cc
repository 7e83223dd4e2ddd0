// SPDX-License-Identifier: BSD-3-Clause
// A mistyped command or flag: the mpcal binary names the word it does not know and
// the nearest one it has (the study file's suggestion), exit 2, for every command;
// a word near nothing points to the command's --help.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/experiments/commands/mpcal_binary.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

const std::string kTable1 =
    std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/table1.yaml";

struct Case {
  std::vector<std::string> args;
  std::string message;  // the whole line after "mpcal: error: "
};

void ExpectEach(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    const MpcalOutcome outcome = RunMpcalBinary(c.args);
    SCOPED_TRACE(c.args.front() + (c.args.size() > 1 ? " " + c.args[1] : ""));
    EXPECT_EQ(outcome.status, 2) << outcome.error;
    EXPECT_EQ(outcome.error, "mpcal: error: " + c.message + "\n");
  }
}

TEST(UnknownNames, ACommandNamesTheNearestCommand) {
  ExpectEach({
      {{"calibrat", "log.csv"}, "unknown command 'calibrat'; did you mean 'calibrate'?"},
      {{"desing"}, "unknown command 'desing'; did you mean 'design'?"},
      {{"simulate_log", "s.yaml"},
       "unknown command 'simulate_log'; did you mean 'simulate-log'?"},
      {{"fit-tables"}, "unknown command 'fit-tables'; did you mean 'fit-table'?"},
      {{"Run", kTable1}, "unknown command 'Run'; did you mean 'run'?"},
  });
}

TEST(UnknownNames, AWordNearNoCommandListsThem) {
  const MpcalOutcome outcome = RunMpcalBinary({"frobnicate"});
  EXPECT_EQ(outcome.status, 2);
  EXPECT_NE(outcome.error.find("unknown command 'frobnicate'; expected one of: "),
            std::string::npos)
      << outcome.error;
  for (const char* command : {"run", "crlb", "calibrate", "apply", "simulate-log"}) {
    EXPECT_NE(outcome.error.find(command), std::string::npos) << command;
  }
}

TEST(UnknownNames, AFlagNamesTheNearestFlagOfItsCommand) {
  ExpectEach({
      {{"calibrate", "log.csv", "--sensor", "accelerometer", "--unit", "counts", "--out",
        "cal"},
       "unknown flag '--unit' of mpcal calibrate; did you mean '--units'?"},
      {{"calibrate", "log.csv", "--unit=counts"},
       "unknown flag '--unit' of mpcal calibrate; did you mean '--units'?"},
      {{"calibrate", "log.csv", "--nominal-scal", "300"},
       "unknown flag '--nominal-scal' of mpcal calibrate; did you mean "
       "'--nominal-scale'?"},
      {{"run", kTable1, "--trial", "10", "--out", "t"},
       "unknown flag '--trial' of mpcal run; did you mean '--trials'?"},
      {{"crlb", kTable1, "--outt", "c"},
       "unknown flag '--outt' of mpcal crlb; did you mean '--out'?"},
      {{"design", "--max-tilt", "90"},
       "unknown flag '--max-tilt' of mpcal design; did you mean '--max-tilt-deg'?"},
      {{"calibrate", "log.csv", "--init-static", "40"},
       "unknown flag '--init-static' of mpcal calibrate; did you mean "
       "'--init-static-s'?"},
      {{"apply", "cal.json", "log.csv", "--column", "0,1,2,3"},
       "unknown flag '--column' of mpcal apply; did you mean '--columns'?"},
      {{"run", kTable1, "--no-progres", "--out", "t"},
       "unknown flag '--no-progres' of mpcal run; did you mean '--no-progress'?"},
  });
}

// A word near no flag, or the beginning of two (--nominal: --nominal-scale and
// --nominal-unit), points to the command's --help.
TEST(UnknownNames, AFlagNearNoneOfItsCommandPointsToItsHelp) {
  ExpectEach({{{"crlb", kTable1, "--frobnicate"},
               "unknown flag '--frobnicate' of mpcal crlb; `mpcal crlb --help` lists "
               "its flags"},
              {{"calibrate", "log.csv", "--nominal", "300"},
               "unknown flag '--nominal' of mpcal calibrate; `mpcal calibrate --help` "
               "lists its flags"}});
}

// Known flags, values after "--" and negative numbers are no unknown flags: the
// command goes on to its own checks (here a missing file or a bad value).
TEST(UnknownNames, KnownFlagsAndValuesPassToTheCommand) {
  const MpcalOutcome known = RunMpcalBinary({"crlb", kTable1, "--set", "seed=-1"});
  EXPECT_EQ(known.status, 2);
  EXPECT_EQ(known.error.find("unknown"), std::string::npos) << known.error;
  EXPECT_EQ(RunMpcalBinary({"crlb", "--help"}).status, 0);
  EXPECT_EQ(RunMpcalBinary({"--version"}).status, 0);
}

}  // namespace
}  // namespace mpcal::experiments::testing
