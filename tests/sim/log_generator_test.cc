// SPDX-License-Identifier: BSD-3-Clause
#include "sim/log_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "estimators/model/mounting_rotation.h"
#include "sim/noise_process.h"
#include "tests/sim/test_util.h"

namespace mpcal::sim::testing {
namespace {

using estimators::CalibrationModel;

// Six faces (antipodal moves among them), a short log at 100 Hz, every motion
// feature on, two sensors with every calibration parameter non-zero, no noise.
LogOptions BaseOptions() {
  LogOptions o;
  o.accelerometer.model = CalibrationModel::FromParts(
      {0.01, -0.02, 0.015}, {0.05, -0.03, 0.08}, {0.002, -0.001, 0.003});
  o.gyroscope.model = CalibrationModel::FromParts(
      {-0.01, 0.02, 0.005}, {0.01, -0.02, 0.005}, {0.001, 0.002, -0.002});
  o.positions = MakePositionSet("six");
  o.samples_per_position = 200;
  o.sample_rate_hz = 100.0;
  o.motion.initial_static_s = 3.0;
  o.motion.motion_s = 2.0;
  o.motion.handheld_rad = DegToRad(10.0);
  o.motion.twist_rad = DegToRad(45.0);
  o.motion.timestamp_jitter = 0.45;
  return o;
}

LogOptions TurntableOptions() {
  LogOptions o = BaseOptions();
  o.turntable_rate_radps = 1.5;
  o.both_directions = true;
  return o;
}

bool SameBits(const std::vector<Eigen::Vector3d>& a,
              const std::vector<Eigen::Vector3d>& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), a.size() * sizeof(Eigen::Vector3d)) == 0;
}

// The rotation angle of q^-1 r [rad].
double AngleBetween(const Eigen::Quaterniond& q, const Eigen::Quaterniond& r) {
  return Eigen::AngleAxisd(q.conjugate() * r).angle();
}

// ---- The segments ------------------------------------------------------------------

struct Expected {
  LogSegment::Kind kind;
  std::int64_t length;
  int position;
  double rate;
};

void ExpectSegments(const SyntheticLog& log, const std::vector<Expected>& expected) {
  ASSERT_EQ(log.segments.size(), expected.size());
  std::int64_t begin = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const LogSegment& s = log.segments[i];
    EXPECT_EQ(s.kind, expected[i].kind) << "segment " << i;
    EXPECT_EQ(s.begin, begin) << "segment " << i;
    EXPECT_EQ(s.end - s.begin, expected[i].length) << "segment " << i;
    EXPECT_EQ(s.position, expected[i].position) << "segment " << i;
    EXPECT_EQ(s.rate_radps, expected[i].rate) << "segment " << i;
    begin = s.end;
  }
  EXPECT_EQ(static_cast<std::size_t>(begin), log.t.size());
  EXPECT_EQ(log.accelerometer.size(), log.t.size());
  EXPECT_EQ(log.gyroscope.size(), log.t.size());
}

// Initial rest S = 3 s * 100 Hz, then dwells of N = 200 and moves of M = 200.
TEST(LogGeneratorTest, StaticLogSegmentsCoverTheLogInOrder) {
  const SyntheticLog log = GenerateLog(BaseOptions(), 7);
  std::vector<Expected> expected = {{LogSegment::kStatic, 300, 0, 0.0},
                                    {LogSegment::kStatic, 200, 0, 0.0}};
  for (int k = 1; k < 6; ++k) {
    expected.push_back({LogSegment::kMoving, 200, k, 0.0});
    expected.push_back({LogSegment::kStatic, 200, k, 0.0});
  }
  ExpectSegments(log, expected);
}

// Each dwell: N at +w, a stop of M, N at -w.
TEST(LogGeneratorTest, TurntableLogSegmentsCoverTheLogInOrder) {
  const SyntheticLog log = GenerateLog(TurntableOptions(), 7);
  std::vector<Expected> expected = {{LogSegment::kStatic, 300, 0, 0.0}};
  for (int k = 0; k < 6; ++k) {
    if (k > 0) expected.push_back({LogSegment::kMoving, 200, k, 0.0});
    expected.push_back({LogSegment::kRotating, 200, k, 1.5});
    expected.push_back({LogSegment::kStatic, 200, k, 0.0});
    expected.push_back({LogSegment::kRotating, 200, k, -1.5});
  }
  ExpectSegments(log, expected);
}

TEST(LogGeneratorTest, NoInitialRestAndOnePositionIsOneDwell) {
  LogOptions o = BaseOptions();
  o.motion.initial_static_s = 0.0;
  o.positions = MakePositionSet(std::vector<Eigen::Vector3d>{{0.0, 0.6, 0.8}});
  ExpectSegments(GenerateLog(o, 7), {{LogSegment::kStatic, 200, 0, 0.0}});
}

// ---- Noise-free readings ---------------------------------------------------------

// Static samples never see the motion (jitter keeps them inside their phase), so
// each reads exactly T_a g up + b_a, and the gyro b_g: the same operations on the
// same numbers, hence ==. up itself is u_k to rounding: each move aims at the
// nominal u_k from the simulated up, so the error does not accumulate; it is the
// rounding of one move's minimal rotation, exp/log round trip and quaternion
// products, a few eps each (1e-14 = 45 eps).
TEST(LogGeneratorTest, StaticSegmentsReadTheModel) {
  const LogOptions o = BaseOptions();
  const SyntheticLog log = GenerateLog(o, 7);
  const double g = o.gravity_mps2;
  for (const LogSegment& s : log.segments) {
    if (s.kind != LogSegment::kStatic) continue;
    const Eigen::Vector3d& u = o.positions.directions[s.position];
    EXPECT_LE((s.up - u).norm(), 1e-14) << "segment at " << s.begin;
    const Eigen::Vector3d accel = o.accelerometer.model.Forward(g * s.up);
    const Eigen::Vector3d nominal =
        o.accelerometer.model.T() * (g * u) + o.accelerometer.model.bias();
    EXPECT_LE((accel - nominal).norm(), 1e-13 * g);
    for (std::int64_t k = s.begin; k < s.end; ++k) {
      ASSERT_EQ(log.accelerometer[k], accel) << "sample " << k;
      ASSERT_EQ(log.gyroscope[k], o.gyroscope.model.bias()) << "sample " << k;
    }
  }
}

// The table turns about up: the gyro reads T_g w up + b_g, the accelerometer the
// rest reading T_a g up + b_a throughout (==, as above).
TEST(LogGeneratorTest, RotatingSegmentsReadTheTableRate) {
  const LogOptions o = TurntableOptions();
  const SyntheticLog log = GenerateLog(o, 7);
  int rotating = 0;
  for (const LogSegment& s : log.segments) {
    if (s.kind != LogSegment::kRotating) continue;
    ++rotating;
    EXPECT_LE((s.up - o.positions.directions[s.position]).norm(), 1e-14);
    const Eigen::Vector3d gyro = o.gyroscope.model.Forward(s.rate_radps * s.up);
    const Eigen::Vector3d accel = o.accelerometer.model.Forward(o.gravity_mps2 * s.up);
    for (std::int64_t k = s.begin; k < s.end; ++k) {
      ASSERT_EQ(log.gyroscope[k], gyro) << "sample " << k;
      ASSERT_EQ(log.accelerometer[k], accel) << "sample " << k;
    }
  }
  EXPECT_EQ(rotating, 12);
}

// ---- Sample times ------------------------------------------------------------------

// d_k = t_k fs - k is uniform on (-j, j): |d_k| <= j (up to the rounding of
// (k + d) / fs * fs - k, below 1e-12 for k < 1e4), increasing times, and the
// moments of U(-j, j) within 5 standard errors over n samples: E d = 0 (sd
// j / sqrt 3), E d^2 = j^2 / 3 (sd of d^2: sqrt(4/45) j^2).
TEST(LogGeneratorTest, SampleTimesIncreaseAndTheJitterStaysWithinItsBound) {
  const LogOptions o = BaseOptions();
  const SyntheticLog log = GenerateLog(o, 7);
  const double j = o.motion.timestamp_jitter, n = static_cast<double>(log.t.size());
  double sum = 0.0, sum_squares = 0.0, largest = 0.0;
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    if (k > 0) {
      ASSERT_LT(log.t[k - 1], log.t[k]) << "sample " << k;
    }
    const double d = log.t[k] * o.sample_rate_hz - static_cast<double>(k);
    ASSERT_LE(std::abs(d), j + 1e-12) << "sample " << k;
    sum += d;
    sum_squares += d * d;
    largest = std::max(largest, std::abs(d));
  }
  EXPECT_GT(largest, 0.99 * j);  // P(all of n below) = 0.99^n, n = 2500
  EXPECT_LE(std::abs(sum / n), 5.0 * j / std::sqrt(3.0 * n));
  EXPECT_LE(std::abs(sum_squares / n - j * j / 3.0),
            5.0 * std::sqrt(4.0 / 45.0) * j * j / std::sqrt(n));
}

TEST(LogGeneratorTest, WithoutJitterTheTimesAreTheSampleGrid) {
  LogOptions o = BaseOptions();
  o.motion.timestamp_jitter = 0.0;
  const SyntheticLog log = GenerateLog(o, 7);
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    ASSERT_EQ(log.t[k], static_cast<double>(k) / 100.0) << "sample " << k;
  }
}

// Every sample is the truth at its own, jittered time (==: the same operations),
// and the jitter matters: in the moves the truth at k / fs differs by up to
// |w'| 0.45 / fs, here over 1e-3 rad/s.
TEST(LogGeneratorTest, ReadingsAreTheTruthAtTheJitteredTimes) {
  const LogOptions o = BaseOptions();
  const SyntheticLog log = GenerateLog(o, 7);
  const LogTrajectory trajectory(o, 7);
  ASSERT_EQ(static_cast<std::size_t>(trajectory.num_samples()), log.t.size());
  double largest_shift = 0.0;
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    const LogState state = trajectory.At(log.t[k]);
    ASSERT_EQ(log.accelerometer[k],
              o.accelerometer.model.Forward(state.specific_force_mps2));
    ASSERT_EQ(log.gyroscope[k], o.gyroscope.model.Forward(state.rate_radps));
    const LogState on_grid = trajectory.At(static_cast<double>(k) / o.sample_rate_hz);
    largest_shift =
        std::max(largest_shift, (on_grid.rate_radps - state.rate_radps).norm());
  }
  EXPECT_GT(largest_shift, 1e-3);
}

// A mounting rotation turns what both sensors read by R_m^T (M1): noise-free, every
// sample is the model's reading of R_m^T f_b and R_m^T w_b (the generator's own
// expressions, so ==), at a static face l_a = T R_m^T g u + b to rounding; the
// motion and the times are those of the unmounted log.
TEST(LogGeneratorTest, MountingRotationTurnsBothSensors) {
  LogOptions o = BaseOptions();
  o.mounting_rotation_rad = DegToRad(0.8) * Eigen::Vector3d(0.6, -0.5, 0.6).normalized();
  const SyntheticLog log = GenerateLog(o, 7);
  const SyntheticLog unmounted = GenerateLog(BaseOptions(), 7);
  const LogTrajectory trajectory(o, 7);
  ASSERT_EQ(log.t, unmounted.t);
  const Eigen::Matrix3d Rt =
      estimators::MountingMatrix(o.mounting_rotation_rad).transpose();
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    const LogState state = trajectory.At(log.t[k]);
    ASSERT_EQ(log.accelerometer[k],
              o.accelerometer.model.Forward(Rt * state.specific_force_mps2));
    ASSERT_EQ(log.gyroscope[k], o.gyroscope.model.Forward(Rt * state.rate_radps));
  }
  const LogSegment& face = log.segments.front();
  const Eigen::Vector3d u = o.positions.directions[face.position];
  const Eigen::Vector3d expected = estimators::MountedForward(
      o.accelerometer.model, o.mounting_rotation_rad, o.gravity_mps2 * u);
  EXPECT_LE((log.accelerometer[face.begin] - expected).norm(), 1e-13 * o.gravity_mps2);
  EXPECT_GT((log.accelerometer[face.begin] - unmounted.accelerometer[face.begin]).norm(),
            0.1);  // 0.8 deg of g: not vacuous
  o.mounting_rotation_rad.x() = std::nan("");
  EXPECT_THROW(LogTrajectory(o, 7), LogOptionsError);
}

// ---- The misfits of a real IMU -----------------------------------------------------

// Each misfit on its own, noise-free: the gyro reads the truth at t_k + dt with the
// Earth's rate turned into the body, then clipped to the full scale. The bits are
// the model's (the same expressions as the generator); off, a misfit changes nothing.
TEST(LogGeneratorTest, MisfitsAreTheEarthRateTheStreamOffsetAndTheRails) {
  const LogOptions clean = BaseOptions();
  const LogTrajectory trajectory(clean, 7);
  const SyntheticLog base = GenerateLog(clean, 7);
  LogOptions o = clean;
  o.misfits.latitude_rad = DegToRad(48.0);
  o.misfits.gyroscope_time_offset_s = -0.03;
  o.misfits.gyroscope_full_scale_radps = 1.0;
  const SyntheticLog log = GenerateLog(o, 7);
  ASSERT_EQ(log.t, base.t);
  EXPECT_TRUE(SameBits(log.accelerometer, base.accelerometer));
  const Eigen::Vector3d earth =
      kEarthRateRadPerS *
      Eigen::Vector3d(std::cos(DegToRad(48.0)), 0.0, std::sin(DegToRad(48.0)));
  int clipped = 0;
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    const LogState s = trajectory.At(log.t[k] - 0.03);
    const Eigen::Vector3d expected =
        o.gyroscope.model.Forward(s.rate_radps + s.attitude.conjugate() * earth)
            .cwiseMax(-1.0)
            .cwiseMin(1.0);
    ASSERT_EQ(log.gyroscope[k], expected) << k;
    clipped += log.gyroscope[k].cwiseAbs().maxCoeff() == 1.0 ? 1 : 0;
  }
  EXPECT_GT(clipped, 10);  // the moves reach 1 rad/s
  // At rest the Earth's rate is there: 7.3e-5 rad/s, far above the rounding.
  const Eigen::Vector3d at_rest = log.gyroscope[0] - base.gyroscope[0];
  EXPECT_NEAR(at_rest.norm(), kEarthRateRadPerS, 2e-6);  // SF up to 2 %
  LogOptions off = clean;
  off.misfits.gyroscope_time_offset_s = 0.0;
  EXPECT_TRUE(SameBits(GenerateLog(off, 7).gyroscope, base.gyroscope));
}

// ---- The gyro is the derivative of the attitude -----------------------------------

// Central differences of q(t) at 20 times inside the moves: (Log(q(t)^-1 q(t+h)) -
// Log(q(t)^-1 q(t-h))) / (2h) = w_b + O(h^2 |w'''|). With h = 1e-5 s the
// truncation is below 1e-10 * max|w'''| / 6 (|w'''| < 1e3 rad/s^4 here) and the
// rounding of q and of t (t < 40 s: ulp 7e-15, times |w| < 5 rad/s) below
// 1e-13 / h = 1e-8: tolerance 1e-7 rad/s.
TEST(LogGeneratorTest, BodyRateIsTheDerivativeOfTheAttitude) {
  const LogTrajectory trajectory(BaseOptions(), 7);
  const double h = 1e-5;
  int checked = 0;
  for (const LogSegment& s : trajectory.segments()) {
    if (s.kind != LogSegment::kMoving) continue;
    for (double fraction : {0.1, 0.37, 0.5, 0.81}) {
      const double t = (static_cast<double>(s.begin) - 0.5 +
                        fraction * static_cast<double>(s.end - s.begin)) /
                       100.0;
      const Eigen::Quaterniond q = trajectory.At(t).attitude;
      const Eigen::AngleAxisd ahead(q.conjugate() * trajectory.At(t + h).attitude);
      const Eigen::AngleAxisd behind(q.conjugate() * trajectory.At(t - h).attitude);
      const Eigen::Vector3d difference =
          (ahead.angle() * ahead.axis() - behind.angle() * behind.axis()) / (2.0 * h);
      const Eigen::Vector3d rate = trajectory.At(t).rate_radps;
      EXPECT_GT(rate.norm(), 0.1);  // the move is under way
      EXPECT_LE((difference - rate).norm(), 1e-7) << "t = " << t;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 20);
}

// q <- q + H/6 (k1 + 2 k2 + 2 k3 + k4), k = q (0, w) / 2, the rate at t, t + H/2
// (twice) and t + H: RK4 on the quaternion with H = 2 / fs, the rates read from
// samples i, i + 1, i + 2 of the ideal gyro.
Eigen::Quaterniond IntegrateGyro(const SyntheticLog& log, std::int64_t first,
                                 std::int64_t last, double fs) {
  const double step = 2.0 / fs;
  const auto derivative = [](const Eigen::Quaterniond& q, const Eigen::Vector3d& w) {
    Eigen::Quaterniond rate = q * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
    rate.coeffs() *= 0.5;
    return rate.coeffs();
  };
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (std::int64_t i = first; i < last; i += 2) {
    const Eigen::Vector3d &w0 = log.gyroscope[i], &w1 = log.gyroscope[i + 1],
                          &w2 = log.gyroscope[i + 2];
    const Eigen::Vector4d k1 = derivative(q, w0);
    const Eigen::Vector4d k2 =
        derivative(Eigen::Quaterniond(q.coeffs() + 0.5 * step * k1), w1);
    const Eigen::Vector4d k3 =
        derivative(Eigen::Quaterniond(q.coeffs() + 0.5 * step * k2), w1);
    const Eigen::Vector4d k4 = derivative(Eigen::Quaterniond(q.coeffs() + step * k3), w2);
    q.coeffs() += (step / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    q.normalize();
  }
  return q;
}

struct IntegrationErrors {
  double attitude = 0.0;  // largest over the moves [rad]
  double up = 0.0;        // |r^-1 up_k - up_{k+1}|, largest over the moves
};

// Each move [b, e) integrated from sample b - 1 to e + 1 (both at rest: the whole
// motion span, an even number of intervals), against the trajectory's own relative
// attitude and the dwells' up.
IntegrationErrors IntegrateMoves(double fs) {
  LogOptions o = BaseOptions();
  o.positions = MakePositionSet("cube26");
  o.accelerometer.model = o.gyroscope.model = CalibrationModel();
  o.motion.timestamp_jitter = 0.0;
  o.motion.initial_static_s = 0.0;
  o.samples_per_position = 4;
  o.sample_rate_hz = fs;
  const SyntheticLog log = GenerateLog(o, 11);
  const LogTrajectory trajectory(o, 11);
  IntegrationErrors errors;
  for (std::size_t i = 1; i + 1 < log.segments.size(); ++i) {
    const LogSegment& s = log.segments[i];
    if (s.kind != LogSegment::kMoving) continue;
    const std::int64_t first = s.begin - 1, last = s.end + 1;
    const Eigen::Quaterniond r = IntegrateGyro(log, first, last, fs);
    const Eigen::Quaterniond truth = trajectory.At(log.t[first]).attitude.conjugate() *
                                     trajectory.At(log.t[last]).attitude;
    errors.attitude = std::max(errors.attitude, AngleBetween(truth, r));
    const Eigen::Vector3d up = r.conjugate() * log.segments[i - 1].up;
    errors.up = std::max(errors.up, (up - log.segments[i + 1].up).norm());
  }
  return errors;
}

// RK4's global error is O(H^4), also across the rest-move boundaries, where the
// rate and its first two derivatives are continuous (header). For a rotation about
// a fixed axis it is the Simpson error of the angle, D H^4 / 2880 max|theta^(5)|
// = 3.5 theta (H / D)^4 for (S7) (max|s^(5)| = 10080): 6.9e-9 rad for theta = pi at
// H = 0.01 s, D = 2 s. The wobble and the twist add terms of the same order that
// this estimate does not bound; measured over the 25 moves of cube26 (seed 11):
// 1.3e-8 rad at 200 Hz, 8.3e-10 at 400 Hz. Bound 1e-7 rad (the up error is at most
// the attitude error, plus rounding), and the order: at twice the rate (the same
// path: its variates do not depend on fs) the error falls 16-fold, within 25%. A
// rate that is not the exact derivative of the attitude (a difference quotient)
// stops at a lower order, and so does a rate with a kink where a move meets a rest:
// a minimum-jerk angle with a raised-cosine wobble gives 2.5e-5 rad and a ratio of 4.
TEST(LogGeneratorTest, GyroIntegratedOverEachMoveCarriesUpToTheNextPosition) {
  const IntegrationErrors coarse = IntegrateMoves(200.0);
  const IntegrationErrors fine = IntegrateMoves(400.0);
  EXPECT_LE(coarse.attitude, 1e-7);
  EXPECT_LE(coarse.up, 1e-7);
  EXPECT_GT(coarse.attitude, 0.0);
  EXPECT_NEAR(coarse.attitude / fine.attitude, 16.0, 4.0)
      << "coarse " << coarse.attitude << ", fine " << fine.attitude;
}

// ---- Known-angle turns ---------------------------------------------------------------

// The six faces with a full turn about each axis (both senses): after the dwell at the
// first face along each axis, turn, rest, turn back, rest; each turn's true rate is
// about its axis alone and integrates to theta e_c (Simpson on 20x the sample rate:
// error ~1e-12), gravity does not move in the body during it, and the attitude
// after it is the one before.
TEST(LogGeneratorTest, KnownAngleTurnsAreAboutTheFixtureAxesByTheirAngle) {
  LogOptions o = BaseOptions();
  o.known_angle_turns =
      LogTurns{.angle_rad = 2.0 * std::numbers::pi, .turn_s = 3.0, .both_senses = true};
  const LogTrajectory trajectory(o, 5);
  std::vector<LogSegment> turns;
  for (const LogSegment& g : trajectory.segments()) {
    if (g.kind == LogSegment::kTurn) turns.push_back(g);
  }
  ASSERT_EQ(turns.size(), 6u);
  const double fs = o.sample_rate_hz;
  for (std::size_t i = 0; i < turns.size(); ++i) {
    const LogSegment& g = turns[i];
    const int axis = static_cast<int>(i / 2);
    const double sense = i % 2 == 0 ? 1.0 : -1.0;
    EXPECT_EQ(g.end - g.begin, 300);
    EXPECT_EQ(g.position, 2 * axis) << "the first face along the axis";
    const double t0 = (static_cast<double>(g.begin) - 0.5) / fs;
    const double t1 = (static_cast<double>(g.end) - 0.5) / fs;
    const int n = 20 * static_cast<int>(g.end - g.begin);  // even
    const double h = (t1 - t0) / n;
    Eigen::Vector3d integral = Eigen::Vector3d::Zero();
    for (int k = 0; k <= n; ++k) {
      const double w = (k == 0 || k == n) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
      integral += w * trajectory.At(t0 + k * h).rate_radps;
    }
    integral *= h / 3.0;
    const Eigen::Vector3d expected =
        sense * 2.0 * std::numbers::pi * Eigen::Vector3d::Unit(axis);
    EXPECT_LT((integral - expected).norm(), 1e-9) << "turn " << i;
    const LogState start = trajectory.At(t0 + 1e-9),
                   middle = trajectory.At(0.5 * (t0 + t1));
    EXPECT_LT((middle.specific_force_mps2 - start.specific_force_mps2).norm(), 1e-9);
    EXPECT_LT(AngleBetween(trajectory.At(t0).attitude, trajectory.At(t1).attitude), 1e-9);
  }
}

TEST(LogGeneratorTest, KnownAngleTurnsNeedAPositionAlongEachAxis) {
  LogOptions o = BaseOptions();
  o.positions = MakePositionSet("fibonacci:8");
  o.known_angle_turns = LogTurns{};
  try {
    LogTrajectory(o, 5);
    ADD_FAILURE() << "turned about an axis without a position along it";
  } catch (const LogOptionsError& e) {
    EXPECT_EQ(e.member(), "known_angle_turns");
    EXPECT_NE(std::string(e.what()).find("along the fixture's x axis"), std::string::npos)
        << e.what();
  }
  o = BaseOptions();
  o.known_angle_turns = LogTurns{.angle_rad = 0.0};
  EXPECT_THROW(LogTrajectory(o, 5), LogOptionsError);
  o.known_angle_turns = LogTurns{.turn_s = 0.0};
  EXPECT_THROW(LogTrajectory(o, 5), LogOptionsError);
}

// ---- Determinism --------------------------------------------------------------------

TEST(LogGeneratorTest, SameSeedSameBitsAnotherSeedAnotherWobble) {
  LogOptions o = BaseOptions();
  o.accelerometer.noise.white_sigma = 0.01;
  o.gyroscope.noise.white_sigma = 0.001;
  const SyntheticLog a = GenerateLog(o, 7), b = GenerateLog(o, 7);
  EXPECT_EQ(std::memcmp(a.t.data(), b.t.data(), a.t.size() * sizeof(double)), 0);
  EXPECT_TRUE(SameBits(a.accelerometer, b.accelerometer));
  EXPECT_TRUE(SameBits(a.gyroscope, b.gyroscope));
  o.accelerometer.noise = o.gyroscope.noise = NoiseModel();
  const SyntheticLog one = GenerateLog(o, 7), other = GenerateLog(o, 8);
  double largest_gyro_difference = 0.0;
  for (const LogSegment& s : one.segments) {
    for (std::int64_t k = s.begin; k < s.end; ++k) {
      const double d = (one.gyroscope[k] - other.gyroscope[k]).norm();
      if (s.kind == LogSegment::kMoving) {
        largest_gyro_difference = std::max(largest_gyro_difference, d);
      } else {
        ASSERT_EQ(d, 0.0) << "sample " << k;  // at rest: b_g in both
      }
    }
  }
  EXPECT_GT(largest_gyro_difference, 0.1);  // rad/s: another wobble and twist
}

// ---- Noise -------------------------------------------------------------------------

NoiseModel EveryProcess(double scale) {
  NoiseModel n;
  n.white_sigma = 2.0 * scale;
  n.bias_instability_sigma = scale;
  n.bias_instability_tau_s = 5.0;
  n.random_walk_per_sqrt_s = 0.3 * scale;
  n.turn_on_sigma = 3.0 * scale;
  n.quantization_step = 0.5 * scale;
  return n;
}

// In a static segment the true reading mu is constant, so the log there is
// GenerateNoiseSeries(true_reading = mu) of length L, sample for sample: the same
// RawSampler window through the whole log, motion included (==). The log is drawn in
// pieces of kLogChunk samples, its three axes in lockstep; with 1000-sample dwells
// the log is 3.6 pieces long and dwells straddle the pieces' seams.
TEST(LogGeneratorTest, NoiseIsTheRawSeriesOfTheWholeLog) {
  LogOptions o = BaseOptions();
  o.samples_per_position = 1000;
  o.accelerometer.noise = EveryProcess(0.01);
  o.gyroscope.noise = EveryProcess(0.001);
  const SyntheticLog log = GenerateLog(o, 7);
  const SyntheticLog clean = [&] {
    LogOptions c = o;
    c.accelerometer.noise = c.gyroscope.noise = NoiseModel();
    return GenerateLog(c, 7);
  }();
  std::vector<double> series(log.t.size());
  for (SensorKind sensor : {SensorKind::kAccelerometer, SensorKind::kGyroscope}) {
    const bool accel = sensor == SensorKind::kAccelerometer;
    const auto& noisy = accel ? log.accelerometer : log.gyroscope;
    const auto& truth = accel ? clean.accelerometer : clean.gyroscope;
    ASSERT_GT(log.t.size(), 3 * kLogChunk);
    for (const LogSegment& s : log.segments) {
      if (s.kind != LogSegment::kStatic) continue;
      for (int axis = 0; axis < 3; ++axis) {
        const NoiseSeriesOptions options{
            sensor, accel ? o.accelerometer.noise : o.gyroscope.noise, o.sample_rate_hz,
            axis, truth[s.begin][axis]};
        GenerateNoiseSeries(options, 7, 0, series);
        for (std::int64_t k = s.begin; k < s.end; ++k) {
          ASSERT_EQ(noisy[k][axis], series[k]) << "sample " << k << ", axis " << axis;
        }
      }
    }
  }
}

// The pieces follow one another, each at most kLogChunk samples, and together are the
// log GenerateLog returns.
TEST(LogGeneratorTest, ThePiecesCoverTheLogInOrder) {
  LogOptions o = BaseOptions();
  o.samples_per_position = 1000;
  o.accelerometer.noise = EveryProcess(0.01);
  LogGenerator generator(o, 7);
  const SyntheticLog log = GenerateLog(o, 7);
  std::int64_t next = 0;
  while (const std::optional<LogChunk> c = generator.Next()) {
    ASSERT_EQ(c->first, next);
    ASSERT_LE(c->t.size(), kLogChunk);
    ASSERT_EQ(c->accelerometer.size(), c->t.size());
    for (std::size_t k = 0; k < c->t.size(); ++k) {
      const auto i = static_cast<std::size_t>(next) + k;
      ASSERT_EQ(c->t[k], log.t[i]);
      ASSERT_EQ(c->accelerometer[k], log.accelerometer[i]);
      ASSERT_EQ(c->gyroscope[k], log.gyroscope[i]);
    }
    next += static_cast<std::int64_t>(c->t.size());
  }
  EXPECT_EQ(next, generator.num_samples());
  EXPECT_EQ(static_cast<std::size_t>(next), log.t.size());
  EXPECT_FALSE(generator.Next());
}

// The sample sd of n = 4000 samples of white noise has relative sd
// 1/sqrt(2 (n - 1)) = 1.1%: within 5 of them, 5.6%.
TEST(LogGeneratorTest, StaticSampleSdMatchesTheWhiteSigma) {
  LogOptions o = BaseOptions();
  o.samples_per_position = 4000;
  o.positions = MakePositionSet("six");
  o.accelerometer.noise.white_sigma = 0.02;
  o.gyroscope.noise.white_density_per_sqrt_hz = 1e-4;  // sigma_d = 1e-4 sqrt(100)
  const SyntheticLog log = GenerateLog(o, 7);
  const LogSegment& s = log.segments[3];  // the dwell at -x
  const double n = static_cast<double>(s.end - s.begin);
  ASSERT_EQ(n, 4000.0);
  for (bool accel : {true, false}) {
    const auto& readings = accel ? log.accelerometer : log.gyroscope;
    const double sigma = accel ? 0.02 : 1e-3;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_squares = sum;
    for (std::int64_t k = s.begin; k < s.end; ++k) {
      sum += readings[k];
      sum_squares += readings[k].cwiseAbs2();
    }
    const Eigen::Vector3d mean = sum / n;
    for (int axis = 0; axis < 3; ++axis) {
      const double variance = (sum_squares[axis] - n * mean[axis] * mean[axis]) / (n - 1);
      EXPECT_NEAR(std::sqrt(variance) / sigma, 1.0, 5.0 / std::sqrt(2.0 * (n - 1)))
          << (accel ? "accelerometer" : "gyroscope") << " axis " << axis;
    }
  }
}

TEST(LogGeneratorTest, QuantizationRoundsEveryReading) {
  LogOptions o = BaseOptions();
  o.accelerometer.noise.quantization_step = 1.0 / 1024.0;  // a power of 2: exact
  o.gyroscope.noise.quantization_step = 1.0 / 4096.0;
  const SyntheticLog log = GenerateLog(o, 7);
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      const double a = log.accelerometer[k][axis] * 1024.0;
      const double g = log.gyroscope[k][axis] * 4096.0;
      ASSERT_EQ(a, std::round(a)) << "sample " << k;
      ASSERT_EQ(g, std::round(g)) << "sample " << k;
    }
  }
}

// ---- Options ------------------------------------------------------------------------

TEST(LogGeneratorTest, InvalidOptionsNameTheField) {
  const std::vector<std::pair<std::function<void(LogOptions&)>, std::string>> cases = {
      {[](LogOptions& o) { o.positions.directions.clear(); },
       "LogOptions.positions = 'six' (empty)"},
      {[](LogOptions& o) {
         o.positions.directions[2] = {1.0, 1.0, 0.0};
       },
       "LogOptions.positions.directions[2] = (1, 1, 0)"},
      {[](LogOptions& o) { o.samples_per_position = 0; },
       "LogOptions.samples_per_position = 0: must be >= 1"},
      {[](LogOptions& o) { o.misfits.latitude_rad = 2.0; },
       "LogOptions.misfits.latitude_rad = 2: must be in [-pi/2, pi/2]"},
      {[](LogOptions& o) { o.misfits.gyroscope_time_offset_s = 1.5; },
       "LogOptions.misfits.gyroscope_time_offset_s = 1.5: must be finite and in [-1, 1] "
       "s"},
      {[](LogOptions& o) { o.misfits.gyroscope_full_scale_radps = 0.0; },
       "LogOptions.misfits.gyroscope_full_scale_radps = 0: must be finite and > 0"},
      {[](LogOptions& o) { o.sample_rate_hz = -1.0; },
       "LogOptions.sample_rate_hz = -1: must be finite and > 0"},
      {[](LogOptions& o) { o.gravity_mps2 = 0.0; },
       "LogOptions.gravity_mps2 = 0: must be finite and > 0"},
      {[](LogOptions& o) { o.turntable_rate_radps = 0.0; },
       "LogOptions.turntable_rate_radps = 0: must be finite and non-zero"},
      {[](LogOptions& o) { o.both_directions = true; },
       "LogOptions.both_directions = true: needs turntable_rate_radps"},
      {[](LogOptions& o) { o.motion.initial_static_s = -2.0; },
       "LogOptions.motion.initial_static_s = -2: must be finite and >= 0"},
      {[](LogOptions& o) { o.motion.motion_s = 0.0; },
       "LogOptions.motion.motion_s = 0: must be finite and > 0"},
      {[](LogOptions& o) { o.motion.motion_s = 0.004; },
       "LogOptions.motion.motion_s = 0.004: must round to at least one sample"},
      {[](LogOptions& o) { o.motion.handheld_rad = NAN; },
       "LogOptions.motion.handheld_rad = nan: must be finite and >= 0"},
      {[](LogOptions& o) { o.motion.twist_rad = -1.0; },
       "LogOptions.motion.twist_rad = -1: must be finite and >= 0"},
      {[](LogOptions& o) { o.motion.timestamp_jitter = 0.5; },
       "LogOptions.motion.timestamp_jitter = 0.5: must be in [0, 0.45]"},
      {[](LogOptions& o) { o.motion.initial_static_s = 3e7; },
       "LogOptions.motion.initial_static_s = 3e+07: gives more than 2^31 - 1 samples"},
      {[](LogOptions& o) { o.samples_per_position = 400000000; }, "the log would have"},
      {[](LogOptions& o) { o.gyroscope.noise.white_sigma = -1.0; },
       "LogOptions.gyroscope.noise.white_sigma = -1"},
      {[](LogOptions& o) { o.accelerometer.noise.bias_instability_sigma = 1.0; },
       "LogOptions.accelerometer.noise.bias_instability_tau_s = 0"},
  };
  for (const auto& [mutate, expected] : cases) {
    LogOptions o = BaseOptions();
    mutate(o);
    const std::string message = InvalidArgumentMessage([&] { GenerateLog(o, 7); });
    EXPECT_NE(message.find(expected), std::string::npos)
        << "expected \"" << expected << "\" in \"" << message << "\"";
  }
  EXPECT_NE(InvalidArgumentMessage([] { GenerateLog(BaseOptions(), 1ull << 32); }), "");
}

// The range errors of a member carry it, its value and the constraint apart, for a
// caller that names the setting the member came from.
TEST(LogGeneratorTest, ARangeErrorCarriesItsMember) {
  LogOptions o = BaseOptions();
  o.motion.motion_s = 0.004;
  try {
    GenerateLog(o, 7);
    ADD_FAILURE() << "no LogOptionsError";
  } catch (const LogOptionsError& e) {
    EXPECT_EQ(e.member(), "motion.motion_s");
    EXPECT_EQ(e.value(), "0.004");
    EXPECT_EQ(e.constraint().rfind("must round to at least one sample", 0), 0u);
  }
  o = BaseOptions();
  o.samples_per_position = 400000000;
  try {
    GenerateLog(o, 7);
    ADD_FAILURE() << "no LogOptionsError";
  } catch (const LogOptionsError& e) {
    EXPECT_EQ(e.member(), "positions");
  }
}

}  // namespace
}  // namespace mpcal::sim::testing
