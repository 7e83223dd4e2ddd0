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
// and q_m normalised once at the end. Error: for uniform h, RK4's own global error
// is O(h^4), and the cubic's midpoint error is at most (9/16)(h^4/4!) max|w''''|
// per interval, weighted 2h/3 in q: the rotation is fourth order in h overall, for
// rates with four bounded derivatives [Hairer2006] (the log generator's moves have them;
// rotation_integration_test measures the order and the error at 100 Hz).
//
// Derivatives. When w_i = w_i(p) for parameters p (the gyro's calibration), the
// scheme is differentiated as it stands (its tangent, forward mode): dq/dp is exact
// for the discrete q, so a Gauss-Newton step on it sees the same function it
// minimises.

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

// Rates at the samples and the midpoints with their derivatives with respect to P
// parameters (3 x P each), for the tangent of the scheme.
template <int P>
struct RateSeries {
  using Jacobian = Eigen::Matrix<double, 3, P>;
  std::vector<Eigen::Vector3d> sample, midpoint;  // m + 1 and m
  std::vector<Jacobian> d_sample, d_midpoint;
};

// q(t_m) of (K) by (RK4) from the rates at the samples and the midpoints.
Eigen::Quaterniond IntegrateRotation(std::span<const double> t,
                                     std::span<const Eigen::Vector3d> sample,
                                     std::span<const Eigen::Vector3d> midpoint);
// q(t_j) for every j (q(t_0) = 1), each normalised: the path IntegrateRotation ends.
std::vector<Eigen::Quaterniond> IntegrateRotationPath(
    std::span<const double> t, std::span<const Eigen::Vector3d> sample,
    std::span<const Eigen::Vector3d> midpoint);

// The same and d(q_m)/dp (4 x P, quaternion coefficients w, x, y, z) by the
// scheme's tangent; `rates` holds the derivatives.
template <int P>
struct RotationWithTangent {
  Eigen::Quaterniond q;
  Eigen::Matrix<double, 4, P> d_q;
};
template <int P>
RotationWithTangent<P> IntegrateRotationTangent(std::span<const double> t,
                                                const RateSeries<P>& rates);

// The weight of each sample's rate in the rotation vector of the span, to first
// order in the rate's errors: phi = sum_i a_i dw_i (in the end frame after
// transport, see gyro_integration.h). Sum over the scheme's h/6, 4h/6 c_ji, h/6.
std::vector<double> SampleWeights(std::span<const double> t,
                                  std::span<const MidpointStencil> stencils);

namespace rotation_integration_detail {

// f(q, w) = 1/2 q (x) (0, w) of (K), q as (w, x, y, z), and its tangent
// df = 1/2 [dq (x) (0, w) + q (x) (0, dw)].
inline Eigen::Vector4d Derivative(const Eigen::Vector4d& q, const Eigen::Vector3d& w) {
  const Eigen::Vector3d v = q.tail<3>();
  Eigen::Vector4d f;
  f[0] = -0.5 * v.dot(w);
  f.tail<3>() = 0.5 * (q[0] * w + v.cross(w));
  return f;
}

template <int P>
Eigen::Matrix<double, 4, P> DerivativeTangent(const Eigen::Vector4d& q,
                                              const Eigen::Matrix<double, 4, P>& dq,
                                              const Eigen::Vector3d& w,
                                              const Eigen::Matrix<double, 3, P>& dw) {
  const Eigen::Vector3d v = q.tail<3>();
  Eigen::Matrix3d w_cross, v_cross;
  w_cross << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  v_cross << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  Eigen::Matrix<double, 4, P> df;
  df.row(0) = -0.5 * (w.transpose() * dq.template bottomRows<3>() + v.transpose() * dw);
  df.template bottomRows<3>() =
      0.5 *
      (w * dq.row(0) + q[0] * dw - w_cross * dq.template bottomRows<3>() + v_cross * dw);
  return df;
}

Eigen::Quaterniond ToQuaternion(const Eigen::Vector4d& q);

}  // namespace rotation_integration_detail

template <int P>
RotationWithTangent<P> IntegrateRotationTangent(std::span<const double> t,
                                                const RateSeries<P>& rates) {
  using rotation_integration_detail::Derivative;
  using rotation_integration_detail::DerivativeTangent;
  using Tangent = Eigen::Matrix<double, 4, P>;
  Eigen::Vector4d q(1, 0, 0, 0);
  Tangent dq = Tangent::Zero();
  for (std::size_t j = 0; j + 1 < t.size(); ++j) {  // (RK4) and its tangent
    const double h = t[j + 1] - t[j];
    const Eigen::Vector3d& w0 = rates.sample[j];
    const Eigen::Vector3d& wm = rates.midpoint[j];
    const Eigen::Vector3d& w1 = rates.sample[j + 1];
    const auto& dw0 = rates.d_sample[j];
    const auto& dwm = rates.d_midpoint[j];
    const auto& dw1 = rates.d_sample[j + 1];
    const Eigen::Vector4d k1 = Derivative(q, w0);
    const Tangent dk1 = DerivativeTangent<P>(q, dq, w0, dw0);
    const Eigen::Vector4d q2 = q + 0.5 * h * k1;
    const Tangent dq2 = dq + 0.5 * h * dk1;
    const Eigen::Vector4d k2 = Derivative(q2, wm);
    const Tangent dk2 = DerivativeTangent<P>(q2, dq2, wm, dwm);
    const Eigen::Vector4d q3 = q + 0.5 * h * k2;
    const Tangent dq3 = dq + 0.5 * h * dk2;
    const Eigen::Vector4d k3 = Derivative(q3, wm);
    const Tangent dk3 = DerivativeTangent<P>(q3, dq3, wm, dwm);
    const Eigen::Vector4d q4 = q + h * k3;
    const Tangent dq4 = dq + h * dk3;
    const Eigen::Vector4d k4 = Derivative(q4, w1);
    const Tangent dk4 = DerivativeTangent<P>(q4, dq4, w1, dw1);
    q += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    dq += (h / 6.0) * (dk1 + 2.0 * dk2 + 2.0 * dk3 + dk4);
  }
  // q / |q| and its derivative (I - q q^T / |q|^2) dq / |q|.
  const double norm = q.norm();
  const Eigen::Vector4d unit = q / norm;
  RotationWithTangent<P> result;
  result.q = rotation_integration_detail::ToQuaternion(unit);
  result.d_q = (dq - unit * (unit.transpose() * dq)) / norm;
  return result;
}

}  // namespace mpcal::estimators
