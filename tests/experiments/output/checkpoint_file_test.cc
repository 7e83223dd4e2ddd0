// SPDX-License-Identifier: BSD-3-Clause
// checkpoint.json: a round trip keeps every bit, and a checkpoint that is
// truncated, padded, edited, of another format, or whose counts disagree is refused
// with a message saying what is wrong.
#include "experiments/output/checkpoint_file.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "estimators/base/config_error.h"
#include "tests/experiments/engine/filled_state.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

// Doubles whose decimal text is not short or not exact: 0.1, 1/3, 1e-300, -0.0, the
// smallest subnormal, the largest double.
const double kAwkward[] = {0.1,
                           1.0 / 3.0,
                           1e-300,
                           -0.0,
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::max()};

RunningMoments Moments(std::int64_t count, double mean, double m2) {
  return {count, mean, m2};
}

// One sensor of three trials: two converged (3 and 31+ iterations), one diverged;
// its moments count the two converged fits. The awkward doubles are its means and
// sums of squares.
SensorAccumulator ThreeTrials() {
  SensorAccumulator s;
  s.status_count[static_cast<std::size_t>(estimators::Status::kConverged)] = 2;
  s.status_count[static_cast<std::size_t>(estimators::Status::kDiverged)] = 1;
  s.iteration_count[3] = 1;
  s.iteration_count[SensorAccumulator::kMaxIterationsTracked - 1] = 1;
  for (std::size_t k = 0; k < s.error.size(); ++k) {
    const double a = kAwkward[k % std::size(kAwkward)];
    const double b = kAwkward[(k + 1) % std::size(kAwkward)];
    s.error[k] = Moments(2, a, std::abs(b));
    s.squared_error[k] = Moments(2, std::abs(b), a == 0.0 ? 0.0 : std::abs(a));
  }
  return s;
}

// Two points: one of three trials (an accelerometer; the second sensor slot empty),
// and one not started.
Checkpoint Example() {
  Checkpoint c;
  c.fingerprint = {"study: monte_carlo\nname: \"x\"\n",
                   64,
                   "0.3.0",
                   "abc1234-dirty",
                   {{"sets/a b.csv", std::string(64, 'f')}}};
  StudyAccumulator first;
  first.trials = 3;
  first.sensors[0] = ThreeTrials();
  c.state.points = {first, StudyAccumulator{}};
  c.state.next_block = 1;
  c.trials_csv_bytes = 1234;
  c.trials_csv_sha256 = std::string(64, '0');
  c.invocations = 2;
  c.wall_seconds = 1.0 / 3.0;
  return c;
}

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// Every field (the accumulators' == compares the doubles' bits).
void ExpectSameBits(const Checkpoint& a, const Checkpoint& b) {
  EXPECT_EQ(a.fingerprint, b.fingerprint);
  EXPECT_EQ(a.state.next_block, b.state.next_block);
  EXPECT_EQ(a.state.points, b.state.points);
  EXPECT_EQ(a.trials_csv_bytes, b.trials_csv_bytes);
  EXPECT_EQ(a.trials_csv_sha256, b.trials_csv_sha256);
  EXPECT_EQ(a.invocations, b.invocations);
  EXPECT_EQ(Bits(a.wall_seconds), Bits(b.wall_seconds));
}

TEST(CheckpointFile, ARoundTripKeepsEveryBit) {
  const Checkpoint c = Example();
  const std::string text = CheckpointJson(c);
  const Checkpoint back = ParseCheckpoint(text, "c.json");
  ExpectSameBits(c, back);
  EXPECT_TRUE(std::signbit(back.state.points[0].sensors[0].error[3].mean));  // -0.0
  EXPECT_EQ(CheckpointJson(back), text);
  // Without a trials file: -1 and "".
  Checkpoint none = Example();
  none.trials_csv_bytes = -1;
  none.trials_csv_sha256.clear();
  ExpectSameBits(none, ParseCheckpoint(CheckpointJson(none), "c.json"));
}

// The gyroscope by integration's frame rotation moments read back bit for bit (==
// compares the doubles' bits); every field is written, held or not.
TEST(CheckpointFile, FrameRotationMomentsRoundTrip) {
  Checkpoint c = Example();
  SensorAccumulator& gyro = c.state.points[0].sensors[0];
  for (std::int64_t k = 0; k < gyro.ok(); ++k) {
    gyro.AddFrameRotation(Eigen::Vector3d(1e-3 / 3.0, -2e-3 * static_cast<double>(k),
                                          std::nextafter(4e-4, 1.0)));
  }
  const std::string text = CheckpointJson(c);
  const Checkpoint back = ParseCheckpoint(text, "c.json");
  ExpectSameBits(c, back);
  EXPECT_EQ(CheckpointJson(back), text);
  EXPECT_NE(CheckpointJson(Example()).find("frame_rotation_error"), std::string::npos);
}

// The sketches, within-spec counts and navigation cells read back equal.
TEST(CheckpointFile, SketchesYieldAndNavigationRoundTrip) {
  Checkpoint c = Example();
  StudyAccumulator& point = c.state.points[0];
  for (QuantileSketch& q : point.sensors[0].abs_error) {
    q.Add(1.0 / 3.0);
    q.Add(std::numeric_limits<double>::denorm_min());
  }
  point.sensors[0].within_spec[4] = 2;
  point.sensors[0].all_within_spec = 1;
  point.navigation.resize(2);
  point.navigation[0].Add(0.1);
  for (int k = 0; k < 3; ++k) point.navigation[1].Add(2.5 * k);
  // A histogram needs more values than trials allow: the cell of 3 stays exact,
  // the form is the codec's test's; here the exact form with awkward doubles.
  const std::string text = CheckpointJson(c);
  const Checkpoint back = ParseCheckpoint(text, "c.json");
  EXPECT_EQ(back.state.points, c.state.points);
  EXPECT_EQ(CheckpointJson(back), text);
  // A sketch of fewer fits than the moments count is refused.
  point.sensors[0].abs_error[2] = QuantileSketch();
  point.sensors[0].abs_error[2].Add(1.0);
  EXPECT_THROW(ParseCheckpoint(CheckpointJson(c), "c.json"), ConfigError);
}

// The checkpoints release 0.1 wrote (format_version 2, a key per part only when it
// held something; tests/experiments/data/release_0_1/interrupted/): each reads, with
// the parts its study has, and once written in this version reads back as the same
// state. (That the state is the one its run computed:
// tests/experiments/studies/previous_release_test.cc.)
TEST(CheckpointFile, ReadsTheCheckpointsOfRelease01) {
  const fs::path root =
      fs::path(MPCAL_SOURCE_DIR) / "tests/experiments/data/release_0_1/interrupted";
  for (const char* study :
       {"interrupted_two_sensors", "interrupted_population", "interrupted_integration"}) {
    SCOPED_TRACE(study);
    const std::string text = ReadFile(root / study / "checkpoint.json");
    ASSERT_NE(text.find("\"format_version\": 2"), std::string::npos);
    const Checkpoint old = ParseCheckpoint(text, study);
    ASSERT_EQ(old.state.points.size(), 1u);
    const StudyAccumulator& a = old.state.points[0];
    EXPECT_GT(a.trials, 0);
    EXPECT_EQ(a.sensors[1].ok() + a.sensors[1].failed(), a.trials);
    EXPECT_EQ(a.sensors[1].abs_error[0].count(), a.sensors[1].ok());
    EXPECT_EQ(a.sensors[1].has_frame_rotation(),
              std::string(study) == "interrupted_integration");
    EXPECT_EQ(!a.navigation.empty(), std::string(study) == "interrupted_population");
    const std::string written = CheckpointJson(old);
    EXPECT_NE(written.find("\"format_version\": 3"), std::string::npos);
    const Checkpoint back = ParseCheckpoint(written, "rewritten");
    ExpectSameBits(old, back);
  }
}

// Every field of the list, each holding something (sketches in both forms, the
// frame rotation, the yield, cells), reads back equal (==), in two points.
TEST(CheckpointFile, EveryFieldRoundTrips) {
  Checkpoint c = Example();
  c.state.points = {FilledState(), StudyAccumulator{}};
  ASSERT_FALSE(c.state.points[0].navigation[0].sketch.exact());
  const std::string text = CheckpointJson(c);
  const Checkpoint back = ParseCheckpoint(text, "c.json");
  ExpectSameBits(c, back);
  EXPECT_EQ(CheckpointJson(back), text);
}

TEST(CheckpointFile, WrittenAndReadAsAFile) {
  const TempDir dir = FreshTempDir("checkpoint_file");
  fs::create_directories(dir);
  WriteCheckpoint(dir / "checkpoint.json", Example());
  EXPECT_EQ(ReadFile(dir / "checkpoint.json"), CheckpointJson(Example()));
  ExpectSameBits(Example(), ReadCheckpoint(dir / "checkpoint.json"));
  try {
    ReadCheckpoint(dir / "none.json");
    ADD_FAILURE() << "a missing checkpoint was read";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "no checkpoint '" + (dir / "none.json").string() + "' to resume from");
  }
}

// "checkpoint 'c.json' is invalid: <what> (remove it to start afresh)", or "" and a
// failure when `text` is accepted.
std::string Refusal(const std::string& text) {
  try {
    ParseCheckpoint(text, "c.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}
std::string Invalid(const std::string& what) {
  return "checkpoint 'c.json' is invalid: " + what + " (remove it to start afresh)";
}

// `text` with the first `from` replaced by `to`.
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(CheckpointFile, DamagedTextIsRefused) {
  const std::string good = CheckpointJson(Example());
  EXPECT_TRUE(
      Refusal(good.substr(0, good.size() / 2))
          .starts_with("checkpoint 'c.json' is invalid: not JSON (truncated?): "));
  EXPECT_TRUE(
      Refusal(good + good)
          .starts_with("checkpoint 'c.json' is invalid: not JSON (truncated?): "));
  EXPECT_TRUE(
      Refusal(good + "0")
          .starts_with("checkpoint 'c.json' is invalid: not JSON (truncated?): "));
  // Zeros after the text (a file extended but never written) or anything after one.
  EXPECT_EQ(Refusal(good + std::string(8, '\0')),
            Invalid("a NUL byte at offset " + std::to_string(good.size()) +
                    " (padded or damaged?)"));
  EXPECT_EQ(Refusal(good + std::string(1, '\0') + "0"),
            Invalid("a NUL byte at offset " + std::to_string(good.size()) +
                    " (padded or damaged?)"));
  const std::string checksum =
      Invalid("its checksum does not match its content (edited or damaged)");
  EXPECT_EQ(Refusal(Replaced(good, "1e-300", "2e-300")), checksum);
  EXPECT_EQ(Refusal(Replaced(good, "\"invocations\": 2", "\"invocations\": 3")),
            checksum);
  // A field added to the payload (still valid JSON) changes its checksum too.
  EXPECT_EQ(Refusal(Replaced(good, "\"next_block\": 1", "\"next_block\": 1, \"x\": 0")),
            checksum);
  EXPECT_EQ(Refusal(Replaced(good, "\"format_version\": 3", "\"format_version\": 4")),
            Invalid("format_version must be 3 (or 2, release 0.1's)"));
  EXPECT_EQ(Refusal(Replaced(good, "\"mpcal checkpoint\"", "\"other\"")),
            Invalid("not an mpcal checkpoint"));
  EXPECT_EQ(Refusal("[1, 2]"), Invalid("not an mpcal checkpoint"));
}

// Bad content under a valid checksum (as a faulty writer would make it): each
// refused with what is wrong.
TEST(CheckpointFile, InconsistentCountsAreRefused) {
  Checkpoint more_fits = Example();  // ok + failed = 4, trials 3
  ++more_fits.state.points[0]
        .sensors[0]
        .status_count[static_cast<std::size_t>(estimators::Status::kInvalidInput)];
  EXPECT_EQ(Refusal(CheckpointJson(more_fits)),
            Invalid("point 0: fits and trials disagree"));

  Checkpoint fewer_trials = Example();
  fewer_trials.state.points[0].trials = 2;
  EXPECT_EQ(Refusal(CheckpointJson(fewer_trials)),
            Invalid("point 0: fits and trials disagree"));

  Checkpoint moments = Example();  // 3 errors counted, 2 converged
  moments.state.points[0].sensors[0].error[4].count = 3;
  EXPECT_EQ(Refusal(CheckpointJson(moments)),
            Invalid("point 0: the moments do not count the converged fits"));

  Checkpoint squared = Example();
  squared.state.points[0].sensors[0].squared_error[8].count = 1;
  EXPECT_EQ(Refusal(CheckpointJson(squared)),
            Invalid("point 0: the moments do not count the converged fits"));

  Checkpoint histogram = Example();
  histogram.state.points[0].sensors[0].iteration_count[5] = 1;
  EXPECT_EQ(Refusal(CheckpointJson(histogram)),
            Invalid("point 0: the moments do not count the converged fits"));

  Checkpoint second_point = Example();  // fits in a point that has no trials
  second_point.state.points[1].sensors[1] = ThreeTrials();
  EXPECT_EQ(Refusal(CheckpointJson(second_point)),
            Invalid("point 1: fits and trials disagree"));
}

TEST(CheckpointFile, FieldsOutOfRangeAreRefused) {
  Checkpoint c = Example();
  c.state.next_block = -1;
  EXPECT_EQ(Refusal(CheckpointJson(c)),
            Invalid("next_block must be an integer in [0, 9007199254740992]"));
  c = Example();
  c.invocations = 0;
  EXPECT_EQ(Refusal(CheckpointJson(c)),
            Invalid("invocations must be an integer in [1, 2147483647]"));
  c = Example();
  c.fingerprint.block_size = 0;
  EXPECT_EQ(Refusal(CheckpointJson(c)),
            Invalid("block_size must be an integer in [1, 9007199254740992]"));
  c = Example();
  c.trials_csv_bytes = -2;
  EXPECT_EQ(Refusal(CheckpointJson(c)),
            Invalid("trials_csv_bytes must be an integer in [-1, 9007199254740992]"));
  c = Example();
  c.wall_seconds = std::numeric_limits<double>::quiet_NaN();  // JSON writes null
  EXPECT_EQ(Refusal(CheckpointJson(c)), Invalid("wall_seconds must be a finite number"));
  c = Example();
  c.state.points[0].sensors[0].error[0].mean = std::numeric_limits<double>::infinity();
  EXPECT_EQ(Refusal(CheckpointJson(c)), Invalid("a mean must be a finite number"));
  c = Example();
  c.state.points.clear();
  EXPECT_EQ(Refusal(CheckpointJson(c)), Invalid("points must be a non-empty list"));
}

}  // namespace
}  // namespace mpcal::experiments::testing
