// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/gyro/known_angle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "estimators/gyro/segment_integral.h"
#include "estimators/model/so3.h"
#include "tests/estimators/test_util.h"

namespace mpcal::estimators {
namespace {

constexpr double kPi = std::numbers::pi;

// A gyroscope held ~1.5 deg rotated in its fixture (rho), with the paper's errors.
GyroFrameModel Truth() {
  return GyroFrameModel(
      CalibrationModel::FromParts({0.012, -0.008, 0.02}, {0.02, -0.013, 0.007},
                                  {0.003, -0.002, 0.004}),
      Eigen::Vector3d(0.015, -0.02, 0.025));
}

// N(0, 1) by Box-Muller from a fixed-seed mt19937_64 (whose output the standard
// specifies; the std distributions are not specified).
class Normals {
 public:
  explicit Normals(std::uint64_t seed) : engine_(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1p-53;
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }
  Eigen::Vector3d Vector() { return {(*this)(), (*this)(), (*this)()}; }

 private:
  std::mt19937_64 engine_;
};

// A six-face session's design: six rests of 10 s at 100 Hz, then a turn of 4 s about
// each fixture axis (and with both senses a second, back), times jittered by +-10 %.
struct Session {
  bool both_senses = false;
  double sigma = 0.005;  // [rad/s] per sample
  double fs = 100.0;
};

// The fixture-frame rate of the S7 turn (segment_integral_test.cc) at t in [0, D].
double TurnRate(double theta, double duration, double t) {
  const double tau = std::clamp(t / duration, 0.0, 1.0);
  const double u = tau * (1.0 - tau);
  return theta * 140.0 * u * u * u / duration;
}

struct Turn {
  int axis;
  double angle;
};
std::vector<Turn> Turns(const Session& s) {
  std::vector<Turn> turns;
  for (int axis = 0; axis < 3; ++axis) {
    turns.push_back({axis, 2.0 * kPi});
    if (s.both_senses) turns.push_back({axis, -2.0 * kPi});
  }
  return turns;
}

// The session's data from the truth, with noise of `normals` (none: noise-free).
// exact_angles: each turn's angle is the trapezoid of its own true rates, so that
// the data hold no discretisation error (the noise-free recovery is then exact).
KnownAngleData Data(const Session& s, const GyroFrameModel& truth, Normals* normals,
                    bool exact_angles) {
  std::mt19937_64 clock(3);  // the jitter: one design for every trial
  KnownAngleData data;
  data.gyroscope_sigma = s.sigma;
  const auto noise = [&] {
    return normals ? Eigen::Vector3d(s.sigma * normals->Vector())
                   : Eigen::Vector3d::Zero();
  };
  const Eigen::Vector3d at_rest = truth.Forward(Eigen::Vector3d::Zero());
  for (int k = 0; k < 6; ++k) {
    const int n = static_cast<int>(10.0 * s.fs);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) sum += at_rest + noise();
    data.rests.push_back({.mean = sum / n, .samples = n});
  }
  const double duration = 4.0;
  const int steps = static_cast<int>(duration * s.fs);
  for (const Turn& turn : Turns(s)) {
    KnownAngleRotation r{
        .t = {}, .readings = {}, .axis = turn.axis, .angle_rad = turn.angle};
    std::vector<Eigen::Vector3d> rates;
    for (int k = 0; k <= steps; ++k) {
      const double u = static_cast<double>(clock() >> 11) * 0x1p-53;
      const double d = (k == 0 || k == steps) ? 0.0 : 0.1 * (2.0 * u - 1.0);
      const double t = (k + d) / s.fs;
      const Eigen::Vector3d w =
          TurnRate(turn.angle, duration, t) * Eigen::Vector3d::Unit(turn.axis);
      r.t.push_back(t);
      rates.push_back(w);
      r.readings.push_back(truth.Forward(w) + noise());
    }
    if (exact_angles) r.angle_rad = TrapezoidIntegral(r.t, rates)[turn.axis];
    data.rotations.push_back(std::move(r));
  }
  return data;
}

// Noise-free: the truth to rounding. The fit is a 4 x 4 solve per axis on sums of
// ~7000 terms of size ~1, and the LQ split: relative rounding ~1e-13, tolerance
// 1e-11. The guard: the truth is far from the ideal sensor (the zero start).
TEST(CalibrateGyroByKnownAngles, RecoversTheTruthWithoutNoise) {
  for (const bool both : {false, true}) {
    const Session session{.both_senses = both};
    const GyroEstimate e =
        CalibrateGyroByKnownAngles(Data(session, Truth(), nullptr, true));
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_GT(Truth().xi().cwiseAbs().maxCoeff(), 0.01);
    EXPECT_LT((e.xi - Truth().xi()).cwiseAbs().maxCoeff(), 1e-11) << "both " << both;
    EXPECT_LT(e.variance_factor, 1e-12);
    EXPECT_EQ(e.residuals, 3 * (6 + (both ? 6 : 3)));
  }
}

// With the angle 2 pi as the user gives it, the trapezoid's error (E) is the only
// misfit: at 100 Hz with jitter it is ~1e-4 rad of 2 pi, so SF within 1e-4 (E / 2 pi
// for 1.7e-4 rad, segment_integral.h; 3x margin of the bound's 2.7e-5).
TEST(CalibrateGyroByKnownAngles, NominalAnglesCostOnlyTheDiscretisationError) {
  const GyroEstimate e = CalibrateGyroByKnownAngles(Data({}, Truth(), nullptr, false));
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_LT((e.xi - Truth().xi()).cwiseAbs().maxCoeff(), 1e-4);
}

// (J) against central differences of p(xi_g) = (A e_x, A e_y, A e_z, b), at 20
// points from a fixed seed: h = cbrt(eps) max(1, |x|), truncation O(h^2) ~ 5e-11
// relative to the second derivatives (~1) of the LQ product; tolerance 1e-7.
TEST(KnownAngleJacobian, MatchesCentralDifferences) {
  std::mt19937_64 engine(11);
  const auto uniform = [&](double a) {
    return a * (2.0 * static_cast<double>(engine() >> 11) * 0x1p-53 - 1.0);
  };
  const auto p_of = [](const GyroParamVector& xi) {
    const GyroFrameModel m(xi);
    const Eigen::Matrix3d A = m.paper().T() * m.R().transpose();
    GyroParamVector p;
    for (int c = 0; c < 3; ++c) p.segment<3>(3 * c) = A.col(c);
    p.tail<3>() = m.paper().bias();
    return p;
  };
  for (int point = 0; point < 20; ++point) {
    GyroParamVector xi;
    for (int j = 0; j < kNumGyroParams; ++j) xi[j] = uniform(j < 3 ? 0.1 : 0.2);
    const GyroParamMatrix J = KnownAngleJacobian(GyroFrameModel(xi));
    for (int j = 0; j < kNumGyroParams; ++j) {
      const double h = std::cbrt(std::numeric_limits<double>::epsilon()) *
                       std::max(1.0, std::abs(xi[j]));
      GyroParamVector up = xi, down = xi;
      up[j] += h;
      down[j] -= h;
      const GyroParamVector numeric = (p_of(up) - p_of(down)) / (2.0 * h);
      EXPECT_LT((J.col(j) - numeric).cwiseAbs().maxCoeff(), 1e-7)
          << "point " << point << " column " << GyroParamName(j);
    }
  }
}

// Monte Carlo against the bound: M = 400 trials of each session. Each parameter's
// mean error within k sigma / sqrt(M) and its RMS within k RMS / sqrt(2 M) of the
// bound's sigma, k = 4.5 (fit_diagnostics_test: 7e-6 per check, ~50 checks); the
// mean sigma0^2 within k sqrt(2 / (dof M)) of 1.
TEST(CalibrateGyroByKnownAngles, SpreadMatchesTheBound) {
  constexpr int kTrials = 400;
  constexpr double k = 4.5;
  for (const bool both : {false, true}) {
    const Session session{.both_senses = both};
    const GyroParamMatrix bound =
        KnownAngleBound(Data(session, Truth(), nullptr, true), Truth());
    Normals normals(both ? 5 : 4);
    GyroParamVector sum = GyroParamVector::Zero(), sum2 = GyroParamVector::Zero();
    double vf = 0.0;
    int dof = 0;
    for (int trial = 0; trial < kTrials; ++trial) {
      const GyroEstimate e =
          CalibrateGyroByKnownAngles(Data(session, Truth(), &normals, true));
      ASSERT_TRUE(e.ok()) << e.message;
      const GyroParamVector err = e.xi - Truth().xi();
      sum += err;
      sum2 += err.cwiseProduct(err);
      vf += e.variance_factor;
      dof = e.residuals - kNumGyroParams;
    }
    for (int j = 0; j < kNumGyroParams; ++j) {
      const double sd = std::sqrt(bound(j, j));
      SCOPED_TRACE(::testing::Message() << GyroParamName(j) << " both " << both);
      EXPECT_LT(std::abs(sum[j] / kTrials), k * sd / std::sqrt(kTrials));
      EXPECT_NEAR(std::sqrt(sum2[j] / kTrials), sd, k * sd / std::sqrt(2.0 * kTrials));
    }
    EXPECT_NEAR(vf / kTrials, 1.0, k * std::sqrt(2.0 / (dof * kTrials)));
  }
}

// Turns both ways see the bias too: the bound of b is below the rests' alone.
TEST(KnownAngleBound, TurnsBothWaysAddToTheBias) {
  const GyroParamMatrix one = KnownAngleBound(Data({}, Truth(), nullptr, true), Truth());
  const GyroParamMatrix both =
      KnownAngleBound(Data({.both_senses = true}, Truth(), nullptr, true), Truth());
  for (int j = kBiasX; j <= kBiasZ; ++j) EXPECT_LT(both(j, j), one(j, j));
  for (int j = kSfX; j <= kSfZ; ++j) EXPECT_LT(both(j, j), one(j, j));
}

TEST(CalibrateGyroByKnownAngles, NamesAnAxisWithoutARotation) {
  KnownAngleData data = Data({}, Truth(), nullptr, true);
  data.rotations.pop_back();  // the z turn
  const GyroEstimate e = CalibrateGyroByKnownAngles(data);
  EXPECT_EQ(e.status, Status::kSingularDesign);
  EXPECT_NE(e.message.find("z axis"), std::string::npos) << e.message;
  testing::ExpectInvalidArgument([&] { KnownAngleBound(data, Truth()); }, "design");
}

TEST(CalibrateGyroByKnownAngles, WithoutRestsNeedsTurnsBothWays) {
  KnownAngleData one = Data({}, Truth(), nullptr, true);
  one.rests.clear();
  EXPECT_EQ(CalibrateGyroByKnownAngles(one).status, Status::kSingularDesign);
  KnownAngleData both = Data({.both_senses = true}, Truth(), nullptr, true);
  both.rests.clear();
  const GyroEstimate e = CalibrateGyroByKnownAngles(both);
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_LT((e.xi - Truth().xi()).cwiseAbs().maxCoeff(), 1e-11);
}

TEST(CalibrateGyroByKnownAngles, RefusesAFlippedAxis) {
  KnownAngleData data = Data({}, Truth(), nullptr, true);
  data.rotations[1].angle_rad = -data.rotations[1].angle_rad;
  const GyroEstimate e = CalibrateGyroByKnownAngles(data);
  EXPECT_EQ(e.status, Status::kInvalidInput);
  EXPECT_NE(e.message.find("sign"), std::string::npos) << e.message;
}

TEST(KnownAngleResiduals, VanishAtTheTruthWithoutNoise) {
  const KnownAngleData data = Data({}, Truth(), nullptr, true);
  const std::vector<KnownAngleResidual> r = KnownAngleResiduals(data, Truth());
  ASSERT_EQ(r.size(), 9u);
  for (const KnownAngleResidual& x : r) EXPECT_LT(x.chi2, 1e-16);
}

TEST(ValidateKnownAngleData, NamesTheBadField) {
  const KnownAngleData good = Data({}, Truth(), nullptr, true);
  const auto expect = [&](auto change, const std::string& field) {
    KnownAngleData d = good;
    change(d);
    testing::ExpectInvalidArgument([&] { ValidateKnownAngleData(d); }, field);
  };
  expect([](KnownAngleData& d) { d.gyroscope_sigma = 0.0; }, "gyroscope_sigma");
  expect([](KnownAngleData& d) { d.gyroscope_sigma = NAN; }, "gyroscope_sigma");
  expect([](KnownAngleData& d) { d.rests[2].samples = 0; }, "rests[2].samples");
  expect([](KnownAngleData& d) { d.rests[0].mean.x() = INFINITY; }, "rests[0].mean");
  expect([](KnownAngleData& d) { d.rotations[1].axis = 3; }, "rotations[1].axis");
  expect([](KnownAngleData& d) { d.rotations[0].angle_rad = 0.0; }, "angle_rad");
  expect([](KnownAngleData& d) { d.rotations[2].t.resize(1); }, "rotations[2].t");
  expect([](KnownAngleData& d) { d.rotations[2].readings.pop_back(); }, "readings");
  expect([](KnownAngleData& d) { d.rotations[0].t[5] = d.rotations[0].t[4]; }, "time 5");
  expect([](KnownAngleData& d) { d.rotations[0].readings[3].z() = NAN; }, "reading 3");
}

}  // namespace
}  // namespace mpcal::estimators
