// SPDX-License-Identifier: BSD-3-Clause
// The correction of a CalibrationModel in other tools' forms; the equations (C1)-(C5)
// and the frames are in calibration_conventions.h.
#include "estimators/model/calibration_conventions.h"

#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>
#include <stdexcept>
#include <string>

#include "estimators/base/number_text.h"
#include "estimators/model/unit_vector.h"

namespace mpcal::estimators {
namespace {

[[noreturn]] void RejectEntry(const std::string& field, int row, int col, double value,
                              const std::string& constraint) {
  throw std::invalid_argument(field + "(" + std::to_string(row) + ", " +
                              std::to_string(col) + ") = " + NumberText(value) +
                              " must be " + constraint);
}

void RequireFinite(const std::string& field, const Eigen::Matrix3d& m) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(m(r, c))) RejectEntry(field, r, c, m(r, c), "finite");
    }
  }
}

void RequireFinite(const std::string& field, const Eigen::Vector3d& v) {
  for (int j = 0; j < 3; ++j) {
    if (!std::isfinite(v[j])) {
      throw std::invalid_argument(field + "[" + std::to_string(j) +
                                  "] = " + NumberText(v[j]) + " must be finite");
    }
  }
}

// Every entry strictly above (upper = true) or below the diagonal within
// kStructureTolerance of the largest entry: a triangular matrix to rounding.
void RequireTriangular(const std::string& field, const Eigen::Matrix3d& m, bool lower,
                       const std::string& why) {
  const double tolerance = kStructureTolerance * m.cwiseAbs().maxCoeff();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      const bool off_structure = lower ? c > r : c < r;
      if (off_structure && std::abs(m(r, c)) > tolerance) {
        RejectEntry(field, r, c, m(r, c), "0 (" + why + ")");
      }
    }
  }
}

// The model of Eq. (4) from its lower-triangular T with a positive diagonal:
// SF_j = T_jj - 1, th_yz = -T_10, th_zy = T_20, th_zx = -T_21.
CalibrationModel ModelFromLowerT(const Eigen::Matrix3d& t, const Eigen::Vector3d& bias) {
  const Eigen::Vector3d scale_factor = t.diagonal().array() - 1.0;
  const Eigen::Vector3d theta(-t(1, 0), t(2, 0), -t(2, 1));  // (4)
  return CalibrationModel::FromParts(scale_factor, bias, theta);
}

// The inverse of a lower-triangular matrix, by forward substitution: exactly lower
// triangular (the zeros above the diagonal stay zeros).
Eigen::Matrix3d LowerInverse(const Eigen::Matrix3d& lower) {
  const Eigen::Matrix3d inverse =
      lower.triangularView<Eigen::Lower>().solve(Eigen::Matrix3d::Identity());
  return inverse.triangularView<Eigen::Lower>();
}

struct RotationTimesTriangular {
  Eigen::Matrix3d rotation;
  Eigen::Matrix3d triangular;  // positive diagonal
};

// M = Q U, U upper triangular: Householder QR with the signs moved so that diag(U)
// > 0 (Q D D U with D = diag(sign U_jj)); unique for an invertible M.
RotationTimesTriangular PositiveQr(const Eigen::Matrix3d& m) {
  const Eigen::HouseholderQR<Eigen::Matrix3d> qr(m);
  const Eigen::Matrix3d u = qr.matrixQR().triangularView<Eigen::Upper>();
  const Eigen::Vector3d signs = u.diagonal().array().sign();
  const Eigen::Matrix3d q = qr.householderQ();
  return {q * signs.asDiagonal(), signs.asDiagonal() * u};
}

// M = R L, L lower triangular (C3): with the exchange matrix P (P^2 = I), P M P =
// (P R P)(P L P) and P L P is upper triangular, so the QR of P M P gives both.
RotationTimesTriangular PositiveQl(const Eigen::Matrix3d& m) {
  const Eigen::Matrix3d p = Eigen::Matrix3d::Identity().rowwise().reverse();
  const RotationTimesTriangular qr = PositiveQr(p * m * p);
  const Eigen::Matrix3d lower = p * qr.triangular * p;
  return {p * qr.rotation * p, lower.triangularView<Eigen::Lower>()};
}

}  // namespace

LinearCorrection ToLinearCorrection(const CalibrationModel& model) {
  return {model.InverseJacobianObservation(), model.bias()};  // (C2)
}

CalibrationModel FromLinearCorrection(const LinearCorrection& correction) {
  RequireFinite("LinearCorrection.M", correction.M);
  RequireFinite("LinearCorrection.offset", correction.offset);
  RequireTriangular("LinearCorrection.M", correction.M, /*lower=*/true,
                    "M = T^-1 is lower triangular in the model's frame; a full M is a "
                    "correction into another frame, see ModelFromGeneralCorrection");
  for (int j = 0; j < 3; ++j) {
    if (!(correction.M(j, j) > 0.0)) {
      RejectEntry("LinearCorrection.M", j, j, correction.M(j, j),
                  "> 0 (axis not flipped)");
    }
  }
  return ModelFromLowerT(LowerInverse(correction.M), correction.offset);  // (C2)
}

ModelInFrame ModelFromGeneralCorrection(const LinearCorrection& correction) {
  RequireFinite("LinearCorrection.M", correction.M);
  RequireFinite("LinearCorrection.offset", correction.offset);
  const double det = correction.M.determinant();
  if (!(det > 0.0)) {
    throw std::invalid_argument("LinearCorrection.M has det = " + NumberText(det) +
                                "; it must be > 0 (det <= 0: singular, or an axis "
                                "flipped, which the model excludes)");
  }
  const RotationTimesTriangular ql = PositiveQl(correction.M);  // (C3)
  return {ModelFromLowerT(LowerInverse(ql.triangular), correction.offset),
          ql.rotation.transpose()};
}

UpperTriangularForm ToUpperTriangularCorrection(const CalibrationModel& model) {
  const RotationTimesTriangular qr = PositiveQr(model.InverseJacobianObservation());
  UpperTriangularForm form;
  form.correction.scale = qr.triangular.diagonal();  // K_a = diag(U)
  // T_a = U K_a^-1, column by column as a quotient, so that its diagonal is exactly 1.
  form.correction.misalignment =
      qr.triangular.array().rowwise() / form.correction.scale.transpose().array();
  form.correction.bias = model.bias();
  form.rotation_model_from_form = qr.rotation;  // x_B = Q x_U
  return form;
}

ModelInFrame FromUpperTriangularCorrection(const UpperTriangularCorrection& correction) {
  const std::string field = "UpperTriangularCorrection.misalignment";
  RequireFinite(field, correction.misalignment);
  RequireFinite("UpperTriangularCorrection.scale", correction.scale);
  RequireFinite("UpperTriangularCorrection.bias", correction.bias);
  RequireTriangular(field, correction.misalignment, /*lower=*/false,
                    "T_a is upper triangular");
  for (int j = 0; j < 3; ++j) {
    const double diagonal = correction.misalignment(j, j);
    if (std::abs(diagonal - 1.0) > kStructureTolerance) {
      RejectEntry(field, j, j, diagonal, "1 (T_a has a unit diagonal)");
    }
    if (!(correction.scale[j] > 0.0)) {
      throw std::invalid_argument("UpperTriangularCorrection.scale[" + std::to_string(j) +
                                  "] = " + NumberText(correction.scale[j]) +
                                  " must be > 0");
    }
  }
  const Eigen::Matrix3d m = correction.misalignment * correction.scale.asDiagonal();
  return ModelFromGeneralCorrection({m, correction.bias});  // (C4) into (C3)
}

LowerTriangularIntrinsics ToLowerTriangularIntrinsics(const CalibrationModel& model) {
  return {model.T(), model.bias(), Eigen::Matrix3d::Identity()};  // (C5)
}

ModelInFrame FromLowerTriangularIntrinsics(const LowerTriangularIntrinsics& intrinsics) {
  const std::string field = "LowerTriangularIntrinsics.M";
  RequireFinite(field, intrinsics.M);
  RequireFinite("LowerTriangularIntrinsics.bias", intrinsics.bias);
  RequireFinite("LowerTriangularIntrinsics.rotation_sensor_from_imu",
                intrinsics.rotation_sensor_from_imu);
  RequireTriangular(field, intrinsics.M, /*lower=*/true, "M is lower triangular");
  for (int j = 0; j < 3; ++j) {
    if (!(intrinsics.M(j, j) > 0.0)) {
      RejectEntry(field, j, j, intrinsics.M(j, j), "> 0 (axis not flipped)");
    }
  }
  const Eigen::Matrix3d& c = intrinsics.rotation_sensor_from_imu;
  const double orthogonality =
      (c.transpose() * c - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthogonality > kUnitVectorTolerance || !(c.determinant() > 0.0)) {
    throw std::invalid_argument(
        "LowerTriangularIntrinsics.rotation_sensor_from_imu must be a rotation: "
        "max |C^T C - I| = " +
        NumberText(orthogonality) + ", det C = " + NumberText(c.determinant()));
  }
  const Eigen::Matrix3d t = intrinsics.M.triangularView<Eigen::Lower>();
  return {ModelFromLowerT(t, intrinsics.bias), c};  // (C5): x_B = C x_I
}

}  // namespace mpcal::estimators
