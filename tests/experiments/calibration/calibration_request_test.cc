// SPDX-License-Identifier: BSD-3-Clause
// The rules of a calibration request (experiments/calibration/calibration_request.h):
// each one refused by Validate with a message that names its flag, and the decisions
// the calibration takes from a valid request.
#include "experiments/calibration/calibration_request.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/base/units.h"

namespace mpcal::experiments {
namespace {

using estimators::GyroBiasSource;
using estimators::Method;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// `--sensor accelerometer --units mps2`.
CalibrationRequest Accelerometer() { return {}; }

// `--sensor accelerometer --units counts` (the nominal scale to estimate).
CalibrationRequest AccelerometerInCounts() {
  CalibrationRequest q;
  q.units = LogUnit::kCounts;
  return q;
}

// `--sensor gyroscope --units dps --turntable-rate-dps 30`.
CalibrationRequest Gyroscope() {
  CalibrationRequest q;
  q.sensor = CalibrationSensor::kGyroscope;
  q.units = LogUnit::kDps;
  q.turntable_rate_radps = DegToRad(30.0);
  return q;
}

// `--sensor imu --units counts --nominal-scale 300 --gyro-nominal-scale 100`.
CalibrationRequest Imu() {
  CalibrationRequest q;
  q.sensor = CalibrationSensor::kImu;
  q.units = LogUnit::kCounts;
  q.nominal_scale = Eigen::Vector3d::Constant(300.0);
  q.gyro_nominal_scale = Eigen::Vector3d::Constant(100.0);
  return q;
}

const std::vector<Eigen::Vector3d> kSixFaces = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                                {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};

// Validate(q) throws ConfigError whose message holds every one of `parts`.
void ExpectRefused(const CalibrationRequest& q, const std::vector<std::string>& parts) {
  try {
    Validate(q);
    ADD_FAILURE() << "accepted; expected an error naming " << parts.front();
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    for (const std::string& p : parts) EXPECT_NE(what.find(p), std::string::npos) << what;
  }
}

// `base` changed by `change` is refused naming `parts`.
struct Refusal {
  std::function<void(CalibrationRequest&)> change;
  std::vector<std::string> parts;
};
void ExpectEachRefused(const CalibrationRequest& base,
                       const std::vector<Refusal>& refusals) {
  ASSERT_NO_THROW(Validate(base));
  for (const Refusal& r : refusals) {
    SCOPED_TRACE(r.parts.front());
    CalibrationRequest q = base;
    r.change(q);
    ExpectRefused(q, r.parts);
  }
}

TEST(CalibrationRequestRules, TheCommandsRequestsAreValid) {
  EXPECT_NO_THROW(Validate(Accelerometer()));
  EXPECT_NO_THROW(Validate(AccelerometerInCounts()));
  EXPECT_NO_THROW(Validate(Gyroscope()));
  EXPECT_NO_THROW(Validate(Imu()));
  CalibrationRequest imu_in_units = Imu();
  imu_in_units.units = LogUnit::kMps2;
  imu_in_units.nominal_scale.reset();
  imu_in_units.gyro_units = LogUnit::kDps;
  imu_in_units.gyro_nominal_scale.reset();
  EXPECT_NO_THROW(Validate(imu_in_units));
  CalibrationRequest mspm = Accelerometer();
  mspm.method = CalibrationMethod::kMspm;
  mspm.positions = kSixFaces;
  EXPECT_NO_THROW(Validate(mspm));
  CalibrationRequest full = Gyroscope();
  full.weighting = FitWeighting::kFull;
  EXPECT_NO_THROW(Validate(full));
  // An explicit mpm for the imu, and each bias source for it.
  CalibrationRequest imu_mpm = Imu();
  imu_mpm.method = CalibrationMethod::kMpm;
  EXPECT_NO_THROW(Validate(imu_mpm));
  for (const GyroBiasSource bias :
       {GyroBiasSource::kInitialRest, GyroBiasSource::kAllRests}) {
    CalibrationRequest imu = Imu();
    imu.gyro_bias = bias;
    EXPECT_NO_THROW(Validate(imu));
    EXPECT_EQ(GyroBias(imu), bias);
  }
  EXPECT_EQ(GyroBias(Imu()), GyroBiasSource::kAllRests);  // the default
}

TEST(CalibrationRequestRules, ValuesMustBeFiniteAndPositive) {
  ExpectEachRefused(
      Gyroscope(),
      {{[](auto& q) { q.turntable_rate_radps = 0.0; },
        {"--turntable-rate-dps 0 must be finite and > 0"}},
       {[](auto& q) { q.threshold = -1.0; }, {"--threshold -1"}},
       {[](auto& q) { q.detection.window_s = 0.0; }, {"--window-s 0"}},
       {[](auto& q) { q.detection.init_static_s = kNaN; }, {"--init-static-s nan"}},
       {[](auto& q) { q.detection.min_interval_s = -1.0; },
        {"--min-interval-s -1 must be finite and >= 0"}},
       {[](auto& q) { q.multipliers.clear(); }, {"no threshold multipliers"}},
       {[](auto& q) {
          q.multipliers = {3.0, 0.0};
        },
        {"a threshold multiplier 0"}},
       {[](auto& q) { q.rate_tolerance = 0.5; },
        {"rate_tolerance 0.5 must be in (0, 0.5)"}},
       {[](auto& q) { q.false_alarm_rate = 1.0; },
        {"false_alarm_rate 1 must be in (0, 1)"}}});
  ExpectEachRefused(Accelerometer(), {{[](auto& q) { q.gravity_mps2 = -9.8; },
                                       {"--gravity-mps2 -9.8 must be finite and > 0"}}});
}

TEST(CalibrationRequestRules, TheImuIsCalibratedByMpmAndIntegration) {
  ExpectEachRefused(
      Imu(),
      {{[](auto& q) { q.method = CalibrationMethod::kMspm; },
        {"--sensor imu --method mspm needs --gyro-method known-angle"}},
       {[](auto& q) { q.method = CalibrationMethod::kMmpm; },
        {"--sensor imu calibrates the accelerometer by mpm or mspm",
         "--method mmpm is not one"}},
       {[](auto& q) { q.method = CalibrationMethod::kSpm; }, {"--method spm is not one"}},
       {[](auto& q) { q.turntable_rate_radps = 1.0; },
        {"--sensor imu needs no turntable: --turntable-rate-dps"}},
       {[](auto& q) { q.positions = kSixFaces; }, {"--positions is for mspm and spm"}},
       {[](auto& q) { q.weighting = FitWeighting::kFull; },
        {"--sensor imu with --weighting full"}}});
}

// The known angles: the accelerometer by mpm or mspm (with its positions), the
// gyroscope's bias from the rests, a positive angle, and their flags the imu's.
TEST(CalibrationRequestRules, TheKnownAnglesRules) {
  CalibrationRequest mspm = Imu();
  mspm.gyro_method = GyroMethod::kKnownAngle;
  mspm.method = CalibrationMethod::kMspm;
  mspm.positions = kSixFaces;
  EXPECT_NO_THROW(Validate(mspm));
  CalibrationRequest turns = Imu();
  turns.rotation_intervals = {{.name = "x_rot", .start_s = 1.0, .end_s = 2.0, .axis = 0}};
  EXPECT_EQ(GyroMethodOf(turns), GyroMethod::kKnownAngle);
  EXPECT_NO_THROW(Validate(turns));
  EXPECT_EQ(GyroMethodOf(Imu()), GyroMethod::kIntegration);
  EXPECT_DOUBLE_EQ(RotationAngle(Imu()), 2.0 * std::numbers::pi);
  ExpectEachRefused(
      mspm,
      {{[](auto& q) { q.gyro_bias = GyroBiasSource::kAllRests; },
        {"--gyro-bias is the integration method's"}},
       {[](auto& q) { q.rotation_angle_rad = -1.0; },
        {"--rotation-angle-deg -57.2957795", "must be finite and > 0"}},
       {[](auto& q) { q.rotation_angle_rad = 0.0; }, {"--rotation-angle-deg 0"}},
       {[](auto& q) { q.positions.reset(); }, {"--method mspm needs --positions"}}});
  ExpectEachRefused(Imu(), {{[](auto& q) { q.rotation_angle_rad = 1.0; },
                             {"--rotation-angle-deg and rotation sections are for "
                              "--gyro-method known-angle"}},
                            {[](auto& q) {
                               q.gyro_method = GyroMethod::kIntegration;
                               q.rotation_intervals = {{.name = "y_rot", .axis = 1}};
                             },
                             {"rotation sections are for --gyro-method known-angle"}}});
}

TEST(CalibrationRequestRules, TheGyroscopeSettingsAreTheImus) {
  const std::string message =
      "--gyro-units, --gyro-nominal-scale, --gyro-nominal-unit, --gyro-bias, "
      "--gyro-full-scale-dps, --gyro-time-offset, --gyro-method, "
      "--rotation-angle-deg and --latitude-deg are for --sensor imu";
  ExpectEachRefused(
      Accelerometer(),
      {{[](auto& q) { q.gyro_units = LogUnit::kDps; }, {message}},
       {[](auto& q) { q.gyro_nominal_scale = Eigen::Vector3d::Ones(); }, {message}},
       {[](auto& q) { q.gyro_nominal_unit = LogUnit::kRps; }, {message}},
       {[](auto& q) { q.gyro_bias = GyroBiasSource::kAllRests; }, {message}},
       {[](auto& q) { q.gyro_bias = GyroBiasSource::kInitialRest; }, {message}},
       {[](auto& q) { q.gyro_full_scale_radps = 5.0; }, {message}},
       {[](auto& q) { q.gyro_time_offset = GyroTimeOffsetRequest{}; }, {message}},
       {[](auto& q) { q.gyro_method = GyroMethod::kKnownAngle; }, {message}},
       {[](auto& q) { q.rotation_angle_rad = 1.0; }, {message}},
       {[](auto& q) { q.latitude_rad = 0.5; }, {message}}});
  ExpectEachRefused(Imu(), {{[](auto& q) { q.gyro_full_scale_radps = -DegToRad(300.0); },
                             {"--gyro-full-scale-dps -300 must be finite and > 0"}}});
  ExpectEachRefused(Imu(), {{[](auto& q) {
                               q.latitude_rad = 0.5;
                               q.gyro_bias = GyroBiasSource::kInitialRest;
                             },
                             {"--latitude-deg needs --gyro-bias all-rests"}},
                            {[](auto& q) {
                               q.latitude_rad = 0.5;
                               q.gyro_method = GyroMethod::kKnownAngle;
                             },
                             {"--latitude-deg is the integration method's"}},
                            {[](auto& q) { q.latitude_rad = DegToRad(91.0); },
                             {"--latitude-deg 91 is not a latitude"}}});
  ExpectEachRefused(
      Gyroscope(),
      {{[](auto& q) { q.gyro_units = LogUnit::kDps; }, {message}},
       {[](auto& q) { q.gyro_time_offset = ParseGyroTimeOffset("0.01"); }, {message}}});
}

// mmpm is the gyroscope's; mpm names the same estimator, and a gyroscope given it is
// fitted by MMPM (the reference is the table's rate either way).
TEST(CalibrationRequestRules, MmpmIsTheGyroscopes) {
  ExpectEachRefused(Accelerometer(),
                    {{[](auto& q) { q.method = CalibrationMethod::kMmpm; },
                      {"--method mmpm is the gyroscope's; use mpm for "
                       "the accelerometer"}}});
  CalibrationRequest q = Gyroscope();
  q.method = CalibrationMethod::kMpm;
  EXPECT_NO_THROW(Validate(q));
  EXPECT_EQ(MethodOf(q), Method::kNorm);
  EXPECT_EQ(MethodNameOf(q), "mmpm");
}

TEST(CalibrationRequestRules, EachReferenceIsItsSensorsAndAGyroscopeNeedsItsRate) {
  ExpectEachRefused(Accelerometer(), {{[](auto& q) { q.turntable_rate_radps = 0.5; },
                                       {"--turntable-rate-dps is for a gyroscope"}}});
  ExpectEachRefused(
      Gyroscope(),
      {{[](auto& q) { q.gravity_mps2 = 9.81; },
        {"--gravity-mps2 is for an accelerometer"}},
       {[](auto& q) { q.turntable_rate_radps.reset(); },
        {"--sensor gyroscope with mmpm needs --turntable-rate-dps",
         "without a turntable, is calibrated by --sensor imu"}},
       {[](auto& q) {
          q.turntable_rate_radps.reset();
          q.method = CalibrationMethod::kMspm;
          q.positions = kSixFaces;
        },
        {"--sensor gyroscope with mspm needs --turntable-rate-dps", "--sensor imu"}}});
}

TEST(CalibrationRequestRules, TheUnitsFitTheSensorAndCountsNeedTheirScale) {
  ExpectEachRefused(Accelerometer(),
                    {{[](auto& q) { q.units = LogUnit::kDps; },
                      {"--units dps: is not a unit of the accelerometer"}},
                     {[](auto& q) { q.nominal_scale = Eigen::Vector3d::Constant(300.0); },
                      {"--units mps2: --nominal-scale is for a log in counts"}}});
  ExpectEachRefused(
      AccelerometerInCounts(),
      {{[](auto& q) { q.nominal_unit = LogUnit::kG; },
        {"--nominal-unit needs --nominal-scale"}},
       {[](auto& q) { q.nominal_scale = Eigen::Vector3d(300.0, -1.0, 300.0); },
        {"--units counts: --nominal-scale -1 must be finite and > 0"}},
       {[](auto& q) {
          q.nominal_scale = Eigen::Vector3d::Constant(300.0);
          q.nominal_unit = LogUnit::kDps;
        },
        {"--nominal-unit dps is not a physical unit of the accelerometer"}}});
  ExpectEachRefused(Gyroscope(), {{[](auto& q) { q.units = LogUnit::kMps2; },
                                   {"--units mps2: is not a unit of the gyroscope"}},
                                  {[](auto& q) { q.units = LogUnit::kCounts; },
                                   {"--units counts: give --nominal-scale S"}}});
}

TEST(CalibrationRequestRules, KnownDirectionMethodsNeedPositionsTheNormMethodsTakeNone) {
  ExpectEachRefused(Accelerometer(),
                    {{[](auto& q) { q.method = CalibrationMethod::kSpm; },
                      {"--method spm needs --positions: the nominal direction of each "
                       "interval"}},
                     {[](auto& q) { q.positions = kSixFaces; },
                      {"--positions is for mspm and spm (the norm methods need none)"}}});
}

// The full weight is the Gauss-Helmert fit's; with reject_outliers the request is
// refused by Validate, and so by CalibrateLog itself (log_calibration_test.cc).
TEST(CalibrationRequestRules, TheFullWeightIsTheNormMethodsAndNotWithOutliers) {
  ExpectEachRefused(
      Accelerometer(),
      {{[](auto& q) {
          q.weighting = FitWeighting::kFull;
          q.method = CalibrationMethod::kMspm;
          q.positions = kSixFaces;
        },
        {"--weighting full is the Gauss-Helmert fit's (mpm, mmpm); --method mspm"}},
       {[](auto& q) {
          q.weighting = FitWeighting::kFull;
          q.reject_outliers = true;
        },
        {"--weighting full with --reject-outliers"}}});
}

// The imu's gyroscope: its units default to counts only with the accelerometer's
// counts, and its scale's messages name the --gyro-* flags.
TEST(CalibrationRequestRules, TheImusGyroscopeUnitsAndScale) {
  ExpectEachRefused(
      Imu(), {{[](auto& q) {
                 q.units = LogUnit::kMg;
                 q.nominal_scale.reset();
               },
               {"--sensor imu with --units mg needs --gyro-units (dps or rps)"}},
              {[](auto& q) { q.gyro_units = LogUnit::kDps; },
               {"--gyro-nominal-scale is for a gyroscope in counts"}},
              {[](auto& q) { q.gyro_nominal_scale.reset(); },
               {"a gyroscope in counts needs --gyro-nominal-scale"}},
              {[](auto& q) { q.gyro_nominal_scale = Eigen::Vector3d(100.0, 0.0, 100.0); },
               {"--gyro-units counts: --gyro-nominal-scale 0 must be finite and > 0"}},
              {[](auto& q) { q.gyro_nominal_unit = LogUnit::kMps2; },
               {"--gyro-nominal-unit mps2 is not a physical unit of the gyroscope"}},
              {[](auto& q) {
                 q.gyro_units = LogUnit::kMg;
                 q.gyro_nominal_scale.reset();
               },
               {"--gyro-units mg: is not a unit of the gyroscope"}}});
}

// ---- decisions ----------------------------------------------------------------------

TEST(CalibrationRequestDecisions, TheReferenceAndItsDefault) {
  const CalibrationReference standard = ResolveReference(Accelerometer());
  EXPECT_EQ(standard.value, kStandardGravityMps2);
  EXPECT_TRUE(standard.standard_gravity_default);
  CalibrationRequest local = Accelerometer();
  local.gravity_mps2 = 9.81;
  EXPECT_EQ(ResolveReference(local).value, 9.81);
  EXPECT_FALSE(ResolveReference(local).standard_gravity_default);
  EXPECT_EQ(ResolveReference(Gyroscope()).value, DegToRad(30.0));
  EXPECT_FALSE(ResolveReference(Gyroscope()).standard_gravity_default);
  EXPECT_EQ(ResolveReference(Imu()).value, kStandardGravityMps2);  // the accelerometer's
  EXPECT_TRUE(ResolveReference(Imu()).standard_gravity_default);
}

TEST(CalibrationRequestDecisions, TheMethodDefaultsToTheNormMethodOfTheSensor) {
  EXPECT_EQ(MethodOf(Accelerometer()), Method::kNorm);
  EXPECT_EQ(MethodNameOf(Accelerometer()), "mpm");
  EXPECT_EQ(MethodNameOf(Gyroscope()), "mmpm");
  EXPECT_EQ(MethodNameOf(Imu()), "mpm");
  EXPECT_EQ(FittedSensor(Imu()), LogSensor::kAccelerometer);
  EXPECT_EQ(FittedSensor(Gyroscope()), LogSensor::kGyroscope);
  EXPECT_FALSE(KnownDirections(Accelerometer()));
  const std::vector<std::pair<CalibrationMethod, Method>> methods = {
      {CalibrationMethod::kMpm, Method::kNorm},
      {CalibrationMethod::kMmpm, Method::kNorm},
      {CalibrationMethod::kMspm, Method::kKnownOrientationLsq},
      {CalibrationMethod::kSpm, Method::kSixPosition}};
  for (const auto& [named, estimator] : methods) {
    EXPECT_EQ(EstimatorOf(named), estimator) << CalibrationMethodName(named);
    CalibrationRequest q = Accelerometer();
    q.method = named;
    EXPECT_EQ(KnownDirections(q), estimator != Method::kNorm);
  }
  EXPECT_EQ(CalibrationMethodName(CalibrationMethod::kMspm), "mspm");
  EXPECT_EQ(CalibrationSensorName(CalibrationSensor::kImu), "imu");
  EXPECT_EQ(FitWeightingName(FitWeighting::kFull), "full");
  EXPECT_EQ(FitWeightingName(FitWeighting::kDiagonal), "diagonal");
}

// Only an accelerometer's counts without a scale are estimated (a gyroscope's rate
// segments need the scale first); the imu's accelerometer likewise.
TEST(CalibrationRequestDecisions, TheNominalScaleIsEstimatedForAnAccelerometerInCounts) {
  EXPECT_TRUE(NeedsNominalScaleEstimate(AccelerometerInCounts()));
  EXPECT_FALSE(NeedsNominalScaleEstimate(Accelerometer()));
  CalibrationRequest given = AccelerometerInCounts();
  given.nominal_scale = Eigen::Vector3d::Constant(300.0);
  EXPECT_FALSE(NeedsNominalScaleEstimate(given));
  CalibrationRequest gyroscope = Gyroscope();
  gyroscope.units = LogUnit::kCounts;
  EXPECT_FALSE(NeedsNominalScaleEstimate(gyroscope));
  CalibrationRequest imu = Imu();
  imu.nominal_scale.reset();
  EXPECT_TRUE(NeedsNominalScaleEstimate(imu));
  // The given scale: 300 counts per m/s^2 is 1/300 m/s^2 per count.
  const LogScale scale = GivenScale(given);
  EXPECT_EQ(scale.gain, Eigen::Vector3d::Constant(1.0 / 300.0));
  EXPECT_EQ(scale.nominal_unit, LogUnit::kMps2);
  EXPECT_FALSE(scale.nominal_scale_estimated);
}

TEST(CalibrationRequestDecisions, TheThresholdReplacesTheMultipliersTried) {
  CalibrationRequest q = Accelerometer();
  EXPECT_EQ(ThresholdMultipliers(q), q.multipliers);
  q.threshold = 4.5;
  EXPECT_EQ(ThresholdMultipliers(q), std::vector<double>{4.5});
}

TEST(CalibrationRequestDecisions, TheImusAccelerometerAndGyroscope) {
  CalibrationRequest imu = Imu();
  imu.gravity_mps2 = 9.81;
  imu.gyro_bias = GyroBiasSource::kAllRests;
  imu.gyro_nominal_unit = LogUnit::kRps;
  const CalibrationRequest a = AccelerometerRequest(imu);
  EXPECT_EQ(a.sensor, CalibrationSensor::kAccelerometer);
  EXPECT_EQ(a.units, LogUnit::kCounts);
  EXPECT_EQ(a.nominal_scale, imu.nominal_scale);
  EXPECT_EQ(a.gravity_mps2, 9.81);
  EXPECT_FALSE(a.gyro_nominal_scale || a.gyro_units || a.gyro_nominal_unit);
  EXPECT_FALSE(a.gyro_bias.has_value());
  EXPECT_NO_THROW(Validate(a));
  EXPECT_EQ(GyroscopeUnits(imu), LogUnit::kCounts);  // with the accelerometer's counts
  const LogScale rps = GyroscopeScale(imu);          // 100 counts per rad/s
  EXPECT_EQ(rps.nominal_unit, LogUnit::kRps);
  EXPECT_EQ(rps.gain, Eigen::Vector3d::Constant(1.0 / 100.0));
  imu.gyro_nominal_unit.reset();
  EXPECT_EQ(GyroscopeScale(imu).nominal_unit, LogUnit::kDps);  // the default
  EXPECT_EQ(GyroscopeScale(imu).gain,
            Eigen::Vector3d::Constant(1.0 / 100.0 * kRadPerDeg));
  imu.gyro_units = LogUnit::kDps;
  imu.gyro_nominal_scale.reset();
  EXPECT_EQ(GyroscopeScale(imu).unit, LogUnit::kDps);
  EXPECT_EQ(GyroscopeScale(imu).gain, Eigen::Vector3d::Constant(kRadPerDeg));
}

}  // namespace
}  // namespace mpcal::experiments
