// SPDX-License-Identifier: BSD-3-Clause
// The keys of the sensor sections (`accelerometer`, `gyroscope`): method, reference,
// true parameters, noise, rig, population and spec. Each sensor names its bias and
// noise keys in its own unit (mg, deg/s); everything else is read by the same rows.

#include <cmath>
#include <limits>

#include "estimators/base/units.h"
#include "experiments/config/internal/schema_access.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/study_schema.h"

namespace mpcal::experiments {
namespace {

using config_yaml::Choice;
using config_yaml::NumberRule;
using estimators::Method;
using schema::Number;
using schema::SensorFor;
using schema::UnlessDefault;
using schema::UnlessZero;
using schema::Vector3;
using sim::SensorKind;

constexpr NumberRule kScaleFactor{[](double x) { return std::abs(x) < 0.5; },
                                  "must be within (-0.5, 0.5)"};
constexpr NumberRule kAngleDeg{[](double x) { return std::abs(x) < 10.0; },
                               "must be within (-10, 10) deg"};
constexpr NumberRule kLatitude{[](double x) { return std::abs(x) <= 90.0; },
                               "must be in [-90, 90] deg"};
constexpr NumberRule kRateErrorPpm{[](double x) { return x > -1e6; },
                                   "must be > -1000000 (the table must turn)"};
// The references a bound and a fit can be computed for: beyond these the
// information over- or underflows (gravity 1e300 made every parameter look
// unobservable) and no bench works there.
constexpr NumberRule kGravity{[](double x) { return x >= 1e-3 && x <= 1e3; },
                              "must be within [0.001, 1000] m/s^2"};
constexpr NumberRule kTurntableRate{
    [](double x) { return std::abs(x) >= 1e-3 && std::abs(x) <= 1e5; },
    "must be within [0.001, 100000] deg/s in magnitude (either sense)"};

// The unit of a sensor's bias and noise keys: mg or deg/s.
constexpr Unit UnitOf(SensorKind kind) {
  return kind == SensorKind::kAccelerometer ? schema::kMilliG : schema::kDegrees;
}

// The gyroscope's methods without a turntable (SensorStudyConfig::integration,
// SensorStudyConfig::known_angle).
constexpr std::string_view kIntegration = "integration";
constexpr std::string_view kKnownAngle = "known_angle";

// One of the sensor's methods (estimators::ParseMethodName); the other sensor's name
// of the norm method ("mmpm" for the accelerometer) is an error that gives this
// sensor's name.
void SetMethod(SensorStudyConfig& sensor, const std::string& text) {
  const SensorKind kind = sensor.kind;
  const std::string path = std::string(SensorName(kind)) + ".method";
  sensor.integration = kind == SensorKind::kGyroscope && text == kIntegration;
  sensor.known_angle = kind == SensorKind::kGyroscope && text == kKnownAngle;
  if (sensor.from_log()) {
    sensor.method = Method::kNorm;
    return;
  }
  if (const auto method = estimators::ParseMethodName(text, ReferenceOf(kind))) {
    sensor.method = *method;
    return;
  }
  const SensorKind other = kind == SensorKind::kAccelerometer
                               ? SensorKind::kGyroscope
                               : SensorKind::kAccelerometer;
  if (estimators::ParseMethodName(text, ReferenceOf(other)) == Method::kNorm) {
    throw KeyError(path, KeyError::Place::kValue,
                   "is the " + std::string(SensorName(other)) +
                       "'s name of the norm method; use '" +
                       std::string(MethodLabel(kind, Method::kNorm)) + "' for the " +
                       std::string(SensorName(kind)),
                   text);
  }
  std::vector<std::string_view> names = {MethodLabel(kind, Method::kSixPosition),
                                         MethodLabel(kind, Method::kKnownOrientationLsq),
                                         MethodLabel(kind, Method::kNorm)};
  if (kind == SensorKind::kGyroscope) {
    names.push_back(kIntegration);
    names.push_back(kKnownAngle);
  }
  throw KeyError(path, KeyError::Place::kValue, config_yaml::ChoiceMessage(text, names),
                 text);
}

constexpr Choice<Weighting> kWeightings[] = {
    {"diagonal", Weighting::kDiagonal},
    {"full", Weighting::kFull},
};

// The rows every sensor has, for the sensor K.
template <SensorKind K>
struct Rows {
  static constexpr Unit kUnit = UnitOf(K);

  static constexpr KeySchema MethodKey() {
    return {.name = "method",
            .value = {.type = ValueType::kText,
                      .set =
                          [](StudyConfig& s, const SettingValue& v) {
                            SetMethod(SensorFor(s, K), schema::Text(v));
                          },
                      .get = [](const StudyConfig& s) -> KeyValue {
                        const SensorStudyConfig* sensor = FindSensor(s, K);
                        if (sensor == nullptr) return std::nullopt;
                        return std::string(MethodLabelOf(*sensor));
                      }}};
  }
  static constexpr KeySchema WeightingKey() {
    return {
        .name = "weighting",
        .required = false,
        .value = {.type = ValueType::kText,
                  .set =
                      [](StudyConfig& s, const SettingValue& v) {
                        SensorFor(s, K).weighting =
                            schema::ChoiceOf<experiments::Weighting>(
                                std::string(SensorName(K)) + ".weighting",
                                schema::Text(v), kWeightings);
                      },
                  .get = [](const StudyConfig& s) -> KeyValue {
                    const SensorStudyConfig* sensor = FindSensor(s, K);
                    if (sensor == nullptr) return std::nullopt;
                    return std::string(schema::NameOf(
                        sensor->weighting,
                        std::span<const Choice<experiments::Weighting>>(kWeightings)));
                  }}};
  }
  // A part of the truth (scale factors, biases or angles: `first` in xi) in `unit`.
  template <int kFirst>
  static constexpr KeySchema Truth(std::string_view name, NumberRule rule) {
    return {.name = name,
            .value = {.type = ValueType::kVector3,
                      .unit = TruthUnit(kFirst),
                      .rule = rule,
                      .set =
                          [](StudyConfig& s, const SettingValue& v) {
                            SensorStudyConfig& sensor = SensorFor(s, K);
                            estimators::ParamVector xi = sensor.truth.xi();
                            xi.segment<3>(kFirst) =
                                schema::ToSi3(TruthUnit(kFirst), Vector3(v));
                            sensor.truth = estimators::CalibrationModel(xi);
                          },
                      .get = [](const StudyConfig& s) -> KeyValue {
                        const SensorStudyConfig* sensor = FindSensor(s, K);
                        if (sensor == nullptr) return std::nullopt;
                        return schema::FromSi3(TruthUnit(kFirst),
                                               sensor->truth.xi().segment<3>(kFirst));
                      }}};
  }
  // A small rotation of the sensor (three angles, deg; optional, 0 when absent).
  template <Eigen::Vector3d SensorStudyConfig::*kField>
  static constexpr KeySchema Rotation(std::string_view name) {
    return {
        .name = name,
        .required = false,
        .value = {.type = ValueType::kVector3,
                  .unit = schema::kDegrees,
                  .rule = kAngleDeg,
                  .set =
                      [](StudyConfig& s, const SettingValue& v) {
                        SensorFor(s, K).*kField =
                            schema::ToSi3(schema::kDegrees, Vector3(v));
                      },
                  .get = [](const StudyConfig& s) -> KeyValue {
                    const SensorStudyConfig* sensor = FindSensor(s, K);
                    if (sensor == nullptr) return std::nullopt;
                    return UnlessZero(schema::FromSi3(schema::kDegrees, sensor->*kField));
                  }}};
  }
  // The unit of the group of xi that begins at `first`.
  static constexpr Unit TruthUnit(int first) {
    if (first == estimators::kBiasX) return kUnit;
    if (first == estimators::kThetaYz) return schema::kDegrees;
    return schema::kNoUnit;
  }
  // A noise process's magnitude (or its tau) in the sensor's unit.
  template <NoiseKey kKey, double sim::NoiseModel::*kField>
  static constexpr KeySchema Noise(NumberRule rule) {
    return {.name = NoiseKeyOf(K, kKey),
            .required = false,
            .value = {.unit = NoiseUnit(kKey),
                      .rule = rule,
                      .set =
                          [](StudyConfig& s, const SettingValue& v) {
                            SensorStudyConfig& sensor = SensorFor(s, K);
                            sim::NoiseModel& noise = sensor.noise;
                            noise.*kField = ToSi(NoiseUnit(kKey), Number(v));
                            const bool white = kKey == NoiseKey::kWhiteSigma ||
                                               kKey == NoiseKey::kWhiteDensity;
                            if (white && !(noise.*kField > 0.0)) {  // 0 in SI
                              throw KeyError(std::string(SensorName(K)) + ".noise." +
                                                 std::string(NoiseKeyOf(K, kKey)),
                                             KeyError::Place::kKey,
                                             schema::WithinReferenceMessage(
                                                 sensor, schema::kMinWhiteOfReference,
                                                 schema::kMaxMagnitudeOfReference));
                            }
                            // The white noise is one of its two forms.
                            if (kKey == NoiseKey::kWhiteSigma)
                              noise.white_density_per_sqrt_hz = 0;
                            if (kKey == NoiseKey::kWhiteDensity) noise.white_sigma = 0;
                          },
                      .get = [](const StudyConfig& s) -> KeyValue {
                        const SensorStudyConfig* sensor = FindSensor(s, K);
                        if (sensor == nullptr) return std::nullopt;
                        return UnlessDefault(
                            FromSi(NoiseUnit(kKey), sensor->noise.*kField), 0.0);
                      }}};
  }
  static constexpr Unit NoiseUnit(NoiseKey key) {
    return key == NoiseKey::kBiasInstabilityTau ? schema::kNoUnit : kUnit;
  }
  // A part of population_sd (`kFirst` in xi).
  template <int kFirst>
  static constexpr KeySchema Spread(std::string_view name) {
    return {.name = name,
            .required = false,
            .value = {.type = ValueType::kVector3,
                      .unit = TruthUnit(kFirst),
                      .rule = schema::kNonNegative,
                      .set =
                          [](StudyConfig& s, const SettingValue& v) {
                            SensorFor(s, K).population_sd.segment<3>(kFirst) =
                                schema::ToSi3(TruthUnit(kFirst), Vector3(v));
                          },
                      .get = [](const StudyConfig& s) -> KeyValue {
                        const SensorStudyConfig* sensor = FindSensor(s, K);
                        if (sensor == nullptr) return std::nullopt;
                        return UnlessZero(schema::FromSi3(
                            TruthUnit(kFirst), sensor->population_sd.segment<3>(kFirst)));
                      }}};
  }
  // A part of the spec (`kFirst` in xi): each of its three limits.
  template <int kFirst>
  static constexpr KeySchema Limit(std::string_view name) {
    return {.name = name,
            .required = false,
            .value = {.type = ValueType::kVector3,
                      .unit = TruthUnit(kFirst),
                      .rule = schema::kPositive,
                      .set =
                          [](StudyConfig& s, const SettingValue& v) {
                            SensorStudyConfig& sensor = SensorFor(s, K);
                            const Eigen::Vector3d si =
                                schema::ToSi3(TruthUnit(kFirst), Vector3(v));
                            for (int a = 0; a < 3; ++a) {
                              sensor.spec[static_cast<std::size_t>(kFirst + a)] = si[a];
                            }
                          },
                      .get = [](const StudyConfig& s) -> KeyValue {
                        const SensorStudyConfig* sensor = FindSensor(s, K);
                        if (sensor == nullptr) return std::nullopt;
                        Eigen::Vector3d si;
                        for (int a = 0; a < 3; ++a) {
                          const auto& limit =
                              sensor->spec[static_cast<std::size_t>(kFirst + a)];
                          if (!limit) return std::nullopt;
                          si[a] = *limit;
                        }
                        return schema::FromSi3(TruthUnit(kFirst), si);
                      }}};
  }
  static constexpr KeySchema PoseError() {
    return {.name = "pose_error_deg",
            .required = false,
            .value = {.unit = schema::kDegrees,
                      .rule = schema::kNonNegative,
                      .set =
                          [](StudyConfig& s, const SettingValue& v) {
                            SensorFor(s, K).rig.pose_sigma_rad = DegToRad(Number(v));
                          },
                      .get = [](const StudyConfig& s) -> KeyValue {
                        const SensorStudyConfig* sensor = FindSensor(s, K);
                        if (sensor == nullptr) return std::nullopt;
                        return UnlessDefault(
                            FromSi(schema::kDegrees, sensor->rig.pose_sigma_rad), 0.0);
                      }}};
  }
  // The white noise, bias instability, random walk, quantization and turn-on bias.
  static constexpr std::array<KeySchema, std::size(kNoiseKeyNames)> NoiseKeys() {
    using sim::NoiseModel;
    return {{
        Noise<NoiseKey::kWhiteSigma, &NoiseModel::white_sigma>(schema::kPositive),
        Noise<NoiseKey::kWhiteDensity, &NoiseModel::white_density_per_sqrt_hz>(
            schema::kPositive),
        Noise<NoiseKey::kBiasInstability, &NoiseModel::bias_instability_sigma>(
            schema::kNonNegative),
        Noise<NoiseKey::kBiasInstabilityTau, &NoiseModel::bias_instability_tau_s>(
            schema::kPositive),
        Noise<NoiseKey::kRandomWalk, &NoiseModel::random_walk_per_sqrt_s>(
            schema::kNonNegative),
        Noise<NoiseKey::kQuantization, &NoiseModel::quantization_step>(
            schema::kNonNegative),
        Noise<NoiseKey::kTurnOn, &NoiseModel::turn_on_sigma>(schema::kNonNegative),
    }};
  }
  // population_sd and spec: the truth keys, each optional.
  static constexpr std::array<KeySchema, 3> SpreadKeys() {
    return {{Spread<estimators::kSfX>("scale_factor"),
             Spread<estimators::kBiasX>(K == SensorKind::kAccelerometer ? "bias_mg"
                                                                        : "bias_dps"),
             Spread<estimators::kThetaYz>("nonorthogonality_deg")}};
  }
  static constexpr std::array<KeySchema, 3> LimitKeys() {
    return {{Limit<estimators::kSfX>("scale_factor"),
             Limit<estimators::kBiasX>(K == SensorKind::kAccelerometer ? "bias_mg"
                                                                       : "bias_dps"),
             Limit<estimators::kThetaYz>("nonorthogonality_deg")}};
  }
};

using Accelerometer = Rows<SensorKind::kAccelerometer>;
using Gyroscope = Rows<SensorKind::kGyroscope>;

constexpr auto kAccelerometerNoiseKeys = Accelerometer::NoiseKeys();
constexpr auto kGyroscopeNoiseKeys = Gyroscope::NoiseKeys();
constexpr auto kAccelerometerSpreadKeys = Accelerometer::SpreadKeys();
constexpr auto kGyroscopeSpreadKeys = Gyroscope::SpreadKeys();
constexpr auto kAccelerometerLimitKeys = Accelerometer::LimitKeys();
constexpr auto kGyroscopeLimitKeys = Gyroscope::LimitKeys();

// The calibration rig (sim/rig.h); every key optional, all off by default.
constexpr KeySchema kAccelerometerRigKeys[] = {Accelerometer::PoseError()};

sim::RigErrors& GyroRig(StudyConfig& s) {
  return SensorFor(s, SensorKind::kGyroscope).rig;
}
const sim::RigErrors* FindGyroRig(const StudyConfig& s) {
  const SensorStudyConfig* sensor = FindSensor(s, SensorKind::kGyroscope);
  return sensor == nullptr ? nullptr : &sensor->rig;
}

constexpr KeySchema kGyroscopeRigKeys[] = {
    Gyroscope::PoseError(),
    {.name = "rate_error_ppm",
     .required = false,
     .value = {.unit = schema::kPartsPerMillion,
               .rule = kRateErrorPpm,
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     GyroRig(s).rate_error = ToSi(schema::kPartsPerMillion, Number(v));
                   },
               .get = [](const StudyConfig& s) -> KeyValue {
                 const sim::RigErrors* rig = FindGyroRig(s);
                 if (rig == nullptr) return std::nullopt;
                 return UnlessDefault(FromSi(schema::kPartsPerMillion, rig->rate_error),
                                      0.0);
               }}},
    {.name = "rate_jitter_ppm",
     .required = false,
     .value = {.unit = schema::kPartsPerMillion,
               .rule = schema::kNonNegative,
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     GyroRig(s).rate_jitter_sigma =
                         ToSi(schema::kPartsPerMillion, Number(v));
                   },
               .get = [](const StudyConfig& s) -> KeyValue {
                 const sim::RigErrors* rig = FindGyroRig(s);
                 if (rig == nullptr) return std::nullopt;
                 return UnlessDefault(
                     FromSi(schema::kPartsPerMillion, rig->rate_jitter_sigma), 0.0);
               }}},
    {.name = "both_directions",
     .required = false,
     .value = {.type = ValueType::kBool,
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     GyroRig(s).both_directions = schema::Bool(v);
                   },
               .get = [](const StudyConfig& s) -> KeyValue {
                 const sim::RigErrors* rig = FindGyroRig(s);
                 if (rig == nullptr) return std::nullopt;
                 return UnlessDefault(rig->both_directions, false);
               }}},
    {.name = "site_latitude_deg",
     .required = false,
     .value = {.unit = schema::kDegrees,
               .rule = kLatitude,
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     GyroRig(s).latitude_rad = DegToRad(Number(v));
                   },
               .get = [](const StudyConfig& s) -> KeyValue {
                 const sim::RigErrors* rig = FindGyroRig(s);
                 if (rig == nullptr || !rig->latitude_rad) return std::nullopt;
                 return FromSi(schema::kDegrees, *rig->latitude_rad);
               }}},
};

// gyroscope.bias_from: where the integration's fit observes the bias.
constexpr Choice<estimators::GyroBiasSource> kIntegrationBias[] = {
    {"initial_rest_observed", estimators::GyroBiasSource::kInitialRestObserved},
    {"all_rests", estimators::GyroBiasSource::kAllRests},
};

constexpr KeySchema kIntegrationBiasKey{
    .name = "bias_from",
    .required = false,
    .value = {
        .type = ValueType::kText,
        .set =
            [](StudyConfig& s, const SettingValue& v) {
              SensorFor(s, SensorKind::kGyroscope).integration_bias =
                  schema::ChoiceOf<estimators::GyroBiasSource>(
                      "gyroscope.bias_from", schema::Text(v), kIntegrationBias);
            },
        .get = [](const StudyConfig& s) -> KeyValue {
          const SensorStudyConfig* sensor = FindSensor(s, SensorKind::kGyroscope);
          if (sensor == nullptr || sensor->integration_bias ==
                                       estimators::GyroBiasSource::kInitialRestObserved) {
            return std::nullopt;
          }
          return std::string(schema::NameOf(
              sensor->integration_bias,
              std::span<const Choice<estimators::GyroBiasSource>>(kIntegrationBias)));
        }}};

constexpr KeySchema kAccelerometerKeys[] = {
    Accelerometer::MethodKey(),
    Accelerometer::WeightingKey(),
    {.name = "gravity_mps2",
     .required = false,
     .value = {.rule = kGravity,
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     SensorFor(s, SensorKind::kAccelerometer).reference = Number(v);
                   },
               .get = [](const StudyConfig& s) -> KeyValue {
                 const SensorStudyConfig* sensor =
                     FindSensor(s, SensorKind::kAccelerometer);
                 if (sensor == nullptr) return std::nullopt;
                 return KeyValue(sensor->reference);
               }}},
    Accelerometer::Truth<estimators::kSfX>("scale_factor", kScaleFactor),
    Accelerometer::Truth<estimators::kBiasX>("bias_mg", config_yaml::kAnyFinite),
    Accelerometer::Truth<estimators::kThetaYz>("nonorthogonality_deg", kAngleDeg),
    Accelerometer::Rotation<&SensorStudyConfig::mounting_rotation_rad>(
        "mounting_rotation_deg"),
    {.name = "noise", .children = kAccelerometerNoiseKeys},
    {.name = "rig", .required = false, .children = kAccelerometerRigKeys},
    {.name = "population_sd", .required = false, .children = kAccelerometerSpreadKeys},
    {.name = "spec", .required = false, .children = kAccelerometerLimitKeys},
};

constexpr KeySchema kGyroscopeKeys[] = {
    Gyroscope::MethodKey(),
    Gyroscope::WeightingKey(),
    {.name = "turntable_rate_dps",
     .value = {.unit = schema::kDegrees,
               .rule = kTurntableRate,
               .set =
                   [](StudyConfig& s, const SettingValue& v) {
                     SensorFor(s, SensorKind::kGyroscope).reference = DegToRad(Number(v));
                   },
               .get = [](const StudyConfig& s) -> KeyValue {
                 const SensorStudyConfig* sensor = FindSensor(s, SensorKind::kGyroscope);
                 if (sensor == nullptr) return std::nullopt;
                 return FromSi(schema::kDegrees, sensor->reference);
               }}},
    Gyroscope::Truth<estimators::kSfX>("scale_factor", kScaleFactor),
    Gyroscope::Truth<estimators::kBiasX>("bias_dps", config_yaml::kAnyFinite),
    Gyroscope::Truth<estimators::kThetaYz>("nonorthogonality_deg", kAngleDeg),
    Gyroscope::Rotation<&SensorStudyConfig::frame_rotation_rad>("frame_rotation_deg"),
    kIntegrationBiasKey,
    {.name = "noise", .children = kGyroscopeNoiseKeys},
    {.name = "rig", .required = false, .children = kGyroscopeRigKeys},
    {.name = "population_sd", .required = false, .children = kGyroscopeSpreadKeys},
    {.name = "spec", .required = false, .children = kGyroscopeLimitKeys},
};

}  // namespace

std::span<const KeySchema> SensorKeys(SensorKind sensor) {
  if (sensor == SensorKind::kAccelerometer) return kAccelerometerKeys;
  return kGyroscopeKeys;
}

}  // namespace mpcal::experiments
