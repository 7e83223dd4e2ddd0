// SPDX-License-Identifier: BSD-3-Clause
// trials.csv: the header, a converged and a failed row, and the partial file a run
// streams, commits, and resumes from its checkpoint's length and digest.
#include "experiments/output/trials_csv.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "estimators/base/config_error.h"
#include "estimators/base/digest.h"
#include "estimators/base/units.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

constexpr char kColumns[] =
    "trial,sensor,status,iterations,scale_factor_x,scale_factor_y,scale_factor_z,bias_x,"
    "bias_y,bias_z,nonorthogonality_yz,nonorthogonality_zy,nonorthogonality_zx";

TEST(TrialsCsv, HeaderWithAndWithoutLeadingColumns) {
  std::ostringstream plain, led;
  WriteTrialsCsvHeader(plain);
  const std::vector<std::string> names = {"value", "method"};
  WriteTrialsCsvHeader(led, names);
  EXPECT_EQ(plain.str(), std::string(kColumns) + "\n");
  EXPECT_EQ(led.str(), std::string("value,method,") + kColumns + "\n");
}

TrialRecord Record(std::int64_t trial, estimators::Status status) {
  TrialRecord r;
  r.trial = trial;
  r.sensor = 1;
  r.status = status;
  r.iterations = 4;
  r.xi << 1e-3, -2e-3, 0.5, DegToRad(0.05), DegToRad(-1.0), 0.0, DegToRad(0.02),
      DegToRad(0.125), -DegToRad(3.0);
  return r;
}

// A gyroscope row: SF as they are, b and th in deg (/s); the failed fit's nine
// estimate cells are empty.
TEST(TrialsCsv, AConvergedAndAFailedRow) {
  std::ostringstream out;
  WriteTrialsCsvRow(out, Record(17, estimators::Status::kConverged),
                    sim::SensorKind::kGyroscope);
  EXPECT_EQ(out.str(),
            "17,gyroscope,converged,4,0.001,-0.002,0.5,0.05,-1,0,0.02,0.125,-3\n");
  std::ostringstream failed;
  WriteTrialsCsvRow(failed, Record(18, estimators::Status::kMaxIterations),
                    sim::SensorKind::kGyroscope, std::vector<std::string>{"0.1", "mspm"});
  EXPECT_EQ(failed.str(), "0.1,mspm,18,gyroscope,max_iterations,4,,,,,,,,,\n");
  // The accelerometer's bias in mg.
  TrialRecord a = Record(0, estimators::Status::kConverged);
  a.xi[estimators::kBiasX] = MilliGToMps2(2.5);
  std::ostringstream accel;
  WriteTrialsCsvRow(accel, a, sim::SensorKind::kAccelerometer);
  EXPECT_TRUE(
      accel.str().starts_with("0,accelerometer,converged,4,0.001,-0.002,0.5,2.5,"))
      << accel.str();
}

std::string Row(int trial) {
  std::ostringstream out;
  WriteTrialsCsvRow(out, Record(trial, estimators::Status::kConverged),
                    sim::SensorKind::kGyroscope, std::vector<std::string>{"4100"});
  return out.str();
}

void Overwrite(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// Written to <path>.partial, flushed with its length and digest, renamed on commit.
TEST(TrialsCsvFile, WritesFlushesAndCommits) {
  const TempDir dir = FreshTempDir("trials_commit");
  fs::create_directories(dir);
  const fs::path path = dir / "trials.csv";
  TrialsCsvFile file(path, std::vector<std::string>{"samples_per_position"});
  const std::string header = std::string("samples_per_position,") + kColumns + "\n";
  EXPECT_EQ(file.Flush(), static_cast<std::int64_t>(header.size()));
  EXPECT_EQ(ReadFile(dir / "trials.csv.partial"), header);
  file.Write(Row(0));
  file.Write(Row(1));
  const std::string content = header + Row(0) + Row(1);
  EXPECT_EQ(file.Flush(), static_cast<std::int64_t>(content.size()));
  EXPECT_EQ(file.Sha256Hex(), Sha256Hex(content));
  EXPECT_EQ(ReadFile(dir / "trials.csv.partial"), content);
  EXPECT_FALSE(fs::exists(path));
  file.Commit();
  EXPECT_EQ(ReadFile(path), content);
  EXPECT_FALSE(fs::exists(dir / "trials.csv.partial"));
}

// An interrupted run's partial file holds more than its last checkpoint recorded
// (rows written after it): the resume cuts it back to the recorded length, checks
// the digest of those bytes and appends after them.
TEST(TrialsCsvFile, ResumesFromTheRecordedLengthAndDigest) {
  const TempDir dir = FreshTempDir("trials_resume");
  fs::create_directories(dir);
  const fs::path path = dir / "trials.csv";
  std::int64_t bytes = 0;
  std::string digest;
  {
    TrialsCsvFile file(path, std::vector<std::string>{"samples_per_position"});
    file.Write(Row(0));
    bytes = file.Flush();
    digest = file.Sha256Hex();
    file.Write(Row(1));  // after the checkpoint: dropped by the resume
    file.Flush();
  }
  const std::string recorded =
      std::string("samples_per_position,") + kColumns + "\n" + Row(0);
  ASSERT_EQ(bytes, static_cast<std::int64_t>(recorded.size()));
  ASSERT_EQ(ReadFile(dir / "trials.csv.partial"), recorded + Row(1));
  TrialsCsvFile resumed(path, bytes, digest);
  EXPECT_EQ(ReadFile(dir / "trials.csv.partial"), recorded);
  EXPECT_EQ(resumed.Sha256Hex(), digest);
  resumed.Write(Row(2));
  EXPECT_EQ(resumed.Flush(), static_cast<std::int64_t>((recorded + Row(2)).size()));
  EXPECT_EQ(resumed.Sha256Hex(), Sha256Hex(recorded + Row(2)));
  resumed.Commit();
  EXPECT_EQ(ReadFile(path), recorded + Row(2));
}

std::string ResumeError(const fs::path& path, std::int64_t bytes,
                        const std::string& digest) {
  try {
    TrialsCsvFile file(path, bytes, digest);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "the resume was accepted";
  return "";
}

// A partial file that differs in the recorded bytes, is shorter, or is missing is
// refused naming it, and left as it was.
TEST(TrialsCsvFile, RefusesADifferentShorterOrMissingPartialFile) {
  const TempDir dir = FreshTempDir("trials_refused");
  fs::create_directories(dir);
  const fs::path path = dir / "trials.csv";
  const fs::path partial = dir / "trials.csv.partial";
  const std::string content = std::string(kColumns) + "\n" + Row(0) + Row(1);
  const std::int64_t bytes = static_cast<std::int64_t>(content.size());
  const std::string digest = Sha256Hex(content);
  Overwrite(partial, content);
  { TrialsCsvFile accepted(path, bytes, digest); }

  std::string edited = content + Row(2);
  edited[edited.size() / 3] ^= 1;
  Overwrite(partial, edited);
  const std::string differs = "--resume: '" + partial.string() +
                              "' differs from what its checkpoint recorded (edited or "
                              "damaged)";
  EXPECT_EQ(ResumeError(path, bytes, digest), differs);
  EXPECT_EQ(ReadFile(partial), edited);  // not cut back
  Overwrite(partial, content);
  EXPECT_EQ(ResumeError(path, bytes, Sha256Hex("other")), differs);

  Overwrite(partial, content.substr(0, content.size() - 1));
  const std::string shorter = "--resume: '" + partial.string() +
                              "' is missing or shorter than " + std::to_string(bytes) +
                              " bytes, the length its checkpoint recorded";
  EXPECT_EQ(ResumeError(path, bytes, digest), shorter);
  EXPECT_EQ(ReadFile(partial), content.substr(0, content.size() - 1));
  fs::remove(partial);
  EXPECT_EQ(ResumeError(path, bytes, digest), shorter);
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace mpcal::experiments::testing
