// SPDX-License-Identifier: BSD-3-Clause
// A six-face session with the sensor held 0.8 deg rotated in its fixture, as a lab
// records it (log_handheld.yaml: raw counts, the hand's wobble and twist between the
// faces, +-10 % jitter, 35 s static first), with simulate-log's own section list of
// the rests. MSPM without the rotation misfits (the rotation lands in th); with
// --mounting-rotation estimate, sigma0 is that of the noise, the rotation and the
// nine are recovered, calibration.json states the fixture's frame, and apply turns
// the faces onto the fixture's axes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "estimators/base/atomic_files.h"
#include "experiments/commands/apply_command.h"
#include "experiments/commands/calibrate_command.h"
#include "experiments/commands/simulate_log_command.h"
#include "experiments/logs/imucal_sections.h"
#include "tests/experiments/calibration/simulated_calibration.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// 0.8 deg about an axis with all three components non-zero ([0.48, -0.4, 0.48]).
const std::string kMounting = "accelerometer.mounting_rotation_deg=[0.48,-0.4,0.48]";

StudyConfig MountedSession(const std::string& positions = "six") {
  return ExampleStudy("log_handheld.yaml",
                      {"positions=" + positions, "samples_per_position=750",
                       "log.initial_static_s=35", kMounting});
}

struct Session {
  fs::path log, sections;
  json truth;
};

Session WriteSession(const fs::path& dir, const StudyConfig& study) {
  const SimulatedLogFiles files =
      SimulateLog(study, "six_faces.yaml", study.seed, "made by: a test");
  fs::create_directories(dir);
  WriteFileAtomically(dir / "session.csv", files.log);
  WriteFileAtomically(dir / "sections.json",
                      RestSectionsJson(study, "six_faces.yaml", study.seed));
  return {dir / "session.csv", dir / "sections.json", json::parse(files.truth_json)};
}

CalibrateArgs MspmArgs(const Session& s, const fs::path& out, bool mounting) {
  CalibrateArgs a;
  a.log = s.log.string();
  a.request.sensor = CalibrationSensor::kAccelerometer;
  a.request.method = CalibrationMethod::kMspm;
  if (mounting) a.request.mounting = estimators::MountingRotation::kEstimate;
  a.units = LogUnit::kCounts;
  a.nominal_scale = {300.0};
  a.intervals_csv = s.sections.string();
  a.out = out.string();
  a.trials = 0;
  a.command_line = "mpcal calibrate " + a.log;
  return a;
}

// The section list is the rests of truth.json's segments, one per face, named by the
// face's direction (six: +x, -x, +y, -y, +z, -z in this order).
TEST(MountingRotationSession, SectionsAreTheRestsOfTheFaces) {
  const TempDir dir = FreshTempDir("mounting_sections");
  const Session s = WriteSession(dir.path(), MountedSession());
  const std::vector<ImucalSection> sections = ReadImucalSections(s.sections);
  ASSERT_EQ(sections.size(), 6u);
  const char* names[] = {"x_p", "x_a", "y_p", "y_a", "z_p", "z_a"};
  // Each run of static segments is one rest (the initial stretch and the first
  // dwell are two segments of one).
  std::vector<std::pair<std::int64_t, std::int64_t>> rests;
  bool in_rest = false;
  for (const json& g : s.truth.at("segments")) {
    const bool rest = g.at("kind") == "static";
    const auto begin = g.at("begin").get<std::int64_t>();
    const auto end = g.at("end").get<std::int64_t>();
    if (rest && in_rest) rests.back().second = end;
    if (rest && !in_rest) rests.emplace_back(begin, end);
    in_rest = rest;
  }
  ASSERT_EQ(rests.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(sections[k].name, names[k]);
    EXPECT_EQ(sections[k].start, rests[k].first);
    EXPECT_EQ(sections[k].end, rests[k].second);
  }
  EXPECT_EQ(sections[0].start, 0);
  // Another order of the same faces: named by direction, not by place.
  const StudyConfig shuffled =
      MountedSession("[[0,0,-1],[1,0,0],[0,-1,0],[-1,0,0],[0,1,0],[0,0,1]]");
  const std::vector<ImucalSection> other = ParseImucalSections(
      RestSectionsJson(shuffled, "shuffled.yaml", shuffled.seed), "shuffled.json");
  EXPECT_EQ(other.front().name, "z_a");
  EXPECT_EQ(other.back().name, "z_p");
}

// sigma0: r = 3 * 6 - 12 = 6 with the rotation, sigma0^2 ~ chi2_6 / 6 when the model
// holds: P(sigma0 > 2) = P(chi2_6 > 24) = 5e-4. Without it (r = 9) the 0.8-degree
// rotation misfits by ~ K 0.014 rad against a mean's noise of 4.7 mg / sqrt(750)
// (0.17 mg): sigma0 in the tens.
TEST(MountingRotationSession, MspmWithTheRotationFitsWhereWithoutItMisfits) {
  const TempDir dir = FreshTempDir("mounting_mspm");
  const Session s = WriteSession(dir.path(), MountedSession());
  ASSERT_EQ(CalibrateCommand(MspmArgs(s, dir / "plain", false)), kExitOk);
  ASSERT_EQ(CalibrateCommand(MspmArgs(s, dir / "mounted", true)), kExitOk);
  const json plain = json::parse(ReadFile(dir / "plain/calibration.json"));
  const json mounted = json::parse(ReadFile(dir / "mounted/calibration.json"));
  EXPECT_GT(plain.at("sigma0_diagonal_weight").get<double>(), 10.0);
  EXPECT_LT(mounted.at("sigma0_diagonal_weight").get<double>(), 2.0);
  EXPECT_EQ(plain.at("frame"), "sensor");
  EXPECT_FALSE(plain.contains("mounting_rotation"));
  EXPECT_EQ(mounted.at("frame"), "fixture");
  EXPECT_EQ(mounted.at("correction").at("frame"), "fixture");
  // The nine and the rotation within 5 reported standard deviations of the truth.
  const ReportedCalibration r = ReadReported(mounted);
  const estimators::ParamVector truth = TrueParameters(s.truth, "accelerometer");
  for (int j = 0; j < estimators::kNumParams; ++j) {
    EXPECT_NEAR(r.parameters[j], truth[j], 5.0 * r.standard_deviation[j])
        << estimators::ParamName(j);
  }
  const json& m = mounted.at("mounting_rotation");
  const json& true_deg = s.truth.at("accelerometer").at("mounting_rotation_deg");
  for (int a = 0; a < 3; ++a) {
    const double sd = m.at("standard_deviation_deg")[a].get<double>();
    EXPECT_GT(sd, 0.0);
    EXPECT_LT(sd, 0.05);  // the faces determine it to a few hundredths of a degree
    EXPECT_NEAR(m.at("rotation_vector_deg")[a].get<double>(), true_deg[a].get<double>(),
                5.0 * sd)
        << a;
  }
  // report.md has the rotation's rows only when it was estimated.
  EXPECT_NE(ReadFile(dir / "mounted/report.md").find("| mounting_z |"),
            std::string::npos);
  EXPECT_EQ(ReadFile(dir / "plain/report.md").find("| mounting_"), std::string::npos);
  // Without the rotation, MSPM reads it as non-orthogonality: th off by ~0.4 deg.
  const ReportedCalibration p = ReadReported(plain);
  EXPECT_GT((p.parameters - truth).segment<3>(estimators::kThetaYz).cwiseAbs().maxCoeff(),
            0.2);
}

// apply with the mounted calibration: each face's mean corrected reading is K times
// the fixture's axis, to the noise of a 750-sample mean and the calibration's own
// error (a few 0.1 mg; 2 mg = 0.0196 m/s^2 is ten times that), where the sensor's
// frame differs by K 0.8 deg = 0.137 m/s^2.
TEST(MountingRotationSession, ApplyPutsTheFacesOnTheFixtureAxes) {
  const TempDir dir = FreshTempDir("mounting_apply");
  const Session s = WriteSession(dir.path(), MountedSession());
  ASSERT_EQ(CalibrateCommand(MspmArgs(s, dir / "cal", true)), kExitOk);
  ApplyArgs a;
  a.calibration = (dir / "cal/calibration.json").string();
  a.log = s.log.string();
  a.out = (dir / "applied.csv").string();
  a.command_line = "mpcal apply";
  ASSERT_EQ(ApplyCommand(a), kExitOk);
  const std::vector<std::string> lines = DataLines(ReadFile(a.out));
  const std::vector<ImucalSection> sections = ReadImucalSections(s.sections);
  constexpr double kTolerance = 2e-3 * 9.80665;
  for (const ImucalSection& section : sections) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::int64_t k = section.start; k < section.end; ++k) {
      const std::vector<std::string> f = Fields(lines[static_cast<std::size_t>(k + 1)]);
      sum += Eigen::Vector3d(std::stod(f[1]), std::stod(f[2]), std::stod(f[3]));
    }
    const Eigen::Vector3d mean = sum / static_cast<double>(section.end - section.start);
    const Eigen::Vector3d face =
        9.80665 * section.sign * Eigen::Vector3d::Unit(section.axis);
    EXPECT_LE((mean - face).cwiseAbs().maxCoeff(), kTolerance)
        << section.name << ": " << mean.transpose();
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
