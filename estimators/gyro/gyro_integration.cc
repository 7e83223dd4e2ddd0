// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/gyro/gyro_integration.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "estimators/internal/rotation_integration.h"
#include "estimators/model/so3.h"
#include "estimators/model/unit_vector.h"

namespace mpcal::estimators {
namespace {

using Basis = Eigen::Matrix<double, 3, 2>;
// d theta / d xi_g: the rates' affine map w = M l + c (CorrectedRotationTangent's
// theta) against the twelve.
using ThetaJacobian = Eigen::Matrix<double, 12, kNumGyroParams>;

[[noreturn]] void Reject(const std::string& field, const std::string& constraint) {
  throw std::invalid_argument("IntegrationData." + field + ": " + constraint);
}

void CheckPositive(const std::string& field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    Reject(field, NumberText(value) + " must be finite and > 0");
  }
}

void ValidateMotion(const GyroMotion& motion, const std::string& field) {
  if (motion.t.size() < 2 || motion.readings.size() != motion.t.size()) {
    Reject(field, std::to_string(motion.t.size()) + " times and " +
                      std::to_string(motion.readings.size()) +
                      " readings: need as many of each, at least 2");
  }
  for (std::size_t j = 0; j < motion.t.size(); ++j) {
    const bool increases = j == 0 || motion.t[j] > motion.t[j - 1];
    if (!std::isfinite(motion.t[j]) || !increases || !motion.readings[j].allFinite()) {
      Reject(field + ".t[" + std::to_string(j) + "]",
             "times must be finite and increase, readings finite");
    }
  }
}

// The first row of each motion's (RES) pair, -1 for a motion left out.
std::vector<int> MotionRows(const IntegrationData& data) {
  std::vector<int> rows;
  int row = 0;
  for (const GyroMotion& motion : data.motions) {
    rows.push_back(motion.left_out ? -1 : row);
    if (!motion.left_out) row += 2;
  }
  return rows;
}

int NumRotationResiduals(const IntegrationData& data) {
  int m = 0;
  for (const GyroMotion& motion : data.motions) m += motion.left_out ? 0 : 2;
  return m;
}

int NumHeadings(const IntegrationData& data, const IntegrationOptions& options) {
  return options.latitude_rad ? IntegrationChains(data) : 0;
}

int NumResiduals(const IntegrationData& data, const IntegrationOptions& options) {
  const int n = static_cast<int>(data.poses.size());
  const int bias = options.bias == GyroBiasSource::kAllRests ? n : 1;
  return NumRotationResiduals(data) + 3 * bias;
}

// (G) as the affine map it is, w_a = M l + c: M = R T^-1, c = -M b.
struct AffineRate {
  explicit AffineRate(const GyroFrameModel& model)
      : m(model.InverseJacobianObservation()),
        c(model.Inverse(Eigen::Vector3d::Zero())) {}
  Eigen::Vector3d operator()(const Eigen::Vector3d& l) const { return m * l + c; }
  Eigen::Matrix3d m;
  Eigen::Vector3d c;
};

// (G) is affine in l, so InverseJacobianParams is affine in l too:
// dc/dxi = J(0) and d(M e_b)/dxi = J(e_b) - J(0).
ThetaJacobian ThetaJacobianOf(const GyroFrameModel& model) {
  const GyroJacobian at_zero = model.InverseJacobianParams(Eigen::Vector3d::Zero());
  ThetaJacobian d;
  d.topRows<3>() = at_zero;
  for (int b = 0; b < 3; ++b) {
    d.middleRows<3>(3 + 3 * b) =
        model.InverseJacobianParams(Eigen::Vector3d::Unit(b)) - at_zero;
  }
  return d;
}

using EarthXiJacobian = Eigen::Matrix<double, 3, kNumGyroParams>;

// (EARTH) at one pose: n_k and w_e,k with their derivatives by the chain's heading
// psi_c and by xi_g (through the rotations that carried n_k there).
struct PoseEarth {
  Eigen::Vector3d north = Eigen::Vector3d::Zero();        // n_k
  Eigen::Vector3d d_north_psi = Eigen::Vector3d::Zero();  // d n_k / d psi_c
  EarthXiJacobian d_north_xi = EarthXiJacobian::Zero();   // d n_k / d xi_g
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();         // w_e,k
  int chain = 0;
};

// exp([phi]x) v, that rotation, and its derivative by phi, -R(phi) [v]x J_r(phi)
// (so3.h's right Jacobian).
struct TurnedVector {
  Eigen::Vector3d value;
  Eigen::Matrix3d rotation;
  Eigen::Matrix3d d_phi;
};
TurnedVector Turn(const Eigen::Vector3d& phi, const Eigen::Vector3d& v) {
  const Eigen::Matrix3d r = RotationExp(phi).toRotationMatrix();
  return {.value = r * v, .rotation = r, .d_phi = -r * Skew(v) * RightJacobian(phi)};
}

class EarthRate {
 public:
  explicit EarthRate(double latitude_rad)
      : horizontal_(kEarthRateRadPerS * std::cos(latitude_rad)),
        vertical_(kEarthRateRadPerS * std::sin(latitude_rad)) {}
  double horizontal() const { return horizontal_; }  // W cos lat
  // At a chain's first pose, of up u: n_c = E_c (cos psi, sin psi).
  PoseEarth Start(const Eigen::Vector3d& u, double psi, int chain) const {
    const Basis e = PerpendicularBasis(u);
    PoseEarth at{.north = e * Eigen::Vector2d(std::cos(psi), std::sin(psi)),
                 .d_north_psi = e * Eigen::Vector2d(-std::sin(psi), std::cos(psi)),
                 .chain = chain};
    at.rate = horizontal_ * at.north + vertical_ * u;
    return at;
  }
  // Carried over a motion of rotation q (d_q: its left perturbation by xi_g, as
  // (RES)'s) and duration dt to the next pose, of up u:
  //   m = R(q)^T exp([w_e,k]x dt) n_k,  n_k+1 = P m / |P m|,  P = I - u u^T,
  // w_e,k moving with n_k by W cos lat.
  PoseEarth Carry(const PoseEarth& at, const Eigen::Quaterniond& q,
                  const EarthXiJacobian& d_q, double dt, const Eigen::Vector3d& u) const {
    const Eigen::Matrix3d rt = q.conjugate().toRotationMatrix();
    const TurnedVector turned = Turn(at.rate * dt, at.north);
    const Eigen::Matrix3d by_north =
        rt * (turned.rotation + dt * horizontal_ * turned.d_phi);
    const Eigen::Vector3d m = rt * turned.value;
    const Eigen::Vector3d dm_psi = by_north * at.d_north_psi;
    const EarthXiJacobian dm_xi =
        by_north * at.d_north_xi + rt * Skew(turned.value) * d_q;
    const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - u * u.transpose();
    const Eigen::Vector3d projected = p * m;
    const double norm = projected.norm();
    PoseEarth next{.north = projected / norm, .chain = at.chain};
    const Eigen::Matrix3d d_unit =
        (Eigen::Matrix3d::Identity() - next.north * next.north.transpose()) * p / norm;
    next.d_north_psi = d_unit * dm_psi;
    next.d_north_xi = d_unit * dm_xi;
    next.rate = horizontal_ * next.north + vertical_ * u;
    return next;
  }

 private:
  double horizontal_;  // W cos lat
  double vertical_;    // W sin lat
};

// The tables of one motion that do not depend on xi_g.
struct MotionTables {
  std::vector<MidpointStencil> stencils;
  std::vector<Eigen::Vector3d> midpoint_readings;  // (MID) of the readings
  std::vector<double> weights;                     // a_j (SampleWeights)
};

// The whitened residuals (RES), (BIAS) and their Jacobian, with the weight above.
class IntegrationProblem {
 public:
  IntegrationProblem(const IntegrationData& data, const CalibrationModel& accel,
                     double gravity, const IntegrationOptions& options);

  int num_residuals() const { return num_residuals_; }
  // Cov of the rotation residuals at `model`, factored.
  void SetWeight(const GyroFrameModel& model);
  // Each motion's residual before whitening, with its block of the weight's
  // covariance (after SetWeight).
  std::vector<MotionResidual> MotionResiduals(const GyroFrameModel& model,
                                              const std::vector<double>& headings) const;
  // Whitened residuals and their Jacobian (12 + headings columns) at model and
  // headings, in one pass over the samples.
  void Evaluate(const GyroFrameModel& model, const std::vector<double>& headings,
                Eigen::VectorXd& residual, Eigen::MatrixXd& jacobian) const;
  int num_headings() const { return num_headings_; }
  // (EARTH) at every pose, at model and headings; empty without a latitude.
  std::vector<PoseEarth> EarthAlongPoses(const GyroFrameModel& model,
                                         const std::vector<double>& headings) const;
  // psi_c of each chain at its least (BIAS) residual at model, by a 10 deg scan with
  // b the mean of every rest's g_k: the start of the fit.
  std::vector<double> StartingHeadings(const GyroFrameModel& model) const;

 private:
  Eigen::MatrixXd AccelerometerGain() const;    // K_a, 9 x 3n
  Eigen::MatrixXd DirectionCovariance() const;  // Cov(du), 3n x 3n
  // Q_k and sigma_g^2 sum_j a_j^2 R_j^T S S^T R_j, from one integration.
  struct NoisyRotation {
    Eigen::Quaterniond q;
    Eigen::Matrix3d noise;
  };
  NoisyRotation RotationWithNoise(int k, const GyroFrameModel& model) const;
  Eigen::Quaterniond Rotation(int k, const GyroFrameModel& model) const;  // Q_k

  const IntegrationData& data_;
  const CalibrationModel& accel_;
  double gravity_;
  IntegrationOptions options_;
  int num_residuals_;
  int num_headings_;
  std::optional<EarthRate> earth_;
  std::vector<int> rows_;           // MotionRows
  std::vector<Eigen::Vector3d> u_;  // u_k
  std::vector<double> x_norm_;      // |x_k|
  std::vector<Basis> basis_;        // E_k+1 of motion k
  std::vector<MotionTables> tables_;
  Eigen::MatrixXd covariance_;  // of the rotation residuals (SetWeight)
  Eigen::LLT<Eigen::MatrixXd> weight_;
};

IntegrationProblem::IntegrationProblem(const IntegrationData& data,
                                       const CalibrationModel& accel, double gravity,
                                       const IntegrationOptions& options)
    : data_(data),
      accel_(accel),
      gravity_(gravity),
      options_(options),
      num_residuals_(NumResiduals(data, options)),
      num_headings_(NumHeadings(data, options)),
      rows_(MotionRows(data)) {
  if (options.latitude_rad) earth_.emplace(*options.latitude_rad);
  for (const StaticPose& pose : data.poses) {
    const Eigen::Vector3d x = accel.Inverse(pose.accelerometer_mean);
    x_norm_.push_back(x.norm());
    u_.push_back(x / x.norm());
  }
  for (std::size_t k = 0; k < data.motions.size(); ++k) {
    const GyroMotion& motion = data.motions[k];
    basis_.push_back(PerpendicularBasis(u_[k + 1]));
    MotionTables tables;
    tables.stencils = MidpointStencils(motion.t);
    tables.midpoint_readings = MidpointValues(tables.stencils, motion.readings);
    tables.weights = SampleWeights(motion.t, tables.stencils);
    tables_.push_back(std::move(tables));
  }
}

Eigen::Quaterniond IntegrationProblem::Rotation(int k,
                                                const GyroFrameModel& model) const {
  const AffineRate rate_of(model);
  return IntegrateCorrectedRotation(
      data_.motions[static_cast<std::size_t>(k)].t,
      data_.motions[static_cast<std::size_t>(k)].readings,
      tables_[static_cast<std::size_t>(k)].midpoint_readings,
      rate_of);  // (G)
}

Eigen::MatrixXd IntegrationProblem::AccelerometerGain() const {
  const int n = static_cast<int>(data_.poses.size());
  const double variance = data_.accelerometer_sigma * data_.accelerometer_sigma;
  const NormConditionLinearizer linearize(accel_, gravity_);
  ParamMatrix normal = ParamMatrix::Zero();
  Eigen::MatrixXd rhs(kNumParams, 3 * n);
  for (int k = 0; k < n; ++k) {
    const StaticPose& pose = data_.poses[static_cast<std::size_t>(k)];
    const NormCondition c = linearize(pose.accelerometer_mean);
    const double w = pose.samples / (variance * c.B.squaredNorm());  // W_k
    normal += w * c.A.transpose() * c.A;
    rhs.middleCols<3>(3 * k) = -w * c.A.transpose() * c.B;
  }
  const Eigen::FullPivLU<ParamMatrix> lu(normal);
  if (!lu.isInvertible()) {
    throw std::invalid_argument(
        "IntegrationData.poses: the poses do not determine the accelerometer's nine "
        "parameters (IntegrationOptions.accelerometer_from_poses)");
  }
  return lu.solve(rhs);  // K_a
}

Eigen::MatrixXd IntegrationProblem::DirectionCovariance() const {
  const int n = static_cast<int>(data_.poses.size());
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(3 * n, 3 * n);  // du = D da
  Eigen::MatrixXd psi(3 * n, kNumParams);                   // du / dxi_a
  for (int k = 0; k < n; ++k) {
    const Eigen::Matrix3d p =
        (Eigen::Matrix3d::Identity() - u_[k] * u_[k].transpose()) / x_norm_[k];
    d.block<3, 3>(3 * k, 3 * k) = p * accel_.InverseJacobianObservation();
    psi.middleRows<3>(3 * k) =
        p * accel_.InverseJacobianParams(data_.poses[k].accelerometer_mean);
  }
  if (options_.accelerometer_from_poses) d += psi * AccelerometerGain();
  Eigen::VectorXd variance(3 * n);
  for (int k = 0; k < n; ++k) {
    const double s = data_.accelerometer_sigma;
    variance.segment<3>(3 * k).setConstant(s * s / data_.poses[k].samples);
  }
  return d * variance.asDiagonal() * d.transpose();
}

// sigma_g^2 sum_j a_j^2 R_j^T S S^T R_j, R_j from sample j's time to the end.
IntegrationProblem::NoisyRotation IntegrationProblem::RotationWithNoise(
    int k, const GyroFrameModel& model) const {
  const GyroMotion& motion = data_.motions[static_cast<std::size_t>(k)];
  const MotionTables& tables = tables_[static_cast<std::size_t>(k)];
  const AffineRate rate_of(model);
  std::vector<Eigen::Vector3d> sample(motion.readings.size());  // (G) of the readings
  std::vector<Eigen::Vector3d> midpoint(tables.midpoint_readings.size());  // (MID)
  std::ranges::transform(motion.readings, sample.begin(), rate_of);
  std::ranges::transform(tables.midpoint_readings, midpoint.begin(), rate_of);
  const std::vector<Eigen::Quaterniond> path =
      IntegrateRotationPath(motion.t, sample, midpoint);
  const Eigen::Matrix3d s = model.InverseJacobianObservation();
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (std::size_t j = 0; j < path.size(); ++j) {
    const Eigen::Matrix3d r = (path[j].conjugate() * path.back()).toRotationMatrix();
    const Eigen::Matrix3d g = tables.weights[j] * r.transpose() * s;
    sum += g * g.transpose();
  }
  return {.q = path.back(), .noise = data_.gyroscope_sigma * data_.gyroscope_sigma * sum};
}

void IntegrationProblem::SetWeight(const GyroFrameModel& model) {
  const int n = static_cast<int>(data_.poses.size());
  const int m = NumRotationResiduals(data_);
  Eigen::MatrixXd gamma = Eigen::MatrixXd::Zero(m, 3 * n);
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(m, m);
  for (int k = 0; k + 1 < n; ++k) {
    const int row = rows_[static_cast<std::size_t>(k)];
    if (row < 0) continue;
    const NoisyRotation rotation = RotationWithNoise(k, model);
    const Eigen::Matrix3d r = rotation.q.toRotationMatrix();
    const Eigen::Vector3d p = r.transpose() * u_[k];
    const Eigen::Matrix<double, 2, 3> et = basis_[k].transpose();
    gamma.block<2, 3>(row, 3 * k) = et * r.transpose();
    gamma.block<2, 3>(row, 3 * (k + 1)) = -et;
    const Eigen::Matrix<double, 2, 3> turn = et * Skew(p);
    covariance.block<2, 2>(row, row) = turn * rotation.noise * turn.transpose();
  }
  covariance += gamma * DirectionCovariance() * gamma.transpose();
  covariance_ = covariance;
  weight_.compute(covariance);
  if (weight_.info() != Eigen::Success) {
    throw std::invalid_argument(
        "IntegrationData: the rotation residuals' covariance is not positive definite");
  }
}

double Duration(const GyroMotion& motion) { return motion.t.back() - motion.t.front(); }

void IntegrationProblem::Evaluate(const GyroFrameModel& model,
                                  const std::vector<double>& headings,
                                  Eigen::VectorXd& residual,
                                  Eigen::MatrixXd& jacobian) const {
  const int n = static_cast<int>(data_.poses.size());
  const int m = NumRotationResiduals(data_);
  residual.resize(num_residuals_);
  jacobian.setZero(num_residuals_, kNumGyroParams + num_headings_);
  const AffineRate rate_of(model);
  const ThetaJacobian d_theta = ThetaJacobianOf(model);
  std::vector<PoseEarth> earth;  // (EARTH) of the poses so far, with a latitude
  for (int k = 0; k + 1 < n; ++k) {
    if (earth_ && (k == 0 || rows_[static_cast<std::size_t>(k - 1)] < 0)) {
      const int chain = k == 0 ? 0 : earth.back().chain + 1;
      earth.push_back(earth_->Start(u_[k], headings[chain], chain));
    }
    const int row = rows_[static_cast<std::size_t>(k)];
    if (row < 0) continue;
    const GyroMotion& motion = data_.motions[static_cast<std::size_t>(k)];
    const auto& midpoints = tables_[static_cast<std::size_t>(k)].midpoint_readings;
    const Eigen::Matrix<double, 2, 3> et = basis_[k].transpose();
    const CorrectedRotationTangent rotation =
        IntegrateCorrectedRotationTangent(motion.t, motion.readings, midpoints, rate_of);
    const Eigen::Matrix<double, 2, 3> et_rt =
        et * rotation.q.conjugate().toRotationMatrix();
    if (!earth_) {
      residual.segment<2>(row) =
          et * (rotation.q.conjugate() * u_[k] - u_[k + 1]);  // (RES)
      // Q -> Exp(phi) Q moves p = R(Q)^T u by R(Q)^T [u]x phi.
      jacobian.middleRows<2>(row).leftCols<kNumGyroParams>() =
          et_rt * Skew(u_[k]) * rotation.d_phi * d_theta;
      continue;
    }
    const EarthXiJacobian d_q = rotation.d_phi * d_theta;  // Q -> Exp(d_q dxi) Q
    // (RES) with v = exp([w_e,k]x dt) u_k, w_e,k moving with n_k by W cos lat.
    const PoseEarth at = earth.back();
    const double dt = Duration(motion);
    const TurnedVector v = Turn(at.rate * dt, u_[k]);
    const Eigen::Matrix<double, 2, 3> by_north =
        et_rt * v.d_phi * (dt * earth_->horizontal());
    residual.segment<2>(row) = et * (rotation.q.conjugate() * v.value - u_[k + 1]);
    jacobian.middleRows<2>(row).leftCols<kNumGyroParams>() =
        et_rt * Skew(v.value) * d_q + by_north * at.d_north_xi;
    jacobian.block<2, 1>(row, kNumGyroParams + at.chain) = by_north * at.d_north_psi;
    earth.push_back(earth_->Carry(at, rotation.q, d_q, dt, u_[k + 1]));
  }
  if (earth_ && rows_.back() < 0) {  // the last pose starts a chain of its own
    earth.push_back(earth_->Start(u_.back(), headings.back(), earth.back().chain + 1));
  }
  const auto lower = weight_.matrixL();
  lower.solveInPlace(residual.head(m));
  lower.solveInPlace(jacobian.topRows(m));
  int row = m;
  const Eigen::Matrix3d forward = model.InverseJacobianObservation().inverse();  // T R^T
  for (int k = 0; k < n; ++k) {
    if (k > 0 && options_.bias != GyroBiasSource::kAllRests) break;
    const StaticPose& pose = data_.poses[static_cast<std::size_t>(k)];
    const double w = std::sqrt(pose.samples) / data_.gyroscope_sigma;
    if (!earth_) {
      residual.segment<3>(row) =
          w * (pose.gyroscope_mean - model.paper().bias());  // (BIAS)
      jacobian.block<3, 3>(row, kBiasX) = -w * Eigen::Matrix3d::Identity();
      row += 3;
      continue;
    }
    // (BIAS) with l = T R^T w_e,k + b: dl/dxi at a fixed rate is -(R T^-1)^-1 times
    // d w_a / dxi at l (w_a(l(xi)) = w_e,k), plus T R^T d w_e,k / dxi.
    const PoseEarth& e = earth[static_cast<std::size_t>(k)];
    const Eigen::Vector3d l = model.Forward(e.rate);
    const double h = earth_->horizontal();
    residual.segment<3>(row) = w * (pose.gyroscope_mean - l);
    jacobian.block<3, kNumGyroParams>(row, 0) =
        -w * (-forward * model.InverseJacobianParams(l) + forward * h * e.d_north_xi);
    jacobian.block<3, 1>(row, kNumGyroParams + e.chain) =
        -w * forward * h * e.d_north_psi;
    row += 3;
  }
}

std::vector<PoseEarth> IntegrationProblem::EarthAlongPoses(
    const GyroFrameModel& model, const std::vector<double>& headings) const {
  std::vector<PoseEarth> earth;
  if (!earth_) return earth;
  const int n = static_cast<int>(data_.poses.size());
  for (int k = 0; k < n; ++k) {
    if (k == 0 || rows_[static_cast<std::size_t>(k - 1)] < 0) {
      const int chain = k == 0 ? 0 : earth.back().chain + 1;
      earth.push_back(earth_->Start(u_[k], headings[chain], chain));
    }
    if (k + 1 == n || rows_[static_cast<std::size_t>(k)] < 0) continue;
    earth.push_back(earth_->Carry(  // the derivatives are not asked for here
        earth.back(), Rotation(k, model), EarthXiJacobian::Zero(),
        Duration(data_.motions[static_cast<std::size_t>(k)]), u_[k + 1]));
  }
  return earth;
}

std::vector<double> IntegrationProblem::StartingHeadings(
    const GyroFrameModel& model) const {
  std::vector<double> headings(num_headings_, 0.0);
  if (!earth_) return headings;
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double samples = 0.0;
  for (const StaticPose& pose : data_.poses) {
    b += pose.samples * pose.gyroscope_mean;
    samples += pose.samples;
  }
  b /= samples;
  // The least sum of N_k |g_k - T R^T w_e,k(psi) - b|^2 over the chain's poses,
  // with n_k carried from heading 0 and turned about u_k by psi:
  // n(psi) = cos psi n_0 + sin psi dn_0/dpsi (= u x n_0).
  const std::vector<PoseEarth> at_zero = EarthAlongPoses(model, headings);
  std::vector<double> best(num_headings_, std::numeric_limits<double>::infinity());
  for (int step = 0; step < 36; ++step) {
    const double psi = step * std::numbers::pi / 18.0;
    std::vector<double> cost(num_headings_, 0.0);
    for (std::size_t k = 0; k < at_zero.size(); ++k) {
      const PoseEarth& e = at_zero[k];
      const Eigen::Vector3d horizontal = e.rate - e.rate.dot(u_[k]) * u_[k];
      const Eigen::Vector3d rate = e.rate + (std::cos(psi) - 1.0) * horizontal +
                                   std::sin(psi) * earth_->horizontal() * e.d_north_psi;
      const Eigen::Vector3d earth = model.Forward(rate) - model.paper().bias();
      const StaticPose& pose = data_.poses[k];
      cost[e.chain] += pose.samples * (pose.gyroscope_mean - earth - b).squaredNorm();
    }
    for (int c = 0; c < num_headings_; ++c) {
      if (cost[c] < best[c]) {
        best[c] = cost[c];
        headings[c] = psi;
      }
    }
  }
  return headings;
}

std::vector<MotionResidual> IntegrationProblem::MotionResiduals(
    const GyroFrameModel& model, const std::vector<double>& headings) const {
  const std::vector<PoseEarth> earth = EarthAlongPoses(model, headings);
  std::vector<MotionResidual> out(data_.motions.size());
  for (std::size_t k = 0; k < data_.motions.size(); ++k) {
    const int row = rows_[k];
    MotionResidual& m = out[k];
    m.left_out = row < 0;
    if (m.left_out) continue;
    // (RES), v = exp([w_e,k]x dt) u_k with a latitude.
    const Eigen::Vector3d v =
        earth.empty() ? u_[k]
                      : Turn(earth[k].rate * Duration(data_.motions[k]), u_[k]).value;
    const Eigen::Vector3d p = Rotation(static_cast<int>(k), model).conjugate() * v;
    m.r = basis_[k].transpose() * (p - u_[k + 1]);  // (RES)
    m.covariance = covariance_.block<2, 2>(row, row);
    m.chi2 = m.r.dot(m.covariance.ldlt().solve(m.r));
  }
  return out;
}

GyroParamVector StartingPoint(const IntegrationData& data) {
  GyroParamVector xi = GyroParamVector::Zero();
  xi.segment<3>(kBiasX) = data.poses.front().gyroscope_mean;
  return xi;
}

// The unknowns of the solve: all twelve, or the nine but b (initial rest: b fixed
// at the start's g_0); then the headings psi_c, columns 12 + c of the Jacobian.
class FreeParameters {
 public:
  FreeParameters(GyroBiasSource bias, const GyroParamVector& start, int headings)
      : start_(start), headings_(headings) {
    for (int j = 0; j < kNumGyroParams; ++j) {
      const bool is_bias = j >= kBiasX && j <= kBiasZ;
      if (bias != GyroBiasSource::kInitialRest || !is_bias) index_.push_back(j);
    }
    xi_count_ = static_cast<int>(index_.size());
    for (int c = 0; c < headings; ++c) index_.push_back(kNumGyroParams + c);
  }
  GyroParamVector Full(const Eigen::VectorXd& x) const {
    GyroParamVector xi = start_;
    for (int i = 0; i < xi_count_; ++i) xi[index_[static_cast<std::size_t>(i)]] = x[i];
    return xi;
  }
  std::vector<double> Headings(const Eigen::VectorXd& x) const {
    return {x.data() + xi_count_, x.data() + x.size()};
  }
  Eigen::VectorXd Reduced(const GyroParamVector& xi,
                          const std::vector<double>& headings) const {
    Eigen::VectorXd x(index_.size());
    for (int i = 0; i < xi_count_; ++i) x[i] = xi[index_[static_cast<std::size_t>(i)]];
    for (int c = 0; c < headings_; ++c) x[xi_count_ + c] = headings[c];
    return x;
  }
  Eigen::MatrixXd Columns(const Eigen::MatrixXd& m) const {
    return m(Eigen::all, index_);
  }
  // The twelve's columns and rows of the solve's covariance.
  GyroParamMatrix XiBlock(const Eigen::MatrixXd& covariance) const {
    GyroParamMatrix c = GyroParamMatrix::Zero();
    for (int a = 0; a < xi_count_; ++a) {
      for (int b = 0; b < xi_count_; ++b) {
        c(index_[a], index_[b]) = covariance(a, b);
      }
    }
    return c;
  }
  const std::vector<int>& index() const { return index_; }
  int xi_count() const { return xi_count_; }

 private:
  GyroParamVector start_;
  int headings_;
  int xi_count_ = 0;
  std::vector<int> index_;
};

// The solve's residual and Jacobian of the free parameters, in one pass over the
// samples: the solver asks for J only at the point of the residual it evaluated
// last (the start, or a step it has just accepted), so each residual's pass computes
// J too and keeps it for that request; a rejected step's J is the price (these fits
// accept nearly every step).
class OnePassEvaluation {
 public:
  OnePassEvaluation(const IntegrationProblem& problem, const FreeParameters& free)
      : problem_(problem), free_(free) {}
  // Valid while this object lives.
  NonlinearLeastSquaresProblem Problem() {
    return {
        .num_residuals = problem_.num_residuals(),
        .residual =
            [this](const Eigen::VectorXd& x, Eigen::VectorXd& r) {
              Evaluate(x, r, last_jacobian_);
              jacobian_at_ = x;
            },
        .jacobian =
            [this](const Eigen::VectorXd& x, Eigen::MatrixXd& j) {
              if (x == jacobian_at_) {
                j = last_jacobian_;
                return;
              }
              Eigen::VectorXd r(problem_.num_residuals());
              Evaluate(x, r, j);
            },
    };
  }

 private:
  void Evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& r, Eigen::MatrixXd& j) {
    const GyroParamVector xi = free_.Full(x);
    if (!GyroFrameModel::Admits(xi)) {
      r.setConstant(std::numeric_limits<double>::quiet_NaN());
      j.setConstant(r.size(), x.size(), std::numeric_limits<double>::quiet_NaN());
      return;
    }
    problem_.Evaluate(GyroFrameModel(xi), free_.Headings(x), r, full_);
    j = free_.Columns(full_);
  }

  const IntegrationProblem& problem_;
  const FreeParameters& free_;
  Eigen::MatrixXd full_;           // J of the twelve
  Eigen::MatrixXd last_jacobian_;  // of the free ones at jacobian_at_
  Eigen::VectorXd jacobian_at_;
};

// (FIX): the covariance of the nine fitted at a fixed b, and of b itself.
GyroParamMatrix FixedBiasCovariance(const FreeParameters& nine,
                                    const Eigen::MatrixXd& c_f,
                                    const Eigen::MatrixXd& j_b,
                                    const Eigen::MatrixXd& j_f, double bias_variance) {
  const Eigen::MatrixXd gain = -c_f * j_f.transpose() * j_b;  // G
  const Eigen::Matrix3d sigma_b = bias_variance * Eigen::Matrix3d::Identity();
  const Eigen::MatrixXd free = c_f + gain * sigma_b * gain.transpose();
  const Eigen::MatrixXd cross = gain * sigma_b;
  GyroParamMatrix cov = GyroParamMatrix::Zero();
  const std::vector<int>& index = nine.index();
  for (std::size_t a = 0; a < index.size(); ++a) {
    for (std::size_t b = 0; b < index.size(); ++b) cov(index[a], index[b]) = free(a, b);
    for (int b = 0; b < 3; ++b) {
      cov(index[a], kBiasX + b) = cross(a, b);
      cov(kBiasX + b, index[a]) = cross(a, b);
    }
  }
  cov.block<3, 3>(kBiasX, kBiasX) = sigma_b;
  return cov;
}

}  // namespace

void ValidateIntegrationData(const IntegrationData& data, const CalibrationModel& accel,
                             double gravity, const IntegrationOptions& options) {
  const std::size_t n = data.poses.size();
  if (n < 2) Reject("poses", std::to_string(n) + " poses: need at least 2");
  if (data.motions.size() != n - 1) {
    Reject("motions", std::to_string(data.motions.size()) + " motions for " +
                          std::to_string(n) + " poses: need one between each two");
  }
  CheckPositive("accelerometer_sigma", data.accelerometer_sigma);
  CheckPositive("gyroscope_sigma", data.gyroscope_sigma);
  if (!(std::isfinite(gravity) && gravity > 0.0)) {
    throw std::invalid_argument("gravity = " + NumberText(gravity) +
                                " must be finite and > 0");
  }
  for (std::size_t k = 0; k < n; ++k) {
    const StaticPose& pose = data.poses[k];
    const std::string field = "poses[" + std::to_string(k) + "]";
    if (pose.samples < 1) Reject(field + ".samples", "must be >= 1");
    if (!pose.accelerometer_mean.allFinite() || !pose.gyroscope_mean.allFinite()) {
      Reject(field, "means must be finite");
    }
    if (!(accel.Inverse(pose.accelerometer_mean).norm() > 0.0)) {
      Reject(field + ".accelerometer_mean", "is the accelerometer's bias: no direction");
    }
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    ValidateMotion(data.motions[k], "motions[" + std::to_string(k) + "]");
  }
  if (options.latitude_rad) {
    if (!(std::abs(*options.latitude_rad) <= std::numbers::pi / 2.0)) {
      throw std::invalid_argument(
          "IntegrationOptions.latitude_rad: " + NumberText(*options.latitude_rad) +
          " must be in [-pi/2, pi/2]");
    }
    if (options.bias != GyroBiasSource::kAllRests) {
      throw std::invalid_argument(
          "IntegrationOptions.latitude_rad: the headings need the bias from every "
          "rest (GyroBiasSource::kAllRests)");
    }
  }
  const int unknowns = kNumGyroParams + NumHeadings(data, options);
  if (NumResiduals(data, options) < unknowns) {
    Reject("poses", std::to_string(n) + " poses give " +
                        std::to_string(NumResiduals(data, options)) +
                        " residuals: need at least " + std::to_string(unknowns));
  }
}

int IntegrationChains(const IntegrationData& data) {
  return 1 + static_cast<int>(std::ranges::count_if(
                 data.motions, [](const GyroMotion& m) { return m.left_out; }));
}

namespace {

void CheckHeadings(const IntegrationData& data, const IntegrationOptions& options,
                   const std::vector<double>& headings) {
  if (static_cast<int>(headings.size()) != NumHeadings(data, options)) {
    throw std::invalid_argument(std::to_string(headings.size()) + " headings for " +
                                std::to_string(NumHeadings(data, options)) +
                                " chains (one a chain with a latitude, none without)");
  }
}

// psi_c, their a-priori sd and w_e,k of the estimate.
void SetEarthRate(const IntegrationProblem& problem, const FreeParameters& free,
                  const NonlinearLeastSquaresResult& fit, GyroEstimate& estimate) {
  if (problem.num_headings() == 0) return;
  estimate.heading_rad = free.Headings(fit.x);
  for (int c = 0; c < problem.num_headings(); ++c) {
    const int i = free.xi_count() + c;
    estimate.heading_sd_rad.push_back(std::sqrt(fit.covariance_unscaled(i, i)));
  }
  for (const PoseEarth& e :
       problem.EarthAlongPoses(GyroFrameModel(estimate.xi), estimate.heading_rad)) {
    estimate.earth_rate.push_back(e.rate);
  }
}

}  // namespace

GyroEstimate CalibrateGyroByIntegration(const IntegrationData& data,
                                        const CalibrationModel& accelerometer,
                                        double gravity,
                                        const IntegrationOptions& options) {
  ValidateIntegrationData(data, accelerometer, gravity, options);
  IntegrationProblem problem(data, accelerometer, gravity, options);
  const GyroParamVector start = StartingPoint(data);
  problem.SetWeight(GyroFrameModel(start));
  const FreeParameters free(options.bias, start, problem.num_headings());
  OnePassEvaluation evaluation(problem, free);
  const NonlinearLeastSquaresResult fit = SolveNonlinearLeastSquares(
      evaluation.Problem(),
      free.Reduced(start, problem.StartingHeadings(GyroFrameModel(start))),
      options.solver);
  GyroEstimate estimate;
  estimate.xi = free.Full(fit.x);
  estimate.residuals = problem.num_residuals();
  estimate.variance_factor =
      options.bias == GyroBiasSource::kInitialRest
          ? fit.residual.squaredNorm() / (estimate.residuals - kNumGyroParams)
          : fit.residual_variance;
  estimate.iterations = fit.iterations;
  estimate.status = fit.status;
  estimate.message = fit.message;
  if (fit.covariance_unscaled.size() == 0 || !fit.ok()) return estimate;
  if (options.bias != GyroBiasSource::kInitialRest) {
    estimate.covariance = free.XiBlock(fit.covariance_unscaled);
    SetEarthRate(problem, free, fit, estimate);
    return estimate;
  }
  Eigen::VectorXd r;
  Eigen::MatrixXd jacobian;
  problem.Evaluate(GyroFrameModel(estimate.xi), {}, r, jacobian);
  const double first = data.poses.front().samples;
  estimate.covariance = FixedBiasCovariance(
      free, fit.covariance_unscaled, jacobian.middleCols<3>(kBiasX),
      free.Columns(jacobian), data.gyroscope_sigma * data.gyroscope_sigma / first);
  return estimate;
}

IntegrationResiduals EvaluateIntegrationResiduals(
    const IntegrationData& data, const CalibrationModel& accelerometer, double gravity,
    const GyroFrameModel& gyroscope, const GyroFrameModel& weight_at,
    const IntegrationOptions& options, const std::vector<double>& headings_rad) {
  ValidateIntegrationData(data, accelerometer, gravity, options);
  CheckHeadings(data, options, headings_rad);
  IntegrationProblem problem(data, accelerometer, gravity, options);
  problem.SetWeight(weight_at);
  IntegrationResiduals result;
  problem.Evaluate(gyroscope, headings_rad, result.residual, result.jacobian);
  return result;
}

GyroParamMatrix IntegrationInformation(const IntegrationData& data,
                                       const CalibrationModel& accelerometer,
                                       const GyroFrameModel& gyroscope, double gravity,
                                       const IntegrationOptions& options,
                                       const std::vector<double>& headings_rad) {
  const IntegrationResiduals r = EvaluateIntegrationResiduals(
      data, accelerometer, gravity, gyroscope, gyroscope, options, headings_rad);
  const Eigen::MatrixXd info = r.jacobian.transpose() * r.jacobian;
  const int h = static_cast<int>(headings_rad.size());
  if (h == 0) return info;
  const Eigen::MatrixXd cross = info.topRightCorner(kNumGyroParams, h);
  return info.topLeftCorner<kNumGyroParams, kNumGyroParams>() -
         cross * info.bottomRightCorner(h, h).ldlt().solve(cross.transpose());
}

std::vector<MotionResidual> IntegrationMotionResiduals(
    const IntegrationData& data, const CalibrationModel& accelerometer, double gravity,
    const GyroFrameModel& gyroscope, const IntegrationOptions& options,
    const std::vector<double>& headings_rad) {
  ValidateIntegrationData(data, accelerometer, gravity, options);
  CheckHeadings(data, options, headings_rad);
  IntegrationProblem problem(data, accelerometer, gravity, options);
  problem.SetWeight(gyroscope);
  return problem.MotionResiduals(gyroscope, headings_rad);
}

}  // namespace mpcal::estimators
