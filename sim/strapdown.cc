// SPDX-License-Identifier: BSD-3-Clause
#include "sim/strapdown.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <stdexcept>
#include <string>

#include "estimators/base/number_text.h"
#include "estimators/model/so3.h"

namespace mpcal::sim {
namespace {

// More RK4 steps than this in one call is a unit mistake, not a study (1e9 steps of
// 0.05 s are 1.6 years of outage).
constexpr double kMaxSteps = 1e9;

[[noreturn]] void RejectField(const std::string& field, double value,
                              const std::string& constraint) {
  throw std::invalid_argument("NavigationScenario." + field + " = " + NumberText(value) +
                              ": " + constraint);
}

[[noreturn]] void RejectArgument(const std::string& what) {
  throw std::invalid_argument("StrapdownPositionErrors: " + what);
}

Eigen::Matrix3d RotationX(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
  return r;
}

Eigen::Matrix3d RotationY(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return r;
}

// durations_s ascending, > 0 and finite, one error per duration, a usable step.
void CheckDurations(std::span<const double> durations_s, std::size_t errors_size,
                    double max_step_s) {
  if (errors_size != durations_s.size()) {
    RejectArgument("errors has " + std::to_string(errors_size) +
                   " entries, durations_s " + std::to_string(durations_s.size()));
  }
  if (!(std::isfinite(max_step_s) && max_step_s > 0.0)) {
    RejectArgument("max_step_s = " + NumberText(max_step_s) + ": must be finite and > 0");
  }
  double previous = 0.0;
  for (std::size_t i = 0; i < durations_s.size(); ++i) {
    const double d = durations_s[i];
    if (!(std::isfinite(d) && d > previous)) {
      RejectArgument("durations_s[" + std::to_string(i) + "] = " + NumberText(d) +
                     ": must be finite, > 0 and > the previous duration");
    }
    previous = d;
  }
  if (!durations_s.empty() && durations_s.back() / max_step_s > kMaxSteps) {
    RejectArgument("durations_s.back() / max_step_s = " +
                   NumberText(durations_s.back() / max_step_s) + ": more than 1e9 steps");
  }
}

// The outage's INS, whose attitude is known in closed form (w_hat_b constant):
//   C_hat(t) = C_hat(T) Exp([w_hat_b]x t),  a(t) = C_hat(t) f_hat_b + g_n
// a(t) is the acceleration of v_hat; the truth's is 0 (straight, constant V), so a(t)
// is also the derivative of the velocity error.
class OutageKinematics {
 public:
  OutageKinematics(const Eigen::Matrix3d& c_hat_start, const Eigen::Vector3d& w_hat_b,
                   const Eigen::Vector3d& f_hat_b, const Eigen::Vector3d& g_n)
      : c_hat_start_(c_hat_start), w_hat_b_(w_hat_b), f_hat_b_(f_hat_b), g_n_(g_n) {}

  Eigen::Vector3d Acceleration(double t) const {
    return c_hat_start_ * (estimators::RotationExp(w_hat_b_ * t) * f_hat_b_) + g_n_;
  }

 private:
  Eigen::Matrix3d c_hat_start_;  // C_hat(T), body -> nav
  Eigen::Vector3d w_hat_b_;      // [rad/s]
  Eigen::Vector3d f_hat_b_;      // [m/s^2]
  Eigen::Vector3d g_n_;          // [m/s^2]
};

struct ErrorState {
  Eigen::Vector3d dv_n_mps;  // v_hat - v
  Eigen::Vector3d dp_n_m;    // p_hat - p
};

// One classical RK4 step of y = (dv, dp), y' = (a(t), dv), from t to t + h. a_t holds
// a(t) on entry and a(t + h) on return (the next step's first stage). The two middle
// stages evaluate the attitude at the same time t + h/2, so a is computed once there.
void Rk4Step(const OutageKinematics& ins, double t, double h, Eigen::Vector3d& a_t,
             ErrorState& y) {
  const Eigen::Vector3d a_mid = ins.Acceleration(t + 0.5 * h);
  const Eigen::Vector3d a_end = ins.Acceleration(t + h);
  const Eigen::Vector3d& k1_v = a_t;
  const Eigen::Vector3d& k2_v = a_mid;
  const Eigen::Vector3d& k3_v = a_mid;
  const Eigen::Vector3d& k4_v = a_end;
  const Eigen::Vector3d k1_p = y.dv_n_mps;
  const Eigen::Vector3d k2_p = y.dv_n_mps + 0.5 * h * k1_v;
  const Eigen::Vector3d k3_p = y.dv_n_mps + 0.5 * h * k2_v;
  const Eigen::Vector3d k4_p = y.dv_n_mps + h * k3_v;
  y.dp_n_m += (h / 6.0) * (k1_p + 2.0 * k2_p + 2.0 * k3_p + k4_p);
  y.dv_n_mps += (h / 6.0) * (k1_v + 2.0 * k2_v + 2.0 * k3_v + k4_v);
  a_t = a_end;
}

// Integrates y from t_start to t_end (> t_start) in equal steps of at most
// max_step_s, the last one ending exactly at t_end.
void Integrate(const OutageKinematics& ins, double t_start, double t_end,
               double max_step_s, Eigen::Vector3d& a_t, ErrorState& y) {
  const double span = t_end - t_start;
  const long steps = static_cast<long>(std::ceil(span / max_step_s));
  const double h = span / static_cast<double>(steps);
  for (long k = 0; k < steps; ++k) {
    const double t = t_start + static_cast<double>(k) * h;
    Rk4Step(ins, t, k + 1 == steps ? t_end - t : h, a_t, y);
  }
}

}  // namespace

void CheckNavigationScenario(const NavigationScenario& s) {
  const struct {
    const char* name;
    double value;
  } fields[] = {{"speed_mps", s.speed_mps},
                {"turn_rad", s.turn_rad},
                {"turn_rate_radps", s.turn_rate_radps},
                {"mount_roll_rad", s.mount_roll_rad},
                {"mount_pitch_rad", s.mount_pitch_rad},
                {"gravity_mps2", s.gravity_mps2}};
  for (const auto& field : fields) {
    if (!std::isfinite(field.value))
      RejectField(field.name, field.value, "must be finite");
  }
  if (!(s.speed_mps >= 0.0)) RejectField("speed_mps", s.speed_mps, "must be >= 0");
  if (!(s.turn_rate_radps > 0.0)) {
    RejectField("turn_rate_radps", s.turn_rate_radps, "must be > 0");
  }
  constexpr double kRightAngle = std::numbers::pi / 2.0;
  if (!(std::abs(s.mount_roll_rad) < kRightAngle)) {
    RejectField("mount_roll_rad", s.mount_roll_rad, "|roll| must be < pi/2");
  }
  if (!(std::abs(s.mount_pitch_rad) < kRightAngle)) {
    RejectField("mount_pitch_rad", s.mount_pitch_rad, "|pitch| must be < pi/2");
  }
  if (!(s.gravity_mps2 > 0.0)) RejectField("gravity_mps2", s.gravity_mps2, "must be > 0");
}

Eigen::Matrix3d RotationZ(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return r;
}

double HorizontalError(const Eigen::Vector3d& dp_n_m) {
  return std::hypot(dp_n_m.x(), dp_n_m.y());
}

ScenarioGeometry MakeScenarioGeometry(const NavigationScenario& s) {
  ScenarioGeometry g;
  g.mount = RotationY(s.mount_pitch_rad) * RotationX(s.mount_roll_rad);
  g.turn_rad = s.turn_rad;
  const double rate = s.turn_rate_radps;                       // |W|
  g.turn_duration_s = std::abs(g.turn_rad) / rate;             // T = |A| / |W|
  const double signed_rate = std::copysign(rate, g.turn_rad);  // W, W T = A
  g.turn_rate_b_radps = g.mount.transpose() * Eigen::Vector3d(0.0, 0.0, signed_rate);
  const Eigen::Matrix3d heading = RotationZ(g.turn_rad);
  g.outage = heading * g.mount;  // C_A = Rz(A) C_mount
  g.f_n_mps2 = Eigen::Vector3d(0.0, 0.0, s.gravity_mps2);
  g.f_b_mps2 = g.outage.transpose() * g.f_n_mps2;
  g.v0_n_mps = s.speed_mps * heading.col(0);  // V Rz(A) e_x
  return g;
}

void StrapdownPositionErrors(const estimators::CalibrationModel& accel_truth,
                             const estimators::CalibrationModel& accel_correction,
                             const estimators::CalibrationModel& gyro_truth,
                             const estimators::CalibrationModel& gyro_correction,
                             const NavigationScenario& scenario,
                             std::span<const double> durations_s,
                             std::span<Eigen::Vector3d> errors, double max_step_s) {
  CheckNavigationScenario(scenario);
  CheckDurations(durations_s, errors.size(), max_step_s);
  const ScenarioGeometry geo = MakeScenarioGeometry(scenario);

  // Turn: C_hat(T) = C_mount Exp([w_hat_b]x T), w_hat_b constant.
  const Eigen::Vector3d w_hat_turn_b =
      gyro_correction.Inverse(gyro_truth.Forward(geo.turn_rate_b_radps));
  const Eigen::Matrix3d c_hat_start =
      geo.mount *
      estimators::RotationExp(w_hat_turn_b * geo.turn_duration_s).toRotationMatrix();

  // Outage: the calibrated outputs of the true w_b = 0 and f_b.
  const Eigen::Vector3d w_hat_b =
      gyro_correction.Inverse(gyro_truth.Forward(Eigen::Vector3d::Zero()));
  const Eigen::Vector3d f_hat_b =
      accel_correction.Inverse(accel_truth.Forward(geo.f_b_mps2));
  const OutageKinematics ins(c_hat_start, w_hat_b, f_hat_b, -geo.f_n_mps2);

  // v_hat(0) = V C_hat(T) C_mount^T e_x; the position is exact at the fix.
  ErrorState y;
  y.dv_n_mps =
      scenario.speed_mps * (c_hat_start * geo.mount.row(0).transpose()) - geo.v0_n_mps;
  y.dp_n_m.setZero();

  Eigen::Vector3d a_t = ins.Acceleration(0.0);
  double t = 0.0;
  for (std::size_t i = 0; i < durations_s.size(); ++i) {
    Integrate(ins, t, durations_s[i], max_step_s, a_t, y);
    t = durations_s[i];
    errors[i] = y.dp_n_m;
  }
}

}  // namespace mpcal::sim
