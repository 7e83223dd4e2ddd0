// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The correction of a fitted CalibrationModel in the forms other calibration tools
// read and write, and back. Every form is a linear correction of the reading l,
//
//   x_F = M_F (l - o)                                                    (C1)
//
// into an orthonormal frame F, with the same bias o = b; the forms differ only in the
// structure they impose on M_F, and hence in the frame F they put the output in.
//
// The frame of the model, B [Paper, Eq. (4)]: l = T x_B + b with T lower triangular,
// row j of T the gain times the direction of sensor axis j, so that the sensor x axis
// lies along x_B and the sensor y axis in the x_B-y_B plane. Its correction is
// x_B = T^-1 (l - b), T^-1 lower triangular.
//
// A frame change x_B = R x_F (R a rotation) changes M_F = R^T T^-1: the nine numbers
// of a full M_F are the six of the model plus the three of R. Every conversion below
// is exact (no small-angle step) and states the rotation it implies; a round trip
// returns the model to rounding.
//
// Symbols: l reading and x true input [sensor units: m/s^2 or rad/s]; b, o bias
// [sensor units]; M_F, T, R dimensionless.

#include <Eigen/Core>

#include "estimators/model/calibration_model.h"

namespace mpcal::estimators {

// Tolerance of the structural checks (a zero above or below the diagonal, relative
// to the largest entry of the matrix; a unit diagonal).
// 1e-12 is ~10^4 times the rounding of a 3 x 3 inverse or product of well-conditioned
// matrices (~1e-16) and ~10^6 times below any physical cross-axis term (1e-6 rad).
inline constexpr double kStructureTolerance = 1e-12;

// The convention-free form: a 3 x 3 matrix and a 3-vector,
//
//   x_B = M (l - o),   M = T(xi)^-1,  o = b                               (C2)
//
// in the model's frame B, so M is lower triangular with a positive diagonal.
struct LinearCorrection {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // o [sensor units]
};

// A model together with the frame of the form it was read from:
//   x_B = rotation_model_from_form * x_F,
// B the model's frame, F the frame of the form (a rotation: orthonormal, det +1).
struct ModelInFrame {
  CalibrationModel model;
  Eigen::Matrix3d rotation_model_from_form = Eigen::Matrix3d::Identity();
};

// (C2) from the model: M = T^-1, o = b.
LinearCorrection ToLinearCorrection(const CalibrationModel& model);
// The model from (C2): T = M^-1, b = o, then SF_j = T_jj - 1, th_yz = -T_10,
// th_zy = T_20, th_zx = -T_21 [Paper, Eq. (4)]. M^-1 is lower triangular with a
// positive diagonal exactly when M is; a strictly upper entry above
// kStructureTolerance is rejected (a full M is a correction into another frame: see
// ModelFromGeneralCorrection). Throws std::invalid_argument naming the entry and
// its value ("LinearCorrection.M(0, 1) = 0.01 must be 0 ..."), also for a non-finite
// entry or a diagonal entry <= 0.
CalibrationModel FromLinearCorrection(const LinearCorrection& correction);

// Any correction x_F = M (l - o) into an orthonormal frame F, with det M > 0, as a
// model and a frame: the QL decomposition
//
//   M = R L,  R a rotation, L lower triangular with a positive diagonal   (C3)
//
// (unique for det M > 0) gives T = L^-1 and x_B = L (l - o) = R^T x_F, so
// rotation_model_from_form = R^T. Throws std::invalid_argument for a non-finite
// entry or det M <= 0 (a reflection: an axis flipped, which the model excludes).
ModelInFrame ModelFromGeneralCorrection(const LinearCorrection& correction);

// The misalignment x scale x bias form of the multi-position calibration of
// [Tedaldi2014], as the toolkit published with it defines it (its "body frame"
// special case, checked in the toolkit's public header: the calibrated reading is
// X' = T K (X - B), T the misalignment, K the scale, B the bias):
//
//   x_U = T_a K_a (l - B)                                                  (C4)
//
//         [ 1  -a_yz   a_zy ]          [ s_x  0    0  ]
//   T_a = [ 0    1    -a_zx ],   K_a = [ 0   s_y   0  ]
//         [ 0    0      1   ]          [ 0    0   s_z ]
//
// T_a unit upper triangular (misalignment), K_a diagonal and positive (scale, which
// multiplies the reading, so s_j ~ 1 / (1 + SF_j)), B the bias [sensor units]. The
// product U = T_a K_a is upper triangular with a positive diagonal; the model's
// T^-1 is lower triangular, so (C4) holds the same correction only in another frame
// U (the toolkit's "body" frame): with the QR decomposition T^-1 = Q U (Q a
// rotation, U upper triangular with a positive diagonal, unique), x_B = Q x_U. The
// forward map l = U^-1 x_U + B has U^-1 upper triangular, so, reading its rows as
// the sensor axes as Eq. (4) reads the rows of T, the sensor z axis lies along z_U
// and the sensor y axis in the y_U-z_U plane. (Reading instead the columns of T_a
// as the sensor axes, a first-order picture of a misalignment matrix, puts the
// sensor x axis along x_U; the two pictures differ at first order in the angles.
// The conversion is exact in (C1) whichever picture one takes.)
struct UpperTriangularCorrection {
  Eigen::Matrix3d misalignment = Eigen::Matrix3d::Identity();  // T_a
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();             // diag(K_a)
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();              // B [sensor units]
};
struct UpperTriangularForm {
  UpperTriangularCorrection correction;
  Eigen::Matrix3d rotation_model_from_form = Eigen::Matrix3d::Identity();  // Q
};

// (C4) from the model: T^-1 = Q U, K_a = diag(U), T_a = U K_a^-1, B = b.
UpperTriangularForm ToUpperTriangularCorrection(const CalibrationModel& model);
// The model from (C4): M = T_a K_a into (C3). Throws std::invalid_argument naming the
// field and value unless the entries are finite, T_a is upper triangular with a unit
// diagonal (within kStructureTolerance) and every s_j > 0. (The toolkit's general
// case, a full T_a of six angles, is any correction: ModelFromGeneralCorrection
// with M = T_a K_a.)
ModelInFrame FromUpperTriangularCorrection(const UpperTriangularCorrection& correction);

// The "scale-misalignment" IMU model of the camera-IMU calibrator of [Rehder2016]
// (checked in its public source: accelerometer a = M a_i + b, gyroscope
// w = M (C_gyro_i w_i) + A (C_gyro_i a_i) + b, with a_i, w_i in the IMU frame and each
// M a lower-triangular matrix, the identity at the start):
//
//   l = M C x_I + b                                                        (C5)
//
// M lower triangular (scale and misalignment), C = C_gyro_i the rotation from the
// IMU frame I to the gyroscope frame (the identity for the accelerometer), b the
// bias. M is the model's T and the frame C x_I is the model's B: x_B = C x_I. The
// gyroscope's acceleration sensitivity A has no counterpart in Eq. (4): (C5) is
// (C1) only where A = 0 (or its term has been removed from the reading).
struct LowerTriangularIntrinsics {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();  // b [sensor units]
  Eigen::Matrix3d rotation_sensor_from_imu = Eigen::Matrix3d::Identity();  // C
};

// (C5) from the model: M = T, b, C = I (the IMU frame I is the model's frame B).
LowerTriangularIntrinsics ToLowerTriangularIntrinsics(const CalibrationModel& model);
// The model from (C5): T = M, b; rotation_model_from_form = C (x_B = C x_I). Throws
// std::invalid_argument naming the field and value unless the entries are finite, M
// is lower triangular (within kStructureTolerance) with a positive diagonal and C is
// a rotation: max |C^T C - I| <= kUnitVectorTolerance (unit_vector.h: a rotation
// typed with seven significant digits passes) and det C > 0. C is returned as given.
ModelInFrame FromLowerTriangularIntrinsics(const LowerTriangularIntrinsics& intrinsics);

}  // namespace mpcal::estimators
