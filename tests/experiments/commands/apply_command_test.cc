// SPDX-License-Identifier: BSD-3-Clause
// `mpcal apply` on the calibration `mpcal calibrate` wrote: the calibration's own
// columns are the ones corrected, every other field stays as written.
#include "experiments/commands/apply_command.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "experiments/commands/calibrate_command.h"
#include "experiments/commands/simulate_log_command.h"
#include "experiments/config/study_yaml.h"
#include "tests/experiments/calibration/simulated_calibration.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

// log_turntable.yaml's gyroscope calibrated from columns 0,4,5,6 (as its comment
// says), then applied without --columns: gx, gy, gz change, t and ax, ay, az are the
// text of the log.
TEST(ApplyCommand, CorrectsTheCalibrationsColumnsOnly) {
  const TempDir dir = FreshTempDir("apply_columns");
  fs::create_directories(dir.path());
  const StudyConfig study = ExampleStudy("log_turntable.yaml");
  const SimulatedLogFiles files =
      SimulateLog(study, "test.yaml", study.seed, "made by: a test");
  WriteFileAtomically(dir / "imu.csv", files.log);
  CalibrateArgs c;
  c.log = (dir / "imu.csv").string();
  c.request.sensor = CalibrationSensor::kGyroscope;
  c.units = LogUnit::kCounts;
  c.nominal_scale = {100.0};
  c.request.nominal_unit = LogUnit::kDps;
  c.columns = "0,4,5,6";
  c.turntable_rate_dps = 30.0;
  c.out = (dir / "cal").string();
  c.trials = 0;
  ASSERT_EQ(CalibrateCommand(c), kExitOk);
  ApplyArgs a{(dir / "cal/calibration.json").string(),
              c.log,
              (dir / "applied.csv").string(),
              "",
              "mpcal apply",
              {},
              {},
              {}};
  ASSERT_EQ(ApplyCommand(a), kExitOk);
  const std::vector<std::string> in = DataLines(files.log);
  const std::vector<std::string> out = DataLines(ReadFile(dir / "applied.csv"));
  ASSERT_EQ(out.size(), in.size());
  EXPECT_EQ(out[0], in[0]);
  int changed = 0;
  for (std::size_t k = 1; k < in.size(); ++k) {
    const std::vector<std::string> x = Fields(in[k]), y = Fields(out[k]);
    ASSERT_EQ(y.size(), 7u) << out[k];
    for (std::size_t f = 0; f < 4; ++f) EXPECT_EQ(y[f], x[f]) << "row " << k;
    for (std::size_t f = 4; f < 7; ++f) changed += y[f] != x[f];
  }
  EXPECT_EQ(changed, 3 * static_cast<int>(in.size() - 1));
}

// A calibration file that is not one: ConfigError naming it, nothing written.
TEST(ApplyCommand, ACalibrationThatIsNotOneWritesNothing) {
  const TempDir dir = FreshTempDir("apply_not_json");
  fs::create_directories(dir.path());
  WriteFileAtomically(dir / "cal.json", "{\"format\": \"something else\"}");
  WriteFileAtomically(dir / "log.csv", "t,x,y,z\n0,1,2,3\n");
  ApplyArgs a{(dir / "cal.json").string(),
              (dir / "log.csv").string(),
              (dir / "out.csv").string(),
              "",
              "mpcal apply",
              {},
              {},
              {}};
  try {
    ApplyCommand(a);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(a.calibration), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "out.csv"));
}

// A binary calibration file (a sparse file of 2 GiB, /dev/zero) is refused while it
// is read, naming it, and nothing is written.
TEST(ApplyCommand, BinaryInputsAreRefusedWhileRead) {
  const TempDir dir = FreshTempDir("apply_binary");
  const fs::path sparse = SparseFile(dir / "sparse.bin");
  WriteFileAtomically(dir / "log.csv", "t,x,y,z\n0,1,2,3\n");
  std::vector<std::pair<std::string, std::string>> inputs = {
      {sparse.string(), (dir / "log.csv").string()}};
  if (fs::exists("/dev/zero"))
    inputs.emplace_back("/dev/zero", (dir / "log.csv").string());
  for (const auto& [calibration, log] : inputs) {
    ApplyArgs a{calibration, log, (dir / "out.csv").string(), "", "mpcal apply", {},
                {},          {}};
    try {
      ApplyCommand(a);
      ADD_FAILURE() << "accepted " << calibration;
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()), calibration +
                                           ": binary or NUL data (a NUL byte at byte 0, "
                                           "line 1): a calibration file is text");
    }
  }
  EXPECT_FALSE(fs::exists(dir / "out.csv"));
}

// simulate-log writes no log that calibrate would refuse: 20000 positions make 14
// million lines, refused before a sample is drawn, with the count and the limit.
TEST(SimulateLog, ALogLongerThanCalibrateReadsIsRefusedUpFront) {
  const StudyConfig study = LoadStudyConfig(
      std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/log_handheld.yaml",
      {"positions=fibonacci:20000"});
  try {
    SimulateLog(study, "log_handheld.yaml", study.seed, "made by: a test");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(
                  "log_handheld.yaml: simulate-log: the study's log would have 14004803 "
                  "lines (14004800 rows), more than the 10000000 a log may have",
                  0),
              0u)
        << e.what();
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
