// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/gyro/known_angle.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "estimators/gyro/segment_integral.h"
#include "estimators/model/mounting_rotation.h"

namespace mpcal::estimators {
namespace {

using Regressor = Eigen::Vector4d;             // h: (theta e_c, D) or (0, 0, 0, 1)
using Normal = Eigen::Matrix4d;                // N of (LS)
using Solution = Eigen::Matrix<double, 4, 3>;  // P: column r the four of axis r

// One observation of (REST) or (ROT): y = P^T h + e, Cov(e) = v I.
struct Row {
  Regressor h = Regressor::Zero();
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
  double v = 0.0;
};

void Require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument("KnownAngleData." + field + ": " + what);
}

void ValidateRotation(const KnownAngleRotation& rotation, const std::string& field) {
  Require(rotation.t.size() >= 2, field + ".t", "fewer than 2 samples");
  Require(rotation.readings.size() == rotation.t.size(), field + ".readings",
          std::to_string(rotation.readings.size()) + " readings for " +
              std::to_string(rotation.t.size()) + " times");
  for (std::size_t j = 0; j < rotation.t.size(); ++j) {
    Require(std::isfinite(rotation.t[j]) && (j == 0 || rotation.t[j] > rotation.t[j - 1]),
            field + ".t", "time " + std::to_string(j) + " not finite or not increasing");
    Require(rotation.readings[j].allFinite(), field + ".readings",
            "reading " + std::to_string(j) + " not finite");
  }
  Require(rotation.axis >= 0 && rotation.axis <= 2, field + ".axis",
          std::to_string(rotation.axis) + ": must be 0, 1 or 2");
  Require(std::isfinite(rotation.angle_rad) && rotation.angle_rad != 0.0,
          field + ".angle_rad", "must be finite and not 0");
}

// The rows of (REST) and (ROT), the rests first. The rotations' v are sigma^2 W_i.
std::vector<Row> Rows(const KnownAngleData& data) {
  const double s2 = data.gyroscope_sigma * data.gyroscope_sigma;
  std::vector<Row> rows;
  for (const GyroRestMean& rest : data.rests) {
    rows.push_back({.h = Regressor(0, 0, 0, 1), .y = rest.mean, .v = s2 / rest.samples});
  }
  for (const KnownAngleRotation& rotation : data.rotations) {
    const std::vector<double> a = TrapezoidWeights(rotation.t);
    Row row;
    row.h[rotation.axis] = rotation.angle_rad;
    row.h[3] = rotation.t.back() - rotation.t.front();  // D_i
    row.y = TrapezoidIntegral(rotation.t, rotation.readings);
    row.v = s2 * Eigen::Map<const Eigen::VectorXd>(a.data(), a.size()).squaredNorm();
    rows.push_back(row);
  }
  return rows;
}

Normal NormalMatrix(const std::vector<Row>& rows) {
  Normal n = Normal::Zero();
  for (const Row& row : rows) n += row.h * row.h.transpose() / row.v;
  return n;
}

// Why N is singular, in words; empty when it is regular.
std::string Undetermined(const KnownAngleData& data, const Normal& n) {
  for (int axis = 0; axis < 3; ++axis) {
    if (n(axis, axis) == 0.0) {
      return "no rotation about the fixture's " + std::string(1, "xyz"[axis]) + " axis";
    }
  }
  const Eigen::FullPivLU<Normal> lu(n);
  if (lu.rank() < 4) {
    return data.rests.empty() ? "no rest, and no axis turned both ways: the bias and "
                                "the scale are not told apart"
                              : "the rotations and rests do not determine the bias";
  }
  return {};
}

// (LS) for all three axes: P = N^-1 sum_o h_o y_o^T / v_o.
Solution Solve(const std::vector<Row>& rows, const Normal& n) {
  Solution rhs = Solution::Zero();
  for (const Row& row : rows) rhs += row.h * row.y.transpose() / row.v;
  return n.ldlt().solve(rhs);
}

// Cov(p) of (LS): N^-1 on each output axis, rows 3 c + r and 9 + r.
GyroParamMatrix CovarianceOfP(const Normal& n) {
  const Normal inverse = n.inverse();
  GyroParamMatrix cov = GyroParamMatrix::Zero();
  for (int r = 0; r < 3; ++r) {
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) cov(3 * i + r, 3 * j + r) = inverse(i, j);
    }
  }
  return cov;
}

// Cov(xi_g) of (J).
GyroParamMatrix ToParameters(const GyroParamMatrix& cov_p, const GyroFrameModel& model) {
  const GyroParamMatrix j_inverse = KnownAngleJacobian(model).inverse();
  return j_inverse * cov_p * j_inverse.transpose();  // (J)
}

GyroEstimate Failed(Status status, std::string message) {
  GyroEstimate e;
  e.status = status;
  e.message = std::move(message);
  return e;
}

}  // namespace

void ValidateKnownAngleData(const KnownAngleData& data) {
  Require(std::isfinite(data.gyroscope_sigma) && data.gyroscope_sigma > 0.0,
          "gyroscope_sigma", "must be finite and > 0");
  for (std::size_t k = 0; k < data.rests.size(); ++k) {
    const std::string field = "rests[" + std::to_string(k) + "]";
    Require(data.rests[k].samples >= 1, field + ".samples", "must be >= 1");
    Require(data.rests[k].mean.allFinite(), field + ".mean", "not finite");
  }
  for (std::size_t i = 0; i < data.rotations.size(); ++i) {
    ValidateRotation(data.rotations[i], "rotations[" + std::to_string(i) + "]");
  }
}

GyroEstimate CalibrateGyroByKnownAngles(const KnownAngleData& data) {
  ValidateKnownAngleData(data);
  const std::vector<Row> rows = Rows(data);
  const Normal n = NormalMatrix(rows);
  if (std::string why = Undetermined(data, n); !why.empty()) {
    return Failed(Status::kSingularDesign, std::move(why));
  }
  const Solution p = Solve(rows, n);  // (LS)
  const Eigen::Matrix3d A = p.topRows<3>().transpose();
  const std::optional<MountedParameters> split = SplitMountedMatrix(A, p.row(3));
  if (!split) {
    return Failed(Status::kInvalidInput,
                  "the rotations give a matrix that is singular or flips an axis "
                  "(det A <= 0): is an angle's sign wrong?");
  }
  const GyroFrameModel model(split->model, split->phi_rad);
  GyroEstimate e;
  e.xi = model.xi();
  e.covariance = ToParameters(CovarianceOfP(n), model);
  double chi2 = 0.0;
  for (const Row& row : rows) {
    chi2 += (row.y - p.transpose() * row.h).squaredNorm() / row.v;
  }
  e.residuals = 3 * static_cast<int>(rows.size());
  const int redundancy = e.residuals - kNumGyroParams;
  e.variance_factor = redundancy > 0 ? chi2 / redundancy : 0.0;
  e.status = Status::kConverged;
  return e;
}

GyroParamMatrix KnownAngleBound(const KnownAngleData& data, const GyroFrameModel& truth) {
  ValidateKnownAngleData(data);
  const Normal n = NormalMatrix(Rows(data));
  if (std::string why = Undetermined(data, n); !why.empty()) {
    throw std::invalid_argument("design: " + why);
  }
  return ToParameters(CovarianceOfP(n), truth);
}

GyroParamMatrix KnownAngleJacobian(const GyroFrameModel& model) {
  const CalibrationModel& paper = model.paper();
  const Eigen::Vector3d& rho = model.rho_rad();
  const MountedJacobian at_zero =
      MountedForwardJacobian(paper, rho, Eigen::Vector3d::Zero());
  GyroParamMatrix j;
  for (int c = 0; c < 3; ++c) {
    // A e_c = l(e_c) - b: the bias columns cancel.
    j.middleRows<3>(3 * c) =
        MountedForwardJacobian(paper, rho, Eigen::Vector3d::Unit(c)) - at_zero;
  }
  j.bottomRows<3>() = at_zero;  // d b / d xi_g
  return j;
}

std::vector<KnownAngleResidual> KnownAngleResiduals(const KnownAngleData& data,
                                                    const GyroFrameModel& model) {
  ValidateKnownAngleData(data);
  Solution p;
  p.topRows<3>() = (model.paper().T() * model.R().transpose()).transpose();
  p.row(3) = model.paper().bias().transpose();
  std::vector<KnownAngleResidual> out;
  for (const Row& row : Rows(data)) {
    KnownAngleResidual r;
    r.r = row.y - p.transpose() * row.h;
    r.variance = row.v;
    r.chi2 = r.r.squaredNorm() / row.v;
    out.push_back(r);
  }
  return out;
}

}  // namespace mpcal::estimators
