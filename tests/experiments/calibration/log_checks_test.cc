// SPDX-License-Identifier: BSD-3-Clause
// A calibration never reports what its log contradicts: on logs of `mpcal
// simulate-log` (raw counts, the hand's motion, +-10 % jitter) with the defect a lab
// records injected, the initial stretch is cut at its first motion, a glitch row is
// dropped, an interval not read from the sensor (unplugged, at the ADC rail) is
// rejected and named, --positions in another order is refused naming the interval,
// and poses on one plane name what they leave undetermined, as the studies do.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "estimators/base/units.h"
#include "estimators/bound/crlb.h"
#include "experiments/calibration/calibration_report.h"
#include "experiments/calibration/imu_calibration.h"
#include "experiments/calibration/interval_checks.h"
#include "experiments/calibration/log_calibration.h"
#include "experiments/logs/glitches.h"
#include "sim/position_set.h"
#include "tests/experiments/calibration/simulated_calibration.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// log_handheld.yaml made shorter: 20 poses of 4 s after a 35 s rest.
// `more` overrides these.
std::vector<std::string> ShortHandheld(const std::vector<std::string>& more = {}) {
  std::vector<std::string> o = more;
  for (const std::string d : {"positions=fibonacci:20", "samples_per_position=400",
                              "log.initial_static_s=35"}) {
    const std::string key = d.substr(0, d.find('=') + 1);
    if (std::none_of(more.begin(), more.end(),
                     [&](const std::string& m) { return m.starts_with(key); })) {
      o.push_back(d);
    }
  }
  return o;
}

SimulatedRecording Handheld(const std::vector<std::string>& more = {}) {
  const StudyConfig study = ExampleStudy("log_handheld.yaml", ShortHandheld(more));
  return SimulateRecording(study, study.seed);
}

CalibrationResult Calibrate(const RecordedLog& log, const CalibrationRequest& request) {
  return CalibrateLog(log.t, log.series[0], request, "imu.csv");
}

// The truth within 5 reported standard deviations, every parameter (5 sigma: a
// two-sided normal tail of 6e-7 each, so no seed fails by chance); without the
// biases for a log converted out of truth.json's counts.
void ExpectTruthWithin5Sigma(const CalibrationResult& r, const json& truth,
                             bool biases = true) {
  const ReportedCalibration reported = Reported(r);
  const estimators::ParamVector t = TrueParameters(truth, "accelerometer");
  for (int j = 0; j < estimators::kNumParams; ++j) {
    if (!biases && j >= estimators::kBiasX && j <= estimators::kBiasZ) continue;
    EXPECT_NEAR(reported.parameters[j], t[j], 5.0 * reported.standard_deviation[j])
        << estimators::ParamName(j);
  }
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string AllNotes(const CalibrationResult& r) {
  std::string all;
  for (const std::string& n : r.notes) all += n + "\n";
  return all;
}

// The time span of static segment `k` of truth.json (0: the initial rest).
std::pair<double, double> StaticSegment(const json& truth, int k) {
  int seen = 0;
  for (const json& s : truth.at("segments")) {
    if (s.at("kind") != "static") continue;
    if (seen++ == k) return {s.at("t_start_s"), s.at("t_end_s")};
  }
  ADD_FAILURE() << "no static segment " << k;
  return {0.0, 0.0};
}

// The first row at or after time t_s.
std::size_t RowAt(const RecordedLog& log, double t_s) {
  return static_cast<std::size_t>(std::lower_bound(log.t.begin(), log.t.end(), t_s) -
                                  log.t.begin());
}

// ---- 1. the initial stretch ---------------------------------------------------

// A rest shorter than --init-static-s, by the default (30 s on 5 s + the first
// pose's 4 s) or a long value (100 s on 35 s + 4 s): the detector's reference is cut
// at the first motion and the note says so; the fit then reaches the truth as a
// clean log does (before, sf_z lay ~48 sigma off).
TEST(InitialStretch, LongerThanTheRestIsCutAtTheFirstMotion) {
  for (const auto& [rest_s, init_s] : {std::pair{"5", 30.0}, std::pair{"35", 100.0}}) {
    SCOPED_TRACE(std::string("rest ") + rest_s + " s, --init-static-s " +
                 std::to_string(init_s));
    const SimulatedRecording rec =
        Handheld({std::string("log.initial_static_s=") + rest_s});
    CalibrationRequest request = AccelerometerCountsRequest();
    request.detection.init_static_s = init_s;
    const CalibrationResult r = Calibrate(rec.log, request);
    ASSERT_EQ(r.notes.size(), 1u);
    EXPECT_TRUE(Contains(r.notes[0], "--init-static-s")) << r.notes[0];
    // The rest ends with the first pose's dwell, 4 s after the initial rest.
    const double rest_end_s = StaticSegment(rec.truth, 1).second;
    const MovingVarianceDetector detector(rec.log.t, rec.log.series[0], request.detection,
                                          "imu.csv");
    ASSERT_TRUE(detector.initial_stretch().motion_at_s.has_value());
    EXPECT_LE(detector.initial_stretch().static_s, rest_end_s);
    EXPECT_GE(detector.initial_stretch().static_s, rest_end_s - 2.0);  // two windows
    ExpectTruthWithin5Sigma(r, rec.truth);
  }
}

// The same on an IMU log (log_imu.yaml with a 5 s rest, 3 s poses): both sensors'
// fits start from the cut stretch; the gyroscope's bias comes from it.
TEST(InitialStretch, IsCutForAnImuLogToo) {
  const StudyConfig study = ExampleStudy("log_imu.yaml", {"log.initial_static_s=5"});
  const SimulatedRecording rec = SimulateRecording(study, study.seed);
  const ImuCalibrationResult r = CalibrateImuLog(
      rec.log.t, rec.log.series[0], rec.log.series[1], ImuCountsRequest(), "imu.csv");
  ASSERT_EQ(r.accelerometer.notes.size(), 1u);
  EXPECT_TRUE(Contains(r.accelerometer.notes[0], "the log moves"));
  ExpectTruthWithin5Sigma(r.accelerometer, rec.truth);
  const estimators::GyroParamVector truth = TrueGyroParameters(rec.truth);
  const estimators::GyroParamVector& xi = r.gyroscope.estimate.xi;
  for (int j = estimators::kSfX; j <= estimators::kSfZ; ++j) {
    EXPECT_NEAR(xi[j], truth[j], 5.0 * std::sqrt(r.gyroscope.covariance(j, j)))
        << estimators::GyroParamName(j);
  }
}

// Less than three windows of rest left (1 s + the first pose's 1.5 s, less the
// margin): refused naming the option, whatever --init-static-s asks.
TEST(InitialStretch, TooShortARestIsRefusedNamingTheOption) {
  for (const double init_s : {30.0, 5.0}) {
    const SimulatedRecording rec =
        Handheld({"log.initial_static_s=1", "samples_per_position=150"});
    CalibrationRequest request = AccelerometerCountsRequest();
    request.detection.init_static_s = init_s;
    try {
      Calibrate(rec.log, request);
      ADD_FAILURE() << "a 2.5 s rest calibrated";
    } catch (const ConfigError& e) {
      EXPECT_TRUE(Contains(e.what(), "imu.csv: --init-static-s")) << e.what();
      EXPECT_TRUE(Contains(e.what(), "record a longer rest")) << e.what();
    }
  }
}

// ---- clean logs -----------------------------------------------------------------

// A quantised axis quieter than half a count (sigma 0.3 counts: most steps 0, a MAD of
// 0) at rest: its single counts are no glitches, and a 0 among them still is one.
TEST(CleanLogs, AQuietQuantisedAxisHasNoGlitches) {
  RecordedLog log;
  log.columns.resize(1);
  log.columns[0].axes = {1, 2, 3};
  log.series.resize(1);
  std::mt19937_64 random(7);
  std::normal_distribution<double> noise(0.0, 0.3);
  for (int i = 0; i < 3000; ++i) {
    log.t.push_back(0.01 * i);
    log.line.push_back(i + 2);
    Eigen::Vector3d x;
    for (int a = 0; a < 3; ++a) x[a] = 32768.0 + std::round(noise(random));
    log.series[0].push_back(x);
  }
  RecordedLog clean = log;
  EXPECT_TRUE(DropGlitches(clean).empty());
  log.series[0][1500].y() = 0.0;
  const std::vector<Glitch> glitches = DropGlitches(log);
  ASSERT_EQ(glitches.size(), 1u);
  EXPECT_EQ(glitches[0].line, 1502);
  EXPECT_EQ(glitches[0].column, 2);
}

// The worked examples as written: no glitch found, the stretch not cut, no interval
// rejected, no note. (So every check leaves them calibrating bit for bit as before.)
TEST(CleanLogs, TheExamplesHaveNothingToSay) {
  for (const std::string file : {"log_handheld.yaml", "log_imu.yaml"}) {
    SCOPED_TRACE(file);
    const StudyConfig study = ExampleStudy(file);
    SimulatedRecording rec = SimulateRecording(study, study.seed);
    EXPECT_TRUE(DropGlitches(rec.log).empty());
    const CalibrationResult r = Calibrate(rec.log, AccelerometerCountsRequest());
    EXPECT_TRUE(r.notes.empty()) << AllNotes(r);
  }
  const StudyConfig table = ExampleStudy("log_turntable.yaml");
  SimulatedRecording rec = SimulateRecording(table, table.seed);
  EXPECT_TRUE(DropGlitches(rec.log).empty());
  const CalibrationResult r = CalibrateLog(rec.log.t, rec.log.series[1],
                                           TurntableGyroscopeCountsRequest(), "imu.csv");
  EXPECT_TRUE(r.notes.empty()) << AllNotes(r);
}

// ---- 3. glitches ----------------------------------------------------------------

// One glitch row (0, a 16-bit rail, a stray value; in the initial rest or a later
// dwell; on each axis) is found, and dropped: the calibration is then the clean
// log's with one sample fewer. Removing one of ~11,000 pooled samples moves the
// pooled variance by ~(1 +- chi^2_1) / (3 * 11000) relative (< 1e-3 at 5 sigma) and
// an interval's mean by ~sigma / N, far inside its sigma / sqrt(N): the estimates
// within 0.05 reported sigma. Kept, the same glitch splits or costs an interval
// (its windows look like motion, a 0 or 65535 like the ADC rail) or inflates the
// pooled noise: the guard that the test sees it.
TEST(Glitches, AnIsolatedGlitchIsDroppedAndTheCalibrationIsTheCleanOne) {
  SimulatedRecording clean = Handheld();
  const CalibrationResult reference = Calibrate(clean.log, AccelerometerCountsRequest());
  const auto [dwell_start, dwell_end] = StaticSegment(clean.truth, 8);
  struct Case {
    double value, t_s;
    int axis;
  };
  for (const Case c : {Case{0.0, 10.0, 2}, Case{65535.0, 20.0, 0},
                       Case{12345.0, 0.5 * (dwell_start + dwell_end), 1}}) {
    SCOPED_TRACE("value " + std::to_string(c.value) + " at " + std::to_string(c.t_s));
    RecordedLog log = clean.log;
    const std::size_t row = RowAt(log, c.t_s);
    log.series[0][row][c.axis] = c.value;
    const CalibrationResult kept = Calibrate(log, AccelerometerCountsRequest());
    EXPECT_TRUE(kept.used.size() != reference.used.size() ||
                kept.sigma > 1.5 * reference.sigma);
    const std::vector<Glitch> glitches = DropGlitches(log);
    ASSERT_EQ(glitches.size(), 1u);
    EXPECT_EQ(glitches[0].line, clean.log.line[row]);
    EXPECT_EQ(glitches[0].axis, c.axis);
    EXPECT_EQ(glitches[0].value, c.value);
    EXPECT_TRUE(Contains(GlitchNote(glitches[0]), "an isolated glitch, the row dropped"));
    EXPECT_EQ(log.t.size(), clean.log.t.size() - 1);
    const CalibrationResult r = Calibrate(log, AccelerometerCountsRequest());
    EXPECT_NEAR(r.sigma, reference.sigma, 1e-3 * reference.sigma);
    for (int j = 0; j < estimators::kNumParams; ++j) {
      EXPECT_NEAR(r.estimate.xi[j], reference.estimate.xi[j],
                  0.05 * std::sqrt(reference.covariance(j, j)))
          << estimators::ParamName(j);
    }
  }
}

// A glitch on the gyroscope's columns of an IMU log drops the row for both.
TEST(Glitches, OnTheGyroscopeColumnsDropTheRowOfBoth) {
  const StudyConfig study = ExampleStudy("log_imu.yaml");
  SimulatedRecording rec = SimulateRecording(study, study.seed);
  const std::size_t row = RowAt(rec.log, 30.0);
  rec.log.series[1][row].y() = 0.0;
  const std::vector<Glitch> glitches = DropGlitches(rec.log);
  ASSERT_EQ(glitches.size(), 1u);
  EXPECT_EQ(glitches[0].series, 1u);
  EXPECT_EQ(glitches[0].column, 5);
  EXPECT_EQ(rec.log.series[0].size(), rec.log.t.size());
  EXPECT_EQ(rec.log.series[1].size(), rec.log.t.size());
}

// ---- 4. intervals not read from the sensor ---------------------------------------

// The fields of a CSV text's rows, read as RFC 4180 quotes them, are as many as its
// header's: a reason with commas in it stays one cell.
void ExpectEveryRowHasTheHeadersColumns(const std::string& csv) {
  const std::vector<std::string> lines = Lines(csv);
  ASSERT_FALSE(lines.empty());
  const auto fields = [](const std::string& line) {
    std::size_t n = 1;
    bool quoted = false;
    for (const char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) ++n;
    }
    return n;
  };
  for (const std::string& line : lines) EXPECT_EQ(fields(line), fields(lines[0])) << line;
}

// 10 s of one reading mid-log (an unplugged sensor: all 0, or all at the rail;
// detected in counts with the scale given or estimated, or in m/s^2): that interval
// is rejected, named in a note, and the rest fits to the truth.
TEST(ForeignIntervals, AnUnpluggedStretchIsNamedAndTheRestFits) {
  const SimulatedRecording clean = Handheld();
  const auto [start, end] = StaticSegment(clean.truth, 10);
  for (const double value : {0.0, 65535.0}) {
    for (const int variant : {0, 1, 2}) {  // scale given, estimated, in m/s^2
      SCOPED_TRACE(std::to_string(value) + " variant " + std::to_string(variant));
      RecordedLog log = clean.log;
      CalibrationRequest request = AccelerometerCountsRequest();
      if (variant == 1) request.nominal_scale.reset();
      if (variant == 2) {
        request = InUnits(request, LogUnit::kMps2);
        for (Eigen::Vector3d& x : log.series[0]) x = (x.array() - 32768.0) / 300.0;
      }
      for (std::size_t i = RowAt(log, start - 3.0); i < RowAt(log, start + 7.0); ++i) {
        log.series[0][i] = Eigen::Vector3d::Constant(value);
      }
      const CalibrationResult r = Calibrate(log, request);
      const std::string notes = AllNotes(r);
      EXPECT_TRUE(Contains(notes, "not used: frozen: every sample reads")) << notes;
      EXPECT_TRUE(Contains(notes, "interval ")) << notes;
      ExpectEveryRowHasTheHeadersColumns(IntervalsCsv(r, r.setup.scale));
      if (variant != 1) ExpectTruthWithin5Sigma(r, clean.truth, variant == 0);
    }
  }
}

// In m/s^2, a stretch of noisy readings far from gravity (a sensor unplugged into a
// noisy input): rejected by its norm.
TEST(ForeignIntervals, AnIntervalFarFromTheOthersNormIsRejected) {
  SimulatedRecording rec = Handheld();
  for (Eigen::Vector3d& x : rec.log.series[0]) x = (x.array() - 32768.0) / 300.0;
  const auto [start, end] = StaticSegment(rec.truth, 6);
  for (std::size_t i = RowAt(rec.log, start); i < RowAt(rec.log, end); ++i) {
    rec.log.series[0][i] *= 0.2;
  }
  const CalibrationResult r =
      Calibrate(rec.log, InUnits(AccelerometerCountsRequest(), LogUnit::kMps2));
  EXPECT_TRUE(Contains(AllNotes(r), "not a pose under gravity")) << AllNotes(r);
  ExpectTruthWithin5Sigma(r, rec.truth, false);
}

// A saturating ADC (3500 counts per m/s^2 on 16 bits about an offset of 30000: an
// axis within ~29 deg of down clips at 0, the initial rest with z up does not): the
// clipped poses are named with their axis and rail, and the rest fits.
TEST(ForeignIntervals, PosesAtTheAdcRailAreNamedWithTheirAxis) {
  SimulatedRecording rec =
      Handheld({"log.accelerometer_counts_per_mps2=3500", "log.adc_offset_counts=30000"});
  for (Eigen::Vector3d& x : rec.log.series[0]) x = x.cwiseMax(0.0).cwiseMin(65535.0);
  CalibrationRequest request = AccelerometerCountsRequest();
  request.nominal_scale = Eigen::Vector3d::Constant(3500.0);
  const CalibrationResult r = Calibrate(rec.log, request);
  const std::string notes = AllNotes(r);
  EXPECT_TRUE(Contains(notes, "counts, the ADC rail")) << notes;
  EXPECT_TRUE(Contains(notes, "reads 0 counts")) << notes;
  EXPECT_TRUE(Contains(notes, "axis ")) << notes;
  ExpectTruthWithin5Sigma(r, rec.truth);
}

// ---- 2. --positions against the intervals ----------------------------------------

StudyConfig PosesOf(const std::string& positions) {
  return ExampleStudy(
      "log_handheld.yaml",
      {"positions=" + positions, "samples_per_position=600", "log.initial_static_s=35"});
}

// The poses' own order passes (also with the fixture turned by 3 deg); two poses
// swapped, or the list turned by one, is refused for SPM and MSPM, naming the
// interval, the direction listed and the one it looks like.
TEST(PositionsOrder, AnotherOrderThanVisitedIsRefusedNamingTheInterval) {
  for (const std::string set : {"six", "cube14"}) {
    const StudyConfig study = PosesOf(set);
    const SimulatedRecording rec = SimulateRecording(study, study.seed);
    const std::vector<Eigen::Vector3d> visited = study.positions.directions;
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(DegToRad(3.0), Eigen::Vector3d(1, 2, 3).normalized())
            .toRotationMatrix();
    std::vector<Eigen::Vector3d> turned, swapped = visited, shifted = visited;
    for (const Eigen::Vector3d& u : visited) turned.push_back(turn * u);
    std::swap(swapped[0], swapped[1]);
    std::rotate(shifted.begin(), shifted.begin() + 1, shifted.end());
    for (const CalibrationMethod method :
         {CalibrationMethod::kSpm, CalibrationMethod::kMspm}) {
      if (set != "six" && method == CalibrationMethod::kSpm) continue;  // six faces
      SCOPED_TRACE(set + " " + std::string(CalibrationMethodName(method)));
      CalibrationRequest request = AccelerometerCountsRequest();
      request.method = method;
      for (const bool turn_fixture : {false, true}) {
        // SPM reads the six faces exactly (estimators/bound/crlb.h): a turned
        // fixture is MSPM's.
        if (method == CalibrationMethod::kSpm && turn_fixture) continue;
        request.positions = turn_fixture ? turned : visited;
        EXPECT_NO_THROW(Calibrate(rec.log, request));
      }
      for (const auto& bad : {swapped, shifted}) {
        request.positions = bad;
        try {
          Calibrate(rec.log, request);
          ADD_FAILURE() << "positions in another order calibrated";
        } catch (const ConfigError& e) {
          EXPECT_TRUE(Contains(e.what(), "imu.csv: interval 0 (t = ")) << e.what();
          EXPECT_TRUE(Contains(e.what(), "from direction 1 of --positions")) << e.what();
          EXPECT_TRUE(Contains(e.what(), "it looks like direction ")) << e.what();
        }
      }
    }
  }
}

// ---- 7. poses on one plane ---------------------------------------------------------

// The parameters the studies call unobservable for these directions (point_runner.cc's
// check) at the nominal model, in ParamIndex order: before a fit there is no
// estimate, so the calibration's check is made there (the studies' truth can couple
// more parameters: a bias or an angle of the truth's).
std::string UnobservableAtTheNominalModel(
    const std::vector<Eigen::Vector3d>& directions) {
  estimators::Design d{.directions = directions,
                       .K = kStandardGravityMps2,
                       .sigma = 0.05,
                       .samples_per_position = 400};
  const estimators::Crlb bound = estimators::ComputeCrlb(
      estimators::Method::kNorm,
      estimators::CalibrationModel(estimators::ParamVector::Zero()), d);
  std::string names;
  for (int j = 0; j < estimators::kNumParams; ++j) {
    if (bound.estimated[j] && !bound.observable[j]) {
      names += (names.empty() ? "" : ", ") + std::string(estimators::ParamName(j));
    }
  }
  return names;
}

// 12 poses round one plane (x-y, x-z, and one tilted by 35 deg about y): refused
// before the fit (which diverged), naming what the studies' check names on the same
// set.
TEST(PlanarPoses, NameWhatTheyLeaveUndeterminedAsTheStudiesDo) {
  const TempDir dir = FreshTempDir("planar_poses");
  fs::create_directories(dir.path());
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(DegToRad(35.0), Eigen::Vector3d::UnitY()).toRotationMatrix();
  const std::vector<Eigen::Matrix3d> planes = {
      Eigen::Matrix3d::Identity(),
      Eigen::AngleAxisd(DegToRad(90.0), Eigen::Vector3d::UnitX()).toRotationMatrix(),
      tilt};
  for (std::size_t p = 0; p < planes.size(); ++p) {
    SCOPED_TRACE("plane " + std::to_string(p));
    std::vector<Eigen::Vector3d> circle;
    for (int k = 0; k < 12; ++k) {
      const double a = 2.0 * std::numbers::pi * k / 12.0;
      circle.push_back(planes[p] * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
    }
    const fs::path csv = dir / ("plane" + std::to_string(p) + ".csv");
    WriteFileAtomically(csv, sim::PositionSetCsv(circle, "one plane"));
    const StudyConfig study =
        ExampleStudy("log_handheld.yaml", ShortHandheld({"positions=" + csv.string()}));
    const SimulatedRecording rec = SimulateRecording(study, study.seed);
    const std::string expected = UnobservableAtTheNominalModel(circle);

    ASSERT_FALSE(expected.empty());
    try {
      Calibrate(rec.log, AccelerometerCountsRequest());
      ADD_FAILURE() << "planar poses calibrated";
    } catch (const CalibrationError& e) {
      EXPECT_TRUE(Contains(e.what(), "imu.csv: the intervals do not determine " +
                                         expected + " (not estimable"))
          << e.what() << "\nexpected " << expected;
    }
  }
}

// ---- 8. the turntable's rate -------------------------------------------------------

// A gyroscope log calibrated at another rate than its table's: the message says no
// segment turns at that rate and the rate the log shows, for mmpm.
TEST(TurntableRate, AWrongRateSaysWhatRatesTheLogShows) {
  const StudyConfig table = ExampleStudy("log_turntable.yaml");
  const SimulatedRecording rec = SimulateRecording(table, table.seed);
  for (const double rate_dps : {45.0, 10.0}) {
    CalibrationRequest request = TurntableGyroscopeCountsRequest();
    request.turntable_rate_radps = DegToRad(rate_dps);
    try {
      CalibrateLog(rec.log.t, rec.log.series[1], request, "imu.csv");
      ADD_FAILURE() << "calibrated at " << rate_dps << " deg/s";
    } catch (const CalibrationError& e) {
      EXPECT_TRUE(Contains(e.what(),
                           "0 segments turning at --turntable-rate-dps, mmpm "
                           "needs 10"))
          << e.what();
      EXPECT_TRUE(Contains(e.what(), "constant-rate segments turn at about 29.9"))
          << e.what();
      EXPECT_FALSE(Contains(e.what(), ", mpm needs")) << e.what();
      EXPECT_FALSE(Contains(e.what(), "check --units")) << e.what();
    }
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
