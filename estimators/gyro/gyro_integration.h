// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The gyroscope's calibration without a turntable: from the rotations between the
// accelerometer's static poses [Tedaldi2014]. The gyro's integrated rotation over
// the motion from pose k to pose k+1 must carry the gravity direction the
// calibrated accelerometer measured at k onto the one it measured at k+1.
//
// Model: the gyroscope's Eq. (4) turned into the accelerometer's frame,
// w_a = R(rho) T^-1 (l - b) (gyro_frame_model.h), 12 parameters xi_g.
//
// Data of n static poses, in time order, and the n - 1 motions between them:
//   a_k, g_k  the accelerometer's and the gyroscope's mean readings over the N_k
//             samples of pose k                           [m/s^2], [rad/s]
//   motion k  the gyro's samples from the last sample of pose k to the first of
//             pose k+1, on their own times
//
//   u_k   = x_k / |x_k|,  x_k = T_a^-1 (a_k - b_a)    gravity's direction, by the
//           accelerometer's calibration (MPM on the same poses)
//   Q_k   = the rotation of the body over motion k, body at k -> body at k+1, by
//           integrating w_a(l) of every sample (rotation_integration.h)
//   p_k   = R(Q_k)^T u_k                              u_k seen from pose k+1
//
//   r_k   = E_k+1^T (p_k - u_k+1)     (2 per motion)                          (RES)
//   r_b,k = g_k - b                   (3 per bias pose)                       (BIAS)
//
// E_k+1 (3 x 2) = PerpendicularBasis(u_k+1): the two components that a rotation
// error can change (p and u are unit vectors). The bias (GyroBiasSource):
//   initial rest  b = g_0, fixed: the mean of the first pose (the initial static
//                 stretch), as the toolkits take it [Tedaldi2014]; the fit is over
//                 the other nine, with one (BIAS) row at pose 0 that is then 0
//   all rests     every pose's (BIAS) rows: each rest an observation of zero rate,
//                 b estimated jointly with the rotations
//   initial rest observed   pose 0's (BIAS) rows only, b fitted: the efficient
//                 estimator of a log whose motions the model explains, which the
//                 integration study (experiments/engine/integration_trial.h) runs
//                 against IntegrationInformation; under a misfit of the motions b
//                 leaves g_0, so a calibration of a real log takes one of the two
//                 above
// The Earth's rate (IntegrationOptions.latitude_rad; without it, at rest the
// gyroscope reads b and the Earth's 7.3e-5 rad/s is not modelled). The gyroscope
// reads the rate against inertial space; the poses are still against the Earth,
// which turns at W = 7.292115e-5 rad/s about its axis, at latitude lat
// W (cos lat north + sin lat up). At pose k, in the accelerometer's frame,
//
//   w_e,k = W (cos lat n_k + sin lat u_k)                               (EARTH)
//
//   n_k   north: n_c = E_c (cos psi_c, sin psi_c) at the first pose c of a chain
//         (poses joined by the motions the fit uses; a left-out motion starts the
//         next), E_c = PerpendicularBasis(u_c), psi_c fitted; then carried by each
//         motion, n_k+1 = R(Q_k)^T exp([w_e,k]x dt_k) n_k, made perpendicular to
//         u_k+1 and of unit length (dt_k the motion's duration)
//
// and the rows become
//
//   p_k   = R(Q_k)^T exp([w_e,k]x dt_k) u_k                               (RES)
//   r_b,k = g_k - T R^T w_e,k - b                                        (BIAS)
//
// exactly, since the Earth's turn over a motion is one fixed rotation in the
// Earth's frame, w_e,k dt_k in pose k's: the body's rotation against the Earth is
// exp(-[w_e,k]x dt_k) R(Q_k). The Jacobian stays exact: n_k's derivatives by psi_c
// and by xi_g (through the Q_j that carried it) are carried along with it, and
// d l / d xi_g of the rest's l = T R^T w_e,k + b is -(R T^-1)^-1 d w_a / d xi_g.
// The headings need the bias from every rest (GyroBiasSource::kAllRests).
//
// Weight. The residuals are whitened by their covariance at the start, to first
// order in the noise (white, per sample: sigma_a, sigma_g):
//
//   dr_k = E^T (R_k^T du_k - du_k+1 + [p_k]x dphi_k)
//   du   = (P_k/|x_k|) (T_a^-1 da_k + dx_k/dxi_a K_a da),  P_k = I - u_k u_k^T
//   Cov(da_k) = sigma_a^2 / N_k I,  K_a = d xi_a / d a: the MPM fit's own gain,
//        -(sum A_i^T W_i A_i)^-1 A_i^T W_i B_i (its Gauss-Helmert rows at the
//        estimate, W_i = N_i / (sigma_a^2 B_i B_i^T)), so that the
//        accelerometer's calibration error, shared by every u_k, is in the weight
//   dphi_k = sum_j a_j R_j^T S dl_j,  Cov = sigma_g^2 sum_j a_j^2 R_j^T S S^T R_j
//        S = R T^-1, a_j the scheme's weight of sample j (SampleWeights), R_j the
//        rotation from sample j's time to the motion's end
//   Cov(r_b,k) = sigma_g^2 / N_k I
//
// The residuals of different motions are correlated through the u_k they share
// and through K_a; the weight is the dense covariance's Cholesky factor. The fit is
// the project's Levenberg-Marquardt (nonlinear_least_squares.h) with the scheme's
// exact Jacobian (rotation_integration.h), from xi_g = 0 but b = g_0: 12 dense
// unknowns and ~100 residuals need no sparse solver, and the tangent of the scheme
// is cheaper and more exact than automatic differentiation through it, so Ceres
// Solver would add a dependency and nothing else.
//
// Covariance. All rests, initial rest observed: (J^T J)^-1 of the whitened residuals, the
// inverse of the information below at the estimate: the Cramer-Rao bound of xi_g from
// these residuals [Kay1993, Sec. 3.9], under white noise, evaluated at the truth by
// IntegrationInformation. Initial rest: the nine are fitted at b = g_0, so the
// error of g_0 (Cov = sigma_g^2 / N_0 I) carries into them through the fit's gain,
// to first order (J_f, J_b the columns of the free nine and of b):
//
//   C_f = (J_f^T J_f)^-1,  G = -C_f J_f^T J_b,  Sigma_b = sigma_g^2 / N_0 I
//   Cov = [C_f + G Sigma_b G^T, G Sigma_b; Sigma_b G^T, Sigma_b]           (FIX)
//
// (the motions' information on b is not used, so IntegrationInformation, which
// counts it, is a bound this estimate comes within that much of).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "estimators/gyro/gyro_frame_model.h"
#include "estimators/model/calibration_model.h"
#include "estimators/model/estimate.h"
#include "estimators/solvers/nonlinear_least_squares.h"

namespace mpcal::estimators {

struct StaticPose {
  Eigen::Vector3d accelerometer_mean = Eigen::Vector3d::Zero();  // a_k [m/s^2]
  Eigen::Vector3d gyroscope_mean = Eigen::Vector3d::Zero();      // g_k [rad/s]
  int samples = 0;                                               // N_k >= 1
};

struct GyroMotion {
  std::vector<double> t;                  // [s], strictly increasing, >= 2 samples
  std::vector<Eigen::Vector3d> readings;  // [rad/s] at t
  // No (RES) rows: its readings do not give its rotation (a sample at the ADC's
  // rail). Poses k and k+1 then keep their other motions and their (BIAS) rows.
  bool left_out = false;
};

struct IntegrationData {
  std::vector<StaticPose> poses;     // n >= 2, in time order
  std::vector<GyroMotion> motions;   // n - 1: motion k from pose k to pose k+1
  double accelerometer_sigma = 0.0;  // per-sample white noise [m/s^2], > 0
  double gyroscope_sigma = 0.0;      // per-sample white noise [rad/s], > 0
};

enum class GyroBiasSource {
  kInitialRest,          // b fixed to the first pose's mean: the initial static stretch
  kAllRests,             // (BIAS) at every pose: estimated jointly with the rotations
  kInitialRestObserved,  // (BIAS) at the first pose only, b fitted
};

struct IntegrationOptions {
  GyroBiasSource bias = GyroBiasSource::kInitialRestObserved;
  // The accelerometer was calibrated by MPM (diagonal weight) on these poses'
  // means: its error is in the weight (K_a above). false: it is known exactly.
  bool accelerometer_from_poses = true;
  // The site's latitude [rad], |lat| <= pi/2: the Earth's rate (EARTH) is
  // modelled, with one heading psi_c a chain fitted beside the twelve.
  std::optional<double> latitude_rad = std::nullopt;
  NonlinearLeastSquaresOptions solver;
};

struct GyroEstimate {
  GyroParamVector xi = GyroParamVector::Zero();
  // The a-priori covariance at xi: (J^T J)^-1 of the whitened residuals, or (FIX).
  GyroParamMatrix covariance = GyroParamMatrix::Zero();
  double variance_factor = 0.0;  // sigma0^2 = |r|^2 / (m - 12) of the whitened r
  int residuals = 0;             // m (with the one (BIAS) row of a fixed b)
  // With a latitude: psi_c of each chain and its a-priori sd [rad], and w_e,k of
  // each pose [rad/s, accelerometer's frame]; empty without.
  std::vector<double> heading_rad;
  std::vector<double> heading_sd_rad;
  std::vector<Eigen::Vector3d> earth_rate;
  int iterations = 0;
  Status status = Status::kInvalidInput;
  std::string message;  // empty when converged

  bool ok() const { return status == Status::kConverged; }
};

// Throws std::invalid_argument naming the field: fewer than 2 poses, motions not n
// - 1, a motion with fewer than 2 samples or sizes that differ or times that do
// not increase, a non-finite mean or reading, N_k < 1, a sigma or the gravity not
// finite and > 0, an accelerometer mean at its bias (no direction), fewer
// residuals than the unknowns, or a latitude beyond +-pi/2 or without kAllRests.
void ValidateIntegrationData(const IntegrationData& data, const CalibrationModel& accel,
                             double gravity, const IntegrationOptions& options);

// The fit; the accelerometer's calibration (and gravity, for K_a) as given.
// Throws what ValidateIntegrationData throws.
GyroEstimate CalibrateGyroByIntegration(const IntegrationData& data,
                                        const CalibrationModel& accelerometer,
                                        double gravity,
                                        const IntegrationOptions& options = {});

// The number of chains (EARTH): 1 + the motions left out.
int IntegrationChains(const IntegrationData& data);

// What the fit minimises: the whitened residuals (RES) then (BIAS), and their
// Jacobian (m x (12 + the headings)), at `gyroscope` and `headings_rad` (one a
// chain with a latitude, none without), weighted at `weight_at`. Throws
// std::invalid_argument for a wrong number of headings.
struct IntegrationResiduals {
  Eigen::VectorXd residual;
  Eigen::MatrixXd jacobian;
};
IntegrationResiduals EvaluateIntegrationResiduals(
    const IntegrationData& data, const CalibrationModel& accelerometer, double gravity,
    const GyroFrameModel& gyroscope, const GyroFrameModel& weight_at,
    const IntegrationOptions& options = {}, const std::vector<double>& headings_rad = {});

// J^T J of the whitened residuals at `gyroscope`, weighted at it: on noise-free
// data at the truth, the Fisher information of xi_g (its inverse the bound). With
// a latitude, the information of xi_g with the headings unknown: the Schur
// complement of their block.
GyroParamMatrix IntegrationInformation(const IntegrationData& data,
                                       const CalibrationModel& accelerometer,
                                       const GyroFrameModel& gyroscope, double gravity,
                                       const IntegrationOptions& options = {},
                                       const std::vector<double>& headings_rad = {});

// Each motion's (RES) before whitening, at `gyroscope` and weighted at it: r_k
// [rad] in the basis E_k+1 and its 2 x 2 block of the residuals' covariance, the
// a-priori one of the weight above (the twelve fitted parameters take up 12 of the
// m degrees of freedom in all, so at the estimate the sum of the chi2 below is
// m - 12 on average, not m). chi2 = r^T C^-1 r, chi-square with 2 degrees of
// freedom under the model. A left-out motion has no row: left_out and r = 0.
struct MotionResidual {
  bool left_out = false;
  Eigen::Vector2d r = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  double chi2 = 0.0;
};
std::vector<MotionResidual> IntegrationMotionResiduals(
    const IntegrationData& data, const CalibrationModel& accelerometer, double gravity,
    const GyroFrameModel& gyroscope, const IntegrationOptions& options = {},
    const std::vector<double>& headings_rad = {});

}  // namespace mpcal::estimators
