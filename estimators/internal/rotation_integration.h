// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The rotation of a body over a span of gyroscope samples, and its derivative with
// respect to the calibration parameters, by a fourth-order scheme on the samples'
// own (jittered) times.
//
// Kinematics. q(t) unit quaternion, body at the span's start -> body at t:
//
//   dq/dt = 1/2 q (x) (0, w(t)),   q(t_0) = 1                                (K)
//
// w [rad/s] the body rate, known at the sample times t_0 < ... < t_m (m >= 1).
//
// Scheme: classical Runge-Kutta on each interval [t_j, t_j+1], h_j = t_j+1 - t_j,
// with the rate at the interval's midpoint from the cubic through the four samples
// nearest to it (j-1 .. j+2, shifted inside [0, m] at the ends; the quadratic or the
// line through all samples when m < 3), written as weights on the samples
// (Lagrange, on the actual times), so that the midpoints are fixed linear
// combinations of the readings:
//
//   w_mid,j = sum_i c_ji w_i                                                 (MID)
//   k1 = f(q_j, w_j), k2 = f(q_j + h/2 k1, w_mid,j), k3 = f(q_j + h/2 k2, w_mid,j),
//   k4 = f(q_j + h k3, w_j+1),  q_j+1 = q_j + h/6 (k1 + 2 k2 + 2 k3 + k4)     (RK4)
//
// and q_m normalised once at the end. (K) is linear in q and f(q, w) = q (x) f(1, w),
// so the step is computed as q_j+1 = q_j (x) p_j, p_j the step from q = 1: the
// same RK4, the steps independent of each other but for one product each. Error: for
// uniform h, RK4's own global error is O(h^4), and the cubic's midpoint error is at most
// (9/16)(h^4/4!) max|w''''| per interval, weighted 2h/3 in q: the rotation is fourth
// order in h overall, for rates with four bounded derivatives [Hairer2006] (the log
// generator's moves have them; rotation_integration_test measures the order and the error
// at 100 Hz).
//
// Derivatives. For rates affine in the readings (a gyroscope's calibration), the
// scheme is differentiated as it stands (IntegrateCorrectedRotationTangent): the
// derivative is exact for the discrete q, so a Gauss-Newton step on it sees the
// same function it minimises.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <vector>

namespace mpcal::estimators {

// Cubic midpoint weights of a span of sample times (MID): for interval j, the
// first of its four samples and their weights.
struct MidpointStencil {
  int first = 0;                                     // samples first .. first + size - 1
  int size = 0;                                      // min(4, m + 1)
  Eigen::Vector4d weight = Eigen::Vector4d::Zero();  // sum = 1
};

// The stencils of t (strictly increasing, at least 2 times). Throws
// std::invalid_argument for fewer than 2 times or times that do not increase.
std::vector<MidpointStencil> MidpointStencils(std::span<const double> t);

// The rate at every midpoint, sum_i c_ji w_i (MID): one per interval.
std::vector<Eigen::Vector3d> MidpointValues(std::span<const MidpointStencil> stencils,
                                            std::span<const Eigen::Vector3d> w);

// q(t_m) of (K) by (RK4) from the rates at the samples and the midpoints.
Eigen::Quaterniond IntegrateRotation(std::span<const double> t,
                                     std::span<const Eigen::Vector3d> sample,
                                     std::span<const Eigen::Vector3d> midpoint);
// q(t_j) for every j (q(t_0) = 1), each normalised: the path IntegrateRotation ends.
std::vector<Eigen::Quaterniond> IntegrateRotationPath(
    std::span<const double> t, std::span<const Eigen::Vector3d> sample,
    std::span<const Eigen::Vector3d> midpoint);

// Rates affine in the readings, w = M l + c (a gyroscope's calibration), computed
// by rate_of(l) from the readings l_i at the samples and their (MID) values at the
// midpoints (MidpointValues of the readings: (MID) commutes with an affine map whose
// weights sum to 1). The q(t_m) of IntegrateRotation on the corrected rates (to
// the rounding of the midpoints), without storing them.
template <class RateOf>
Eigen::Quaterniond IntegrateCorrectedRotation(std::span<const double> t,
                                              std::span<const Eigen::Vector3d> readings,
                                              std::span<const Eigen::Vector3d> midpoints,
                                              const RateOf& rate_of);

// The same, and its derivative with respect to theta = (c, M e_x, M e_y, M e_z)
// (12) as a left perturbation:
//
//   q_m(theta + d) = Exp(Phi d) (x) q_m(theta)  to first order,  Phi 3 x 12 [rad]
//
// in one pass over the samples. (K) is linear in q, so each (RK4) step is a right
// product, q_j+1 = q_j (x) p_j, p_j the step from q = 1, and
//
//   dq_m = Y (x) q_m,   Y = sum_j q_j (x) dp_j (x) q_j+1^-1,   Phi = 2 vec(Y)   (TAN)
//   dp_j = h/6 [D_j (x) X + q4 (x) D_j+1 / 2 + q2 (x) D_mid (x) Y1
//               + q3 (x) D_mid (x) Y2]
//
// D = (0, dw); the stages from 1, W = (0, w): q2 = 1 + h/4 W_j, k2 = q2 W_mid / 2,
// q3 = 1 + h/2 k2, k3 = q3 W_mid / 2, q4 = 1 + h k3, and
//
//   X  = 1/2 - h^2 |w_mid|^2 / 16 + h/4 W_mid - h^3 |w_mid|^2 / 64 W_j+1
//   Y1 = 1 + h/4 W_mid + h^2/16 W_mid (x) W_j+1,    Y2 = 1 + h/4 W_j+1
//
// (the derivative of p_j's polynomial in the three rates; vec(Y)'s scalar part
// only scales q_m, which the final normalisation removes). dw = dc + sum_b l_b
// dM e_b gives Phi's columns. This is the scheme's own derivative, rearranged
// (not a first-order model of the continuous rotation): about 500 operations a
// step where the forward tangent of the four stages, 12 columns each, takes 2000.
struct CorrectedRotationTangent {
  Eigen::Quaterniond q;
  Eigen::Matrix<double, 3, 12> d_phi;  // Phi: columns c, then M e_x, M e_y, M e_z
};
template <class RateOf>
CorrectedRotationTangent IntegrateCorrectedRotationTangent(
    std::span<const double> t, std::span<const Eigen::Vector3d> readings,
    std::span<const Eigen::Vector3d> midpoints, const RateOf& rate_of);

// The weight of each sample's rate in the rotation vector of the span, to first
// order in the rate's errors: phi = sum_i a_i dw_i (in the end frame after
// transport, see gyro_integration.h). Sum over the scheme's h/6, 4h/6 c_ji, h/6.
std::vector<double> SampleWeights(std::span<const double> t,
                                  std::span<const MidpointStencil> stencils);

namespace rotation_integration_detail {

// a (x) b, quaternions as (w, x, y, z).
inline Eigen::Vector4d Multiply(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

// a (x) (0, w).
inline Eigen::Vector4d MultiplyPure(const Eigen::Vector4d& a, const Eigen::Vector3d& w) {
  return {
      -(a[1] * w[0] + a[2] * w[1] + a[3] * w[2]), a[0] * w[0] + a[2] * w[2] - a[3] * w[1],
      a[0] * w[1] - a[1] * w[2] + a[3] * w[0], a[0] * w[2] + a[1] * w[1] - a[2] * w[0]};
}

inline Eigen::Vector4d Pure(const Eigen::Vector3d& w) {
  return Eigen::Vector4d(0.0, w.x(), w.y(), w.z());
}

// One (RK4) step of (K) from q = 1 over h, f(q, w) = 1/2 q (x) (0, w): the stages
// q2, q3, q4 and the step p. (K) is linear in q, so the step from any q is q (x) p,
// and the steps are independent of each other but for that product.
struct StepStages {
  Eigen::Vector4d q2, q3, q4, p;
};
inline StepStages StagesFromOne(double h, const Eigen::Vector3d& w0,
                                const Eigen::Vector3d& wm, const Eigen::Vector3d& w1) {
  const Eigen::Vector4d one(1, 0, 0, 0);
  StepStages s;
  const Eigen::Vector4d k1 = 0.5 * Pure(w0);
  s.q2 = one + 0.5 * h * k1;
  const Eigen::Vector4d k2 = 0.5 * MultiplyPure(s.q2, wm);
  s.q3 = one + 0.5 * h * k2;
  const Eigen::Vector4d k3 = 0.5 * MultiplyPure(s.q3, wm);
  s.q4 = one + h * k3;
  const Eigen::Vector4d k4 = 0.5 * MultiplyPure(s.q4, w1);
  s.p = one + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);  // (RK4)
  return s;
}

// The 3 x 3 matrix of d -> vec(a (x) (0, d) (x) b):
//   (a_w b_w + a_v . b_v) I - (a_v b_v^T + b_v a_v^T) + [b_w a_v - a_w b_v]x
// (for a unit a and b = a^-1, the rotation matrix of a).
inline Eigen::Matrix3d Sandwich(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  const double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const double x1 = b[0] * a[1] - a[0] * b[1], x2 = b[0] * a[2] - a[0] * b[2],
               x3 = b[0] * a[3] - a[0] * b[3];  // b_w a_v - a_w b_v
  const double s12 = a[1] * b[2] + a[2] * b[1], s13 = a[1] * b[3] + a[3] * b[1],
               s23 = a[2] * b[3] + a[3] * b[2];
  Eigen::Matrix3d s;
  s << d - 2.0 * a[1] * b[1], -s12 - x3, -s13 + x2,  //
      -s12 + x3, d - 2.0 * a[2] * b[2], -s23 - x1,   //
      -s13 - x2, -s23 + x1, d - 2.0 * a[3] * b[3];
  return s;
}

// One step's terms of (TAN): the 3 x 3 weights of dw_j, dw_mid, dw_j+1 in
// vec(q_j (x) dp_j (x) q_j+1^-1).
struct StepTangent {
  Eigen::Matrix3d start, midpoint, end;
};
StepTangent StepTangentOf(const Eigen::Vector4d& q, const Eigen::Vector4d& next, double h,
                          const Eigen::Vector3d& wm, const Eigen::Vector3d& w1,
                          const StepStages& stages);

// Y += C dw/dtheta at reading l: columns c, then l_b for M e_b.
inline void AddReading(Eigen::Matrix<double, 3, 12>& y, const Eigen::Matrix3d& c,
                       const Eigen::Vector3d& l) {
  y.leftCols<3>() += c;
  for (int b = 0; b < 3; ++b) y.middleCols<3>(3 + 3 * b) += l[b] * c;
}

// The steps of IntegrateCorrectedRotation, calling on_step(j, q_j, q_j+1, h, w_mid,
// w_j+1, stages) after each; returns q_m before normalisation.
template <class RateOf, class OnStep>
Eigen::Vector4d IntegrateSteps(std::span<const double> t,
                               std::span<const Eigen::Vector3d> readings,
                               std::span<const Eigen::Vector3d> midpoints,
                               const RateOf& rate_of, OnStep&& on_step) {
  Eigen::Vector4d q(1, 0, 0, 0);
  Eigen::Vector3d w0 = rate_of(readings[0]);
  for (std::size_t j = 0; j + 1 < t.size(); ++j) {
    const double h = t[j + 1] - t[j];
    const Eigen::Vector3d wm = rate_of(midpoints[j]);
    const Eigen::Vector3d w1 = rate_of(readings[j + 1]);
    const StepStages stages = StagesFromOne(h, w0, wm, w1);
    const Eigen::Vector4d next = Multiply(q, stages.p);  // (RK4)
    on_step(j, q, next, h, wm, w1, stages);
    q = next;
    w0 = w1;
  }
  return q;
}

Eigen::Quaterniond ToQuaternion(const Eigen::Vector4d& q);

}  // namespace rotation_integration_detail

template <class RateOf>
Eigen::Quaterniond IntegrateCorrectedRotation(std::span<const double> t,
                                              std::span<const Eigen::Vector3d> readings,
                                              std::span<const Eigen::Vector3d> midpoints,
                                              const RateOf& rate_of) {
  const Eigen::Vector4d q = rotation_integration_detail::IntegrateSteps(
      t, readings, midpoints, rate_of, [](auto&&...) {});
  return rotation_integration_detail::ToQuaternion(q.normalized());
}

template <class RateOf>
CorrectedRotationTangent IntegrateCorrectedRotationTangent(
    std::span<const double> t, std::span<const Eigen::Vector3d> readings,
    std::span<const Eigen::Vector3d> midpoints, const RateOf& rate_of) {
  namespace detail = rotation_integration_detail;
  Eigen::Matrix<double, 3, 12> y = Eigen::Matrix<double, 3, 12>::Zero();
  Eigen::Matrix3d pending = Eigen::Matrix3d::Zero();  // sample j's weight so far
  const Eigen::Vector4d q = detail::IntegrateSteps(
      t, readings, midpoints, rate_of,
      [&](std::size_t j, const Eigen::Vector4d& at, const Eigen::Vector4d& next, double h,
          const Eigen::Vector3d& wm, const Eigen::Vector3d& w1,
          const detail::StepStages& stages) {
        const detail::StepTangent s = detail::StepTangentOf(at, next, h, wm, w1, stages);
        detail::AddReading(y, pending + s.start, readings[j]);  // (TAN)
        detail::AddReading(y, s.midpoint, midpoints[j]);
        pending = s.end;
      });
  detail::AddReading(y, pending, readings[t.size() - 1]);
  CorrectedRotationTangent result;
  result.q = detail::ToQuaternion(q.normalized());
  result.d_phi = 2.0 * y;
  return result;
}

}  // namespace mpcal::estimators
