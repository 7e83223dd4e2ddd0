// SPDX-License-Identifier: BSD-3-Clause
// A six-face session as imucal's users record it: 204.8 Hz, a sample index n_samples
// instead of times, the six faces held by hand, an imucal section list of the faces
// (and of three motions, read as its rotations and not used). Calibrated by MSPM with
// the list and --sample-rate-hz and no --positions, then applied with calibration.json
// and with calibration.imucal.json: the same corrected numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "experiments/calibration/calibration_file.h"
#include "experiments/commands/apply_command.h"
#include "experiments/commands/calibrate_command.h"
#include "experiments/commands/simulate_log_command.h"
#include "tests/experiments/calibration/simulated_calibration.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kRateHz = 204.8;
constexpr int kStatic = 7168;  // 35 s at 204.8 Hz: round(initial_static_s fs)
constexpr int kDwell = 1536;   // 7.5 s a face
constexpr int kMotion = 410;   // round(2 s fs): log_handheld.yaml's motion_s
constexpr int kMargin = 50;    // samples left out at each end of a section

// log_handheld.yaml (raw counts, the hand's wobble and twist, +-10 % jitter) on the
// six faces +x, -x, +y, -y, +z, -z (sim/position_set.h) at 204.8 Hz.
StudyConfig SixFaceSession() {
  return ExampleStudy("log_handheld.yaml",
                      {"positions=six", "samples_per_position=1536",
                       "sample_rate_hz=204.8", "log.initial_static_s=35"});
}

// The simulated log with its time column replaced by the sample index n_samples.
std::string WithSampleIndex(const std::string& log) {
  std::string out;
  std::size_t row = 0;
  bool header = true;
  for (const std::string& line : DataLines(log)) {
    const std::size_t comma = line.find(',');
    const std::string first =
        header && !std::isdigit(static_cast<unsigned char>(line[0])) && line[0] != '-'
            ? "n_samples"
            : std::to_string(row++);
    header = false;
    out += first + line.substr(comma) + "\n";
  }
  return out;
}

// Dwell k of the generator's phases (sim/log_generator.h): S static samples, then
// for each position a motion of M (but the first) and a dwell of N.
std::int64_t DwellStart(int k) { return kStatic + k * (kDwell + kMotion); }

std::string Section(const std::string& name, std::int64_t start, std::int64_t end) {
  return "\"" + name + "\": {\"start\": " + std::to_string(start) +
         ", \"end\": " + std::to_string(end) + "}";
}

// imucal's section list of the session: the faces in their order of the log, the
// motions after the first three as the rotations.
std::string SectionList() {
  const char* faces[] = {"x_p", "x_a", "y_p", "y_a", "z_p", "z_a"};
  std::string text = "{";
  for (int k = 0; k < 6; ++k) {
    text += Section(faces[k], DwellStart(k) + kMargin, DwellStart(k) + kDwell - kMargin) +
            ",\n";
  }
  const char* rotations[] = {"x_rot", "y_rot", "z_rot"};
  for (int k = 1; k <= 3; ++k) {
    text += Section(rotations[k - 1], DwellStart(k) - kMotion, DwellStart(k)) +
            (k < 3 ? ",\n" : "}\n");
  }
  return text;
}

struct Session {
  fs::path log, sections;
  json truth;
};

Session WriteSession(const fs::path& dir) {
  const StudyConfig study = SixFaceSession();
  const SimulatedLogFiles files =
      SimulateLog(study, "six_faces.yaml", study.seed, "made by: a test");
  fs::create_directories(dir);
  WriteFileAtomically(dir / "session.csv", WithSampleIndex(files.log));
  WriteFileAtomically(dir / "sections.json", SectionList());
  return {dir / "session.csv", dir / "sections.json", json::parse(files.truth_json)};
}

CalibrateArgs MspmArgs(const Session& s, const fs::path& out) {
  CalibrateArgs a;
  a.log = s.log.string();
  a.request.sensor = CalibrationSensor::kAccelerometer;
  a.request.method = CalibrationMethod::kMspm;
  a.units = LogUnit::kCounts;
  a.nominal_scale = {300.0};
  a.sample_rate_hz = kRateHz;
  a.intervals_csv = s.sections.string();
  a.out = out.string();
  a.trials = 0;
  a.command_line = "mpcal calibrate " + a.log;
  return a;
}

// The faces' known directions come from the section names (x_p: +g on x): MSPM
// recovers truth.json within 5 reported standard deviations (r = 9), which a sign
// the other way round would miss by 2 g.
TEST(SixFaceSession, MspmWithTheSectionListNeedsNoPositions) {
  const TempDir dir = FreshTempDir("six_face_mspm");
  const Session s = WriteSession(dir.path());
  ASSERT_EQ(CalibrateCommand(MspmArgs(s, dir / "cal")), kExitOk);
  const json cal = json::parse(ReadFile(dir / "cal/calibration.json"));
  EXPECT_EQ(cal.at("intervals_used"), 6);
  const ReportedCalibration r = ReadReported(cal);
  const estimators::ParamVector truth = TrueParameters(s.truth, "accelerometer");
  for (int j = 0; j < estimators::kNumParams; ++j) {
    EXPECT_NEAR(r.parameters[j], truth[j], 5.0 * r.standard_deviation[j])
        << estimators::ParamName(j);
  }
  const std::string notes = cal.at("log_notes").dump();
  EXPECT_NE(notes.find("x_p, x_a, y_p, y_a, z_p, z_a"), std::string::npos) << notes;
  EXPECT_NE(notes.find("x_rot, y_rot, z_rot read and not used"), std::string::npos);
}

// The fields of the data rows after the header, as numbers.
std::vector<std::vector<double>> Numbers(const std::string& text) {
  std::vector<std::vector<double>> rows;
  const std::vector<std::string> lines = DataLines(text);
  for (std::size_t k = 1; k < lines.size(); ++k) {
    std::vector<double> row;
    for (const std::string& f : Fields(lines[k])) row.push_back(std::stod(f));
    rows.push_back(row);
  }
  return rows;
}

// apply writes %.9g: each corrected value is the 9-digit rounding of x = M (l - o),
// computed from calibration.json's M (17 digits) or from imucal's (K R)^-1 (K, R of
// M^-1, 17 digits): the two x differ by a few eps cond(M) |M| |l - o| ~ 1e-13 m/s^2,
// far below a unit of the 9th digit, so their roundings are equal or one unit of
// the 9th significant digit apart: |a - b| <= 1e-8 max(|a|, |b|) (+ 1e-12 for values
// near 0, where that unit is below the computation's error).
TEST(SixFaceSession, BothConventionsApplyToTheSameNumbers) {
  const TempDir dir = FreshTempDir("six_face_apply");
  const Session s = WriteSession(dir.path());
  ASSERT_EQ(CalibrateCommand(MspmArgs(s, dir / "cal")), kExitOk);
  std::vector<std::vector<std::vector<double>>> applied;
  for (const std::string file : {"calibration.json", "calibration.imucal.json"}) {
    ApplyArgs a;
    a.calibration = (dir / "cal" / file).string();
    a.log = s.log.string();
    a.out = (dir / (file + ".csv")).string();
    a.command_line = "mpcal apply";
    a.sample_rate_hz = kRateHz;
    ASSERT_EQ(ApplyCommand(a), kExitOk) << file;
    applied.push_back(Numbers(ReadFile(a.out)));
  }
  ASSERT_EQ(applied[0].size(), applied[1].size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < applied[0].size(); ++k) {
    ASSERT_EQ(applied[0][k].size(), 7u);
    for (std::size_t f = 0; f < 7; ++f) {
      const double a = applied[0][k][f], b = applied[1][k][f];
      differ += a != b;
      ASSERT_LE(std::abs(a - b), 1e-8 * std::max(std::abs(a), std::abs(b)) + 1e-12)
          << "row " << k << " field " << f;
    }
    EXPECT_NEAR(std::hypot(applied[0][k][1], applied[0][k][2], applied[0][k][3]), 9.8,
                2.0);
  }
  // The rounding differs in a few values at the most, not systematically.
  EXPECT_LT(differ, applied[0].size() / 100);
}

// Without --sample-rate-hz the session's n_samples is refused, naming the flag; a
// section that ends beyond the log names the section and the log.
TEST(SixFaceSession, TheIndexWithoutTheRateAndASectionBeyondTheLogAreRefused) {
  const TempDir dir = FreshTempDir("six_face_refused");
  const Session s = WriteSession(dir.path());
  CalibrateArgs a = MspmArgs(s, dir / "cal");
  a.sample_rate_hz.reset();
  try {
    CalibrateCommand(a);
    ADD_FAILURE() << "accepted n_samples without a rate";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--sample-rate-hz"), std::string::npos)
        << e.what();
  }
  WriteFileAtomically(dir / "far.json",
                      "{" + Section("x_p", 100, 200) + "," + Section("x_a", 300, 400) +
                          "," + Section("y_p", 500, 600) + "," +
                          Section("y_a", 700, 800) + "," + Section("z_p", 900, 1000) +
                          "," + Section("z_a", 2000000, 2000100) + "}");
  CalibrateArgs far = MspmArgs(s, dir / "far");
  far.intervals_csv = (dir / "far.json").string();
  try {
    CalibrateCommand(far);
    ADD_FAILURE() << "accepted a section beyond the log";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("section 'z_a'"), std::string::npos) << m;
    EXPECT_NE(m.find("beyond the log"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
