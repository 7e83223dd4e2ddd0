// SPDX-License-Identifier: BSD-3-Clause
// The correction in other tools' forms: (C1)-(C5) of calibration_conventions.h.
#include "estimators/model/calibration_conventions.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "tests/estimators/test_util.h"

namespace mpcal::estimators::testing {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// Every matrix here is a product, inverse or QR factor of 3 x 3 matrices with
// condition number <= (1.3 + 0.3) / 0.7 < 3 (|SF| <= 0.3, |th| <= 10 deg): rounding
// leaves errors of a few times 1e-16 per entry; 1e-12 is a wide bound on it.
constexpr double kRoundTrip = 1e-12;

// Uniform in [lo, hi) from the top 53 bits of a fixed-seed mt19937_64 (whose output the
// standard specifies; the std distributions it does not).
double Uniform(std::mt19937_64& engine, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(engine() >> 11) * 0x1p-53;
}

// 20 models from a fixed seed with |SF| <= 0.3, |th| <= 10 deg, |b| <= 0.5, then the
// edge cases: the identity and the corners of that box.
std::vector<CalibrationModel> TestModels() {
  std::mt19937_64 engine(20140531);
  std::vector<CalibrationModel> models;
  for (int k = 0; k < 20; ++k) {
    Eigen::Vector3d sf, b, th;
    for (int j = 0; j < 3; ++j) {
      sf[j] = Uniform(engine, -0.3, 0.3);
      b[j] = Uniform(engine, -0.5, 0.5);
      th[j] = Uniform(engine, -10.0, 10.0) * kDeg;
    }
    models.push_back(CalibrationModel::FromParts(sf, b, th));
  }
  models.emplace_back();
  for (double s : {-0.3, 0.3}) {
    for (double a : {-10.0, 10.0}) {
      models.push_back(CalibrationModel::FromParts(Eigen::Vector3d::Constant(s),
                                                   Eigen::Vector3d(0.1, -0.2, 0.3),
                                                   Eigen::Vector3d::Constant(a * kDeg)));
      models.push_back(CalibrationModel::FromParts(Eigen::Vector3d(s, -s, s),
                                                   Eigen::Vector3d::Zero(),
                                                   Eigen::Vector3d(a, -a, a) * kDeg));
    }
  }
  return models;
}

// A rotation from a random unit quaternion (uniform in the cube, rejected outside the
// unit ball, normalised).
Eigen::Matrix3d RandomRotation(std::mt19937_64& engine) {
  while (true) {
    const Eigen::Vector4d v(Uniform(engine, -1, 1), Uniform(engine, -1, 1),
                            Uniform(engine, -1, 1), Uniform(engine, -1, 1));
    if (v.norm() > 0.1 && v.norm() <= 1.0) {
      return Eigen::Quaterniond(Eigen::Vector4d(v.normalized())).toRotationMatrix();
    }
  }
}

void ExpectSameModel(const CalibrationModel& expected, const CalibrationModel& actual) {
  for (int j = 0; j < kNumParams; ++j) {
    EXPECT_NEAR(actual.xi()[j], expected.xi()[j], kRoundTrip) << ParamName(j);
  }
}

double MaxAbs(const Eigen::Matrix3d& m) { return m.cwiseAbs().maxCoeff(); }

TEST(LinearCorrection, IsTheInverseOfTheModel) {
  for (const CalibrationModel& model : TestModels()) {
    const LinearCorrection c = ToLinearCorrection(model);
    const Eigen::Vector3d l(3.0, -7.0, 9.5);
    EXPECT_LE((c.M * (l - c.offset) - model.Inverse(l)).norm(), kRoundTrip * l.norm());
    EXPECT_LE(MaxAbs(c.M * model.T() - Eigen::Matrix3d::Identity()), kRoundTrip);
  }
}

TEST(LinearCorrection, RoundTripsToTheModel) {
  for (const CalibrationModel& model : TestModels()) {
    ExpectSameModel(model, FromLinearCorrection(ToLinearCorrection(model)));
  }
}

// A correction into a rotated frame F (x_B = R x_F, so M_F = R^T T^-1) gives back the
// model and R.
TEST(GeneralCorrection, RecoversTheModelAndTheFrame) {
  std::mt19937_64 engine(7);
  for (const CalibrationModel& model : TestModels()) {
    const Eigen::Matrix3d r = RandomRotation(engine);
    const ModelInFrame back = ModelFromGeneralCorrection(
        {r.transpose() * model.InverseJacobianObservation(), model.bias()});
    ExpectSameModel(model, back.model);
    EXPECT_LE(MaxAbs(back.rotation_model_from_form - r), kRoundTrip);
  }
}

TEST(UpperTriangularCorrection, HasTheStructureOfItsForm) {
  for (const CalibrationModel& model : TestModels()) {
    const UpperTriangularForm f = ToUpperTriangularCorrection(model);
    const Eigen::Matrix3d& t_a = f.correction.misalignment;
    EXPECT_EQ(t_a(1, 0), 0.0);
    EXPECT_EQ(t_a(2, 0), 0.0);
    EXPECT_EQ(t_a(2, 1), 0.0);
    EXPECT_EQ(t_a.diagonal(), Eigen::Vector3d::Ones());
    EXPECT_GT(f.correction.scale.minCoeff(), 0.0);
    const Eigen::Matrix3d& q = f.rotation_model_from_form;
    EXPECT_LE(MaxAbs(q.transpose() * q - Eigen::Matrix3d::Identity()), kRoundTrip);
    EXPECT_NEAR(q.determinant(), 1.0, kRoundTrip);
  }
}

// The same correction: x_B = Q x_U = Q T_a K_a (l - B) equals T^-1 (l - b).
TEST(UpperTriangularCorrection, IsTheModelsCorrectionInItsFrame) {
  for (const CalibrationModel& model : TestModels()) {
    const UpperTriangularForm f = ToUpperTriangularCorrection(model);
    const Eigen::Matrix3d m = f.rotation_model_from_form * f.correction.misalignment *
                              f.correction.scale.asDiagonal();
    EXPECT_LE(MaxAbs(m - model.InverseJacobianObservation()), kRoundTrip);
    EXPECT_EQ(f.correction.bias, model.bias());
  }
}

TEST(UpperTriangularCorrection, RoundTripsToTheModelAndTheFrame) {
  for (const CalibrationModel& model : TestModels()) {
    const UpperTriangularForm f = ToUpperTriangularCorrection(model);
    const ModelInFrame back = FromUpperTriangularCorrection(f.correction);
    ExpectSameModel(model, back.model);
    EXPECT_LE(MaxAbs(back.rotation_model_from_form - f.rotation_model_from_form),
              kRoundTrip);
    const LinearCorrection c0 = ToLinearCorrection(model);
    const LinearCorrection c1 = ToLinearCorrection(back.model);
    EXPECT_LE(MaxAbs(c1.M - c0.M), kRoundTrip);
    EXPECT_EQ(c1.offset, c0.offset);
  }
}

// The ideal sensor is the identity in every form, in the same frame.
TEST(UpperTriangularCorrection, OfTheIdealSensorIsTheIdentity) {
  const UpperTriangularForm f = ToUpperTriangularCorrection(CalibrationModel());
  EXPECT_LE(MaxAbs(f.correction.misalignment - Eigen::Matrix3d::Identity()), kRoundTrip);
  EXPECT_LE((f.correction.scale - Eigen::Vector3d::Ones()).cwiseAbs().maxCoeff(),
            kRoundTrip);
  EXPECT_LE(MaxAbs(f.rotation_model_from_form - Eigen::Matrix3d::Identity()), kRoundTrip);
}

TEST(LowerTriangularIntrinsics, IsTheModelsT) {
  for (const CalibrationModel& model : TestModels()) {
    const LowerTriangularIntrinsics k = ToLowerTriangularIntrinsics(model);
    EXPECT_EQ(k.M, model.T());
    EXPECT_EQ(k.bias, model.bias());
    EXPECT_EQ(k.rotation_sensor_from_imu, Eigen::Matrix3d::Identity());
    const ModelInFrame back = FromLowerTriangularIntrinsics(k);
    ExpectSameModel(model, back.model);
    EXPECT_EQ(back.rotation_model_from_form, Eigen::Matrix3d::Identity());
  }
}

// With a gyroscope frame C != I, the reading l = M C x_I + b corrects to x_B = C x_I.
TEST(LowerTriangularIntrinsics, PutsTheModelInTheSensorFrame) {
  std::mt19937_64 engine(11);
  for (const CalibrationModel& model : TestModels()) {
    LowerTriangularIntrinsics k = ToLowerTriangularIntrinsics(model);
    k.rotation_sensor_from_imu = RandomRotation(engine);
    const ModelInFrame back = FromLowerTriangularIntrinsics(k);
    const Eigen::Vector3d x_imu(0.3, -0.4, 0.2);
    const Eigen::Vector3d l = k.M * k.rotation_sensor_from_imu * x_imu + k.bias;  // (C5)
    EXPECT_LE((back.model.Inverse(l) - back.rotation_model_from_form * x_imu).norm(),
              kRoundTrip);
  }
}

TEST(Conventions, RejectAMatrixOfTheWrongStructure) {
  Eigen::Matrix3d full = Eigen::Matrix3d::Identity();
  full(0, 1) = 0.01;
  ExpectInvalidArgument(
      [&] {
        FromLinearCorrection({full, Eigen::Vector3d::Zero()});
      },
      "LinearCorrection.M(0, 1) = 0.01");
  ExpectInvalidArgument(
      [&] {
        FromLowerTriangularIntrinsics({full, Eigen::Vector3d::Zero()});
      },
      "LowerTriangularIntrinsics.M(0, 1) = 0.01");
  UpperTriangularCorrection upper;
  upper.misalignment(2, 1) = 0.01;
  ExpectInvalidArgument([&] { FromUpperTriangularCorrection(upper); },
                        "UpperTriangularCorrection.misalignment(2, 1) = 0.01");
  upper.misalignment(2, 1) = 0.0;
  upper.misalignment(1, 1) = 1.1;
  ExpectInvalidArgument([&] { FromUpperTriangularCorrection(upper); },
                        "UpperTriangularCorrection.misalignment(1, 1) = 1.1");
}

TEST(Conventions, RejectFlippedAxesAndBadValues) {
  Eigen::Matrix3d flipped = Eigen::Matrix3d::Identity();
  flipped(2, 2) = -1.0;
  ExpectInvalidArgument(
      [&] {
        FromLinearCorrection({flipped, Eigen::Vector3d::Zero()});
      },
      "LinearCorrection.M(2, 2) = -1");
  ExpectInvalidArgument(
      [&] {
        ModelFromGeneralCorrection({flipped, Eigen::Vector3d::Zero()});
      },
      "det = -1");
  Eigen::Matrix3d not_finite = Eigen::Matrix3d::Identity();
  not_finite(1, 0) = std::numeric_limits<double>::quiet_NaN();
  ExpectInvalidArgument(
      [&] {
        ModelFromGeneralCorrection({not_finite, Eigen::Vector3d::Zero()});
      },
      "LinearCorrection.M(1, 0) = nan");
  UpperTriangularCorrection upper;
  upper.scale[1] = 0.0;
  ExpectInvalidArgument([&] { FromUpperTriangularCorrection(upper); },
                        "UpperTriangularCorrection.scale[1] = 0");
  LowerTriangularIntrinsics k;
  k.rotation_sensor_from_imu(0, 0) = 1.01;
  ExpectInvalidArgument([&] { FromLowerTriangularIntrinsics(k); },
                        "LowerTriangularIntrinsics.rotation_sensor_from_imu");
}

}  // namespace
}  // namespace mpcal::estimators::testing
