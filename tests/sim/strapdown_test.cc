// SPDX-License-Identifier: BSD-3-Clause
#include "sim/strapdown.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "tests/sim/test_util.h"

namespace mpcal::sim::testing {
namespace {

using Eigen::Vector3d;
using estimators::CalibrationModel;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG = 9.80665;
constexpr double kMg = kG * 1e-3;

// Tilted, moving, turning: the case where every term of the scenario is present.
NavigationScenario TiltedTurning() {
  NavigationScenario s;
  s.speed_mps = 20.0;
  s.turn_rad = DegToRad(90.0);
  s.turn_rate_radps = DegToRad(30.0);
  s.mount_roll_rad = DegToRad(10.0);
  s.mount_pitch_rad = DegToRad(-5.0);
  return s;
}

// Sensors with errors of about one standard deviation of [Paper, Table 3].
CalibrationModel TableThreeAccelerometer() {
  return CalibrationModel::FromParts(Vector3d(3.3e-3, -3.3e-3, 2e-3),
                                     Vector3d(-2.0, -1.0, 0.5) * kMg,
                                     Vector3d(0.1, 0.05, -0.02) * kDeg);
}
CalibrationModel TableThreeGyroscope() {
  return CalibrationModel::FromParts(Vector3d(3.3e-3, -2e-3, 3.3e-3),
                                     Vector3d(0.25, -0.25, 0.2) * kDeg,
                                     Vector3d(0.02, -0.02, 0.01) * kDeg);
}

// dp at each duration for the uncalibrated Table 3 sensors (correction = identity).
std::vector<Vector3d> UncalibratedErrors(const std::vector<double>& durations,
                                         double max_step_s) {
  std::vector<Vector3d> errors(durations.size());
  StrapdownPositionErrors(TableThreeAccelerometer(), CalibrationModel(),
                          TableThreeGyroscope(), CalibrationModel(), TiltedTurning(),
                          durations, errors, max_step_s);
  return errors;
}

TEST(StrapdownTest, ExactCorrectionGivesNoError) {
  const std::vector<double> durations = {10.0, 60.0, 300.0};
  std::vector<Vector3d> errors(durations.size());
  StrapdownPositionErrors(TableThreeAccelerometer(), TableThreeAccelerometer(),
                          TableThreeGyroscope(), TableThreeGyroscope(), TiltedTurning(),
                          durations, errors);
  // Rounding only: the acceleration error is ~ eps g ~ 2e-15 m/s^2 per evaluation,
  // ~ 1e-10 m after 300 s of double integration (measured 1.1e-13, 3.8e-12, 9.5e-11 m).
  for (const Vector3d& dp : errors) EXPECT_LT(dp.norm(), 1e-9) << dp.transpose();
  // The guard: the same sensors uncalibrated are far off.
  EXPECT_GT(UncalibratedErrors(durations, 0.05)[0].norm(), 1.0);
}

TEST(StrapdownTest, HalvingTheStepChangesTheErrorByRoundingOnly) {
  const std::vector<double> durations = {10.0, 60.0, 300.0};
  const std::vector<Vector3d> coarse = UncalibratedErrors(durations, 0.05);
  const std::vector<Vector3d> fine = UncalibratedErrors(durations, 0.025);
  for (std::size_t i = 0; i < durations.size(); ++i) {
    // The header's truncation bound is 1.2e-11 m at 300 s (|dp| = 2.6e5 m), so the
    // change is rounding: measured 1.4e-14, 2.7e-15, 1.4e-15 of |dp| at 10, 60, 300 s.
    EXPECT_LT((coarse[i] - fine[i]).norm(), 1e-12 * fine[i].norm())
        << "dt = " << durations[i] << ": |dp| = " << fine[i].norm();
  }
}

TEST(StrapdownTest, ConvergesAtFourthOrderWithinTheStatedBound) {
  // Steps so large that truncation is far above rounding: |w_hat| h ~ 0.15 at 20 s.
  const std::vector<double> durations = {300.0};
  const Vector3d reference = UncalibratedErrors(durations, 0.05)[0];
  const double e20 = (UncalibratedErrors(durations, 20.0)[0] - reference).norm();
  const double e10 = (UncalibratedErrors(durations, 10.0)[0] - reference).norm();
  // Measured: 0.162 m and 1.01e-2 m (bounds 0.298 m, 1.86e-2 m), ratio 16.01.
  EXPECT_GT(e20 / e10, 14.0);  // 16 for an O(h^4) method
  EXPECT_LT(e20 / e10, 18.0);
  // The header's bound, with w_hat = the uncalibrated gyro's bias (its outage output).
  const double w = TableThreeGyroscope().bias().norm();
  const double f = kG * 1.01;  // |f_hat_b| <= g (1 + max SF) + |b_a|
  for (const auto& [h, e] : {std::pair{20.0, e20}, std::pair{10.0, e10}}) {
    const double bound =
        300.0 * std::pow(h, 4) * std::pow(w, 3) * f / 720.0 * (1.0 + 300.0 * w / 8.0);
    EXPECT_LT(e, bound) << "h = " << h;
  }
}

TEST(StrapdownTest, MatchesTheClosedFormTiltOfAGyroBias) {
  // Level, at rest; the uncalibrated gyro reads b about y, so C_hat(t) = Ry(b t) and
  // C_hat f_n = g (sin bt, 0, cos bt): integrated twice,
  //   dp_x = g (t - sin(bt)/b) / b,   dp_z = g ((1 - cos bt)/b^2 - t^2/2).
  const double b = 1e-3;  // [rad/s]; b t = 0.3 rad at 300 s, far from linear
  const CalibrationModel gyro = CalibrationModel::FromParts(
      Vector3d::Zero(), Vector3d(0.0, b, 0.0), Vector3d::Zero());
  const std::vector<double> durations = {10.0, 60.0, 300.0};
  std::vector<Vector3d> errors(durations.size());
  StrapdownPositionErrors(CalibrationModel(), CalibrationModel(), gyro,
                          CalibrationModel(), NavigationScenario(), durations, errors);
  for (std::size_t i = 0; i < durations.size(); ++i) {
    const double t = durations[i];
    const Vector3d expected(kG * (t - std::sin(b * t) / b) / b, 0.0,
                            kG * ((1.0 - std::cos(b * t)) / (b * b) - 0.5 * t * t));
    EXPECT_LT((errors[i] - expected).norm(), 1e-9 * expected.norm()) << "t = " << t;
  }
}

TEST(StrapdownTest, MatchesTheClosedFormHeadingOfAGyroScaleFactor) {
  // Level, a 90 deg turn measured by a gyro corrected with 1 + s too much: the INS
  // heading is A + e, e = A (1/(1+s) - 1); it then flies straight at V on it.
  const double s = 1e-2;
  NavigationScenario scenario;
  scenario.speed_mps = 10.0;
  scenario.turn_rad = DegToRad(-90.0);  // a right turn: W < 0
  const CalibrationModel correction = CalibrationModel::FromParts(
      Vector3d(0.0, 0.0, s), Vector3d::Zero(), Vector3d::Zero());
  const std::vector<double> durations = {60.0};
  std::vector<Vector3d> errors(1);
  StrapdownPositionErrors(CalibrationModel(), CalibrationModel(), CalibrationModel(),
                          correction, scenario, durations, errors);
  const double a = -90.0 * kDeg, e = a * (1.0 / (1.0 + s) - 1.0);
  const Vector3d expected = 10.0 * 60.0 * (RotationZ(a + e).col(0) - RotationZ(a).col(0));
  EXPECT_LT((errors[0] - expected).norm(), 1e-9 * expected.norm());
}

TEST(StrapdownTest, HorizontalErrorIgnoresTheVertical) {
  EXPECT_EQ(HorizontalError(Vector3d(3.0, -4.0, 100.0)), 5.0);
}

TEST(StrapdownTest, RejectsABadScenario) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    double NavigationScenario::*field;
    double value;
    std::string name;
  };
  const Case cases[] = {
      {&NavigationScenario::speed_mps, -1.0, "speed_mps"},
      {&NavigationScenario::speed_mps, inf, "speed_mps"},
      {&NavigationScenario::turn_rad, nan, "turn_rad"},
      {&NavigationScenario::turn_rate_radps, 0.0, "turn_rate_radps"},
      {&NavigationScenario::turn_rate_radps, -0.5, "turn_rate_radps"},
      {&NavigationScenario::mount_roll_rad, std::numbers::pi / 2, "mount_roll_rad"},
      {&NavigationScenario::mount_pitch_rad, -1.7, "mount_pitch_rad"},
      {&NavigationScenario::gravity_mps2, 0.0, "gravity_mps2"},
      {&NavigationScenario::gravity_mps2, nan, "gravity_mps2"}};
  const std::vector<double> durations = {10.0};
  std::vector<Vector3d> errors(1);
  for (const Case& c : cases) {
    NavigationScenario s = TiltedTurning();
    s.*c.field = c.value;
    const std::string check = InvalidArgumentMessage([&] { CheckNavigationScenario(s); });
    EXPECT_NE(check.find("NavigationScenario." + c.name), std::string::npos) << check;
    const std::string run = InvalidArgumentMessage(
        [&] { StrapdownPositionErrors({}, {}, {}, {}, s, durations, errors); });
    EXPECT_EQ(run, check);
  }
  EXPECT_NO_THROW(CheckNavigationScenario(TiltedTurning()));
}

TEST(StrapdownTest, RejectsBadDurationsAndSteps) {
  const auto message = [](std::vector<double> durations, std::size_t n_errors,
                          double max_step_s) {
    std::vector<Vector3d> errors(n_errors);
    return InvalidArgumentMessage([&] {
      StrapdownPositionErrors({}, {}, {}, {}, TiltedTurning(), durations, errors,
                              max_step_s);
    });
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message({10.0, 20.0}, 1, 0.05).find("errors has 1"), std::string::npos);
  EXPECT_NE(message({10.0}, 1, 0.0).find("max_step_s = 0"), std::string::npos);
  EXPECT_NE(message({10.0}, 1, nan).find("max_step_s = nan"), std::string::npos);
  EXPECT_NE(message({0.0}, 1, 0.05).find("durations_s[0] = 0"), std::string::npos);
  EXPECT_NE(message({-1.0}, 1, 0.05).find("durations_s[0] = -1"), std::string::npos);
  EXPECT_NE(message({10.0, 5.0}, 2, 0.05).find("durations_s[1] = 5"), std::string::npos);
  EXPECT_NE(message({10.0, 10.0}, 2, 0.05).find("durations_s[1] = 10"),
            std::string::npos);
  EXPECT_NE(message({10.0, nan}, 2, 0.05).find("durations_s[1] = nan"),
            std::string::npos);
  EXPECT_NE(message({1e9}, 1, 0.05).find("more than 1e9 steps"), std::string::npos);
  EXPECT_EQ(message({}, 0, 0.05), "");  // nothing asked, nothing done
}

}  // namespace
}  // namespace mpcal::sim::testing
