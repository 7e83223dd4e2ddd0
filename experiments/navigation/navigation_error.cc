// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/navigation/navigation_error.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "estimators/base/number_text.h"

namespace mpcal::experiments {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using estimators::ParamVector;

// A sensor's output error x_hat - x at the true input x, to first order, split into
// the parts of dT = D + L and db: -(D x), -(L x), -db. Reading l = T x + b is affine
// in xi, so ForwardJacobian(x) dxi = dT x + db exactly; its columns are the same at
// every xi, hence the ideal model's.
struct OutputError {
  Vector3d scale_factor;       // -(D x)
  Vector3d non_orthogonality;  // -(L x)
  Vector3d bias;               // -db
};

OutputError FirstOrderOutputError(const ParamVector& dxi, const Vector3d& x) {
  const estimators::ParamJacobian j = estimators::CalibrationModel().ForwardJacobian(x);
  OutputError e;
  e.scale_factor =
      -(j.middleCols<3>(estimators::kSfX) * dxi.segment<3>(estimators::kSfX));
  e.non_orthogonality =
      -(j.middleCols<3>(estimators::kThetaYz) * dxi.segment<3>(estimators::kThetaYz));
  e.bias = -dxi.segment<3>(estimators::kBiasX);
  return e;
}

// J = int_0^T Rz(W t) dt with A = W T; 0 without a turn. 1 - cos A as 2 sin^2(A/2),
// which does not cancel for a small turn.
Matrix3d TurnIntegral(double turn_rad, double turn_duration_s) {
  if (turn_duration_s == 0.0) return Matrix3d::Zero();
  const double w = turn_rad / turn_duration_s;  // W, signed
  const double half_sine = std::sin(0.5 * turn_rad);
  const double s = std::sin(turn_rad) / w;
  const double c = 2.0 * half_sine * half_sine / w;
  Matrix3d j;
  j << s, -c, 0.0, c, s, 0.0, 0.0, 0.0, turn_duration_s;
  return j;
}

// The part of dp(dt) of an attitude error phi0 left by the turn: its heading error
// turns the initial velocity, its tilt leaks gravity.
//   phi0 x v0 dt + phi0 x f_n dt^2/2                         (1): dA V dt, dth0 g dt^2/2
Vector3d TurnAttitudeTerm(const sim::ScenarioGeometry& geo, const Vector3d& phi0,
                          double dt) {
  return phi0.cross(geo.v0_n_mps) * dt + phi0.cross(geo.f_n_mps2) * (0.5 * dt * dt);
}

// The part of dp(dt) of a specific force error df_b in the outage.
//   C_A df_b dt^2/2                                          (1): db_a, SF_a f dt^2/2
Vector3d SpecificForceTerm(const sim::ScenarioGeometry& geo, const Vector3d& df_b,
                           double dt) {
  return geo.outage * df_b * (0.5 * dt * dt);
}

// The part of dp(dt) of a rate error dw'_b in the outage: the tilt grows linearly.
//   (C_A dw'_b) x f_n dt^3/6                                 (1): db_g g dt^3/6
Vector3d OutageRateTerm(const sim::ScenarioGeometry& geo, const Vector3d& dw_b,
                        double dt) {
  return (geo.outage * dw_b).cross(geo.f_n_mps2) * (dt * dt * dt / 6.0);
}

Vector3d& Source(PositionErrorBudget& budget, ErrorSource source) {
  return budget.by_source[static_cast<std::size_t>(source)];
}

}  // namespace

std::string_view ErrorSourceName(ErrorSource source) {
  switch (source) {
    case ErrorSource::kAccelerometerBias:
      return "accelerometer_bias";
    case ErrorSource::kAccelerometerScaleFactor:
      return "accelerometer_scale_factor";
    case ErrorSource::kAccelerometerNonOrthogonality:
      return "accelerometer_non_orthogonality";
    case ErrorSource::kGyroscopeBias:
      return "gyroscope_bias";
    case ErrorSource::kGyroscopeScaleFactor:
      return "gyroscope_scale_factor";
    case ErrorSource::kGyroscopeNonOrthogonality:
      return "gyroscope_non_orthogonality";
  }
  throw std::invalid_argument("ErrorSourceName: source " +
                              std::to_string(static_cast<int>(source)) +
                              " is outside [0, 6)");
}

PositionErrorBudget FirstOrderPositionError(const ParamVector& accel_truth,
                                            const ParamVector& accel_estimate,
                                            const ParamVector& gyro_truth,
                                            const ParamVector& gyro_estimate,
                                            const sim::NavigationScenario& scenario,
                                            double duration_s) {
  if (!(std::isfinite(duration_s) && duration_s >= 0.0)) {
    throw std::invalid_argument("FirstOrderPositionError: duration_s = " +
                                NumberText(duration_s) + ": must be finite and >= 0");
  }
  const double dt = duration_s;
  const sim::ScenarioGeometry geo = sim::MakeScenarioGeometry(scenario);
  // df_b in the outage; dw_b in the turn (its bias part is also the outage's dw'_b).
  const OutputError df =
      FirstOrderOutputError(accel_estimate - accel_truth, geo.f_b_mps2);
  const OutputError dw =
      FirstOrderOutputError(gyro_estimate - gyro_truth, geo.turn_rate_b_radps);
  // phi0 = J C_mount dw_b
  const Matrix3d phi0_of_dw = TurnIntegral(geo.turn_rad, geo.turn_duration_s) * geo.mount;

  PositionErrorBudget budget;
  using enum ErrorSource;
  Source(budget, kAccelerometerBias) = SpecificForceTerm(geo, df.bias, dt);
  Source(budget, kAccelerometerScaleFactor) = SpecificForceTerm(geo, df.scale_factor, dt);
  Source(budget, kAccelerometerNonOrthogonality) =
      SpecificForceTerm(geo, df.non_orthogonality, dt);
  Source(budget, kGyroscopeBias) =
      TurnAttitudeTerm(geo, phi0_of_dw * dw.bias, dt) + OutageRateTerm(geo, dw.bias, dt);
  Source(budget, kGyroscopeScaleFactor) =
      TurnAttitudeTerm(geo, phi0_of_dw * dw.scale_factor, dt);
  Source(budget, kGyroscopeNonOrthogonality) =
      TurnAttitudeTerm(geo, phi0_of_dw * dw.non_orthogonality, dt);
  budget.total.setZero();
  for (const Vector3d& term : budget.by_source) budget.total += term;
  return budget;
}

}  // namespace mpcal::experiments
