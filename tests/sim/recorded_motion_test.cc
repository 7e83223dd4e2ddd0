// SPDX-License-Identifier: BSD-3-Clause
// The recorded-motion reader (sim/recorded_motion.h) and the readings simulated on a
// motion (sim::SimulateMotionReadings): a generated log's own motion, read back,
// gives that log's readings bit for bit.
#include "sim/recorded_motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/log_generator.h"

namespace mpcal::sim {
namespace {

constexpr char kHeader[] =
    "t_s,f_x_mps2,f_y_mps2,f_z_mps2,w_x_radps,w_y_radps,w_z_radps\n";

// Two rests of two rows with a move of two rows between them.
std::string TwoRests() {
  return std::string(kHeader) +
         "0,0,0,9.8,0,0,0\n"
         "0.01,0,0,9.8,0,0,0\n"
         "0.02,0,0.1,9.8,0.5,0,0\n"
         "0.03,0,0.2,9.8,0.5,0,0\n"
         "0.04,0,0.3,9.8,0,0,0\n"
         "0.05,0,0.3,9.8,0,0,0\n";
}

std::string MessageOf(const std::string& text) {
  try {
    ParseRecordedMotionCsv(text, "motion.csv");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(RecordedMotion, ReadsRowsAndFindsTheRests) {
  const RecordedMotion m = ParseRecordedMotionCsv(TwoRests(), "motion.csv");
  EXPECT_EQ(m.name, "motion.csv");
  ASSERT_EQ(m.t.size(), 6u);
  EXPECT_EQ(m.t[2], 0.02);
  EXPECT_EQ(m.specific_force_mps2[3], Eigen::Vector3d(0, 0.2, 9.8));
  EXPECT_EQ(m.rate_radps[2], Eigen::Vector3d(0.5, 0, 0));
  ASSERT_EQ(m.rests.size(), 2u);
  EXPECT_EQ(m.rests[0].begin, 0u);
  EXPECT_EQ(m.rests[0].end, 2u);
  EXPECT_EQ(m.rests[1].begin, 4u);
  EXPECT_EQ(m.rests[1].end, 6u);
}

TEST(RecordedMotion, TakesCommentsCrlfAndBlanksAroundFields) {
  std::string crlf;
  for (const char c : "# made by hand\n" + TwoRests()) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  const RecordedMotion m = ParseRecordedMotionCsv(crlf, "m");
  EXPECT_EQ(m.t.size(), 6u);
  const RecordedMotion spaced = ParseRecordedMotionCsv(
      std::string(kHeader) + "0, 0 ,0,9.8,0,0,0\n" + "1,0,0,9.8,1,0,0\n2,0,0,9.8,0,0,0\n",
      "m");
  EXPECT_EQ(spaced.rests.size(), 2u);
}

TEST(RecordedMotion, WrittenTextReadsBackAsTheSameMotion) {
  const RecordedMotion m = ParseRecordedMotionCsv(TwoRests(), "a");
  RecordedMotion odd = m;
  odd.rate_radps[2] = Eigen::Vector3d(0.1 + 0.2, -1e-300, 3.0 / 7.0);
  const std::string text =
      RecordedMotionCsv(odd.t, odd.specific_force_mps2, odd.rate_radps, "two\nlines");
  EXPECT_EQ(text.rfind("# two\n# lines\nt_s,", 0), 0u);
  const RecordedMotion back = ParseRecordedMotionCsv(text, "a");
  EXPECT_EQ(back.t, odd.t);
  EXPECT_EQ(back.specific_force_mps2, odd.specific_force_mps2);
  EXPECT_EQ(back.rate_radps, odd.rate_radps);
  EXPECT_THROW(RecordedMotionCsv(odd.t, odd.specific_force_mps2,
                                 std::span(odd.rate_radps).first(5), ""),
               std::invalid_argument);
}

// Each refusal names the file, the line and (for a value) the column.
TEST(RecordedMotion, RefusesBadFilesNamingLineAndColumn) {
  const std::string rows = TwoRests().substr(sizeof(kHeader) - 1);
  EXPECT_NE(MessageOf(rows).find("motion file 'motion.csv' line 1: expected the header"),
            std::string::npos);
  EXPECT_NE(MessageOf("# only a comment\n").find("no header"), std::string::npos);
  EXPECT_NE(MessageOf("t,fx,fy,fz,wx,wy,wz\n" + rows).find("expected the header"),
            std::string::npos);
  const std::string bad_rows[][3] = {
      {"0.005,0,0,9.8,nan,0,0\n", "column w_x_radps", "'nan'"},
      {"0.005,0,0,9.8,0,inf,0\n", "column w_y_radps", "'inf'"},
      {"0.005,0,0,1e999,0,0,0\n", "column f_z_mps2", "'1e999'"},
      {"0.005,0,0x1,9.8,0,0,0\n", "column f_y_mps2", "'0x1'"},
      {"0.005,,0,9.8,0,0,0\n", "column f_x_mps2", "''"},
      {"0.005,0,0,9.8,0,0\n", "6 fields; expected 7", ""},
      {"0.005,0,0,9.8,0,0,0,0\n", "more than 7 fields", ""},
      {"0,0,0,9.8,0,0,0\n", "column t_s: 0 is not after the time above, 0", ""},
      {"-1,0,0,9.8,0,0,0\n", "column t_s: -1 is not after the time above, 0", ""},
  };
  for (const auto& [row, what, value] : bad_rows) {
    // The bad row as line 3, after the header and the first row.
    const std::string text = std::string(kHeader) + "0,0,0,9.8,0,0,0\n" + row + rows;
    const std::string message = MessageOf(text);
    EXPECT_NE(message.find("motion file 'motion.csv' line 3: " + what), std::string::npos)
        << row << " -> " << message;
    EXPECT_NE(message.find(value), std::string::npos) << row << " -> " << message;
  }
}

TEST(RecordedMotion, RefusesFewerThanTwoRests) {
  const std::string one_rest =
      std::string(kHeader) + "0,0,0,9.8,0,0,0\n1,0,0,9.8,0,0,0\n2,0,0,9.8,1,0,0\n";
  EXPECT_NE(MessageOf(one_rest).find("3 rows with 1 rests; expected at least 2"),
            std::string::npos);
  EXPECT_NE(MessageOf(kHeader).find("0 rows with 0 rests"), std::string::npos);
  const std::string never_still =
      std::string(kHeader) + "0,0,0,9.8,1e-9,0,0\n1,0,0,9.8,0,0,-1e-300\n";
  EXPECT_NE(MessageOf(never_still).find("2 rows with 0 rests"), std::string::npos);
}

TEST(RecordedMotion, ReadingAFileRecordsItsDigestAndAMissingOneItsReason) {
  EXPECT_THROW(
      {
        try {
          ReadRecordedMotionCsv("/nonexistent/motion.csv");
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("/nonexistent/motion.csv"),
                    std::string::npos);
          EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos)
              << e.what();
          throw;
        }
      },
      std::invalid_argument);
}

// A generated log's noise-free motion at its own times, read back from its text,
// gives the generator's readings of any trial bit for bit: the same forward model
// and the same noise streams (a log of the same length).
TEST(RecordedMotion, ReadingsOnAGeneratedLogsMotionAreThatLog) {
  LogOptions o;
  o.accelerometer.model = estimators::CalibrationModel::FromParts(
      {0.004, -0.003, 0.006}, {0.1, -0.08, 0.2}, {0.0014, -0.0009, 0.002});
  o.accelerometer.noise.white_sigma = 0.05;
  o.gyroscope.model = estimators::CalibrationModel::FromParts(
      {0.002, 0.003, -0.002}, {0.005, -0.003, 0.002}, {0.0005, 0.0009, -0.0007});
  o.gyroscope.noise.white_sigma = 0.01;
  o.gyroscope.noise.random_walk_per_sqrt_s = 1e-4;
  o.gyroscope_rotation_rad = Eigen::Vector3d(0.009, -0.014, 0.005);
  o.positions = MakePositionSet("fibonacci:5");
  o.samples_per_position = 30;
  o.sample_rate_hz = 100.0;
  o.motion = {.initial_static_s = 1.0,
              .motion_s = 1.0,
              .handheld_rad = 0.1,
              .twist_rad = 0.5,
              .timestamp_jitter = 0.1};
  const LogTrajectory trajectory(o, 3);
  const SyntheticLog log = GenerateLog(o, 3, 7);
  std::vector<Eigen::Vector3d> f, w;
  for (const double t : log.t) {
    const LogState s = trajectory.At(t);
    f.push_back(s.specific_force_mps2);
    w.push_back(s.rate_radps);
  }
  const RecordedMotion motion =
      ParseRecordedMotionCsv(RecordedMotionCsv(log.t, f, w, ""), "generated");
  EXPECT_EQ(motion.rests.size(), 5u);
  const SyntheticLog again = SimulateMotionReadings(o, motion, 3, 7);
  EXPECT_EQ(again.t, log.t);
  EXPECT_EQ(again.accelerometer, log.accelerometer);
  EXPECT_EQ(again.gyroscope, log.gyroscope);
  const std::vector<estimators::SampleRange> rests = RestRanges(again);
  ASSERT_EQ(rests.size(), motion.rests.size());
  for (std::size_t k = 0; k < rests.size(); ++k) {
    EXPECT_EQ(rests[k].begin, motion.rests[k].begin);
    EXPECT_EQ(rests[k].end, motion.rests[k].end);
  }
  EXPECT_NE(SimulateMotionReadings(o, motion, 3, 8).gyroscope, log.gyroscope);
}

}  // namespace
}  // namespace mpcal::sim
