#include "experiments/config/sensor_config.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "estimators/base/number_text.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/study_schema.h"

namespace mpcal::experiments {
namespace {

namespace cy = config_yaml;
using cy::Field;
using cy::NumberRule;
using estimators::Method;

constexpr NumberRule kPositive{[](double x) { return x > 0.0; }, "must be > 0"};
constexpr NumberRule kNonNegative{[](double x) { return x >= 0.0; }, "must be >= 0"};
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
// The noise and bias magnitudes, relative to |K|, that the bound and the fits
// resolve in double precision: the white sigma in [1e-12, 1e3] |K| (below, the
// information N K^2 / sigma^2 leaves the range where its inverse is exact; a
// sigma of 5e-324 mg is 0 m/s^2), every other magnitude at most 1e3 |K|.
constexpr double kMinWhiteOfReference = 1e-12;
constexpr double kMaxMagnitudeOfReference = 1e3;

double Identity(double x) { return x; }

// What differs between the two sensors; everything else is read by the same code.
struct SensorSpec {
  sim::SensorKind kind;
  std::string_view reference_key;
  double reference_default;  // NaN: required
  NumberRule reference_rule;
  double (*reference_to_si)(double);
  std::string_view bias_key;
  double (*to_si)(double);  // bias and noise unit -> SI
};

const SensorSpec kSensors[] = {
    {sim::SensorKind::kAccelerometer, "gravity_mps2", kStandardGravityMps2, kGravity,
     Identity, "bias_mg", MilliGToMps2},
    {sim::SensorKind::kGyroscope, "turntable_rate_dps",
     std::numeric_limits<double>::quiet_NaN(), kTurntableRate, DegToRad, "bias_dps",
     DegToRad},
};

sim::SensorKind OtherSensor(sim::SensorKind kind) {
  return kind == sim::SensorKind::kAccelerometer ? sim::SensorKind::kGyroscope
                                                 : sim::SensorKind::kAccelerometer;
}

// One of the sensor's methods (estimators::ParseMethodName); the other sensor's name
// of the norm method ("mmpm" for the accelerometer) is an error that gives this
// sensor's name.
// The gyroscope's method without a turntable (SensorStudyConfig::integration).
constexpr std::string_view kIntegration = "integration";

Method ReadMethod(const Field& field, sim::SensorKind kind) {
  const std::string text = cy::ReadString(field);
  if (const auto method = estimators::ParseMethodName(text, ReferenceOf(kind))) {
    return *method;
  }
  const sim::SensorKind other = OtherSensor(kind);
  if (estimators::ParseMethodName(text, ReferenceOf(other)) == Method::kNorm) {
    field.FailValue("is the " + std::string(SensorName(other)) +
                    "'s name of the norm method; use '" +
                    std::string(MethodLabel(kind, Method::kNorm)) + "' for the " +
                    std::string(SensorName(kind)));
  }
  if (kind == sim::SensorKind::kGyroscope) {
    const std::string_view names[] = {MethodLabel(kind, Method::kSixPosition),
                                      MethodLabel(kind, Method::kKnownOrientationLsq),
                                      MethodLabel(kind, Method::kNorm), kIntegration};
    cy::FailChoice(field, names);
  }
  const std::string_view names[] = {MethodLabel(kind, Method::kSixPosition),
                                    MethodLabel(kind, Method::kKnownOrientationLsq),
                                    MethodLabel(kind, Method::kNorm)};
  cy::FailChoice(field, names);
}

constexpr cy::Choice<Weighting> kWeightings[] = {
    {"diagonal", Weighting::kDiagonal},
    {"full", Weighting::kFull},
};

// weighting (absent: diagonal); full is a weight of the norm method's fit.
Weighting ReadWeighting(const Field& field, Method method, sim::SensorKind kind) {
  if (!field.present()) return Weighting::kDiagonal;
  const Weighting weighting = cy::ReadChoice<Weighting>(field, kWeightings);
  if (weighting == Weighting::kFull && method != Method::kNorm) {
    field.FailValue("needs method: " + std::string(MethodLabel(kind, Method::kNorm)) +
                    " (the full weight is the Gauss-Helmert fit's; " +
                    std::string(MethodLabel(kind, method)) + " has none)");
  }
  return weighting;
}

double ReadReference(const Field& section, const SensorSpec& spec) {
  const Field field = section.Child(spec.reference_key);
  if (!field.present() && !std::isnan(spec.reference_default)) {
    return spec.reference_default;
  }
  return spec.reference_to_si(cy::ReadNumber(field, spec.reference_rule));
}

Field NoiseField(const Field& noise, const SensorSpec& spec, NoiseKey key) {
  return noise.Child(NoiseKeyOf(spec.kind, key));
}

// A limit as a person reads it (3 digits: the limits are orders of magnitude).
std::string Rounded(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", x);
  return text;
}

// A magnitude in SI within [min, max] times |K| (the reference), or the key fails
// with both ends in the key's own unit.
double WithinReference(const Field& field, const SensorSpec& spec, double si,
                       double reference, double min, double max,
                       std::string_view what = "") {
  const double k = std::abs(reference);
  if (!(si >= min * k) || !(si <= max * k)) {
    const double per_unit = spec.to_si(1.0);
    field.FailAtKey(std::string(what) + "must be within [" + Rounded(min * k / per_unit) +
                    ", " + Rounded(max * k / per_unit) + "] (" + NumberText(min) +
                    " to " + NumberText(max) + " times " +
                    std::string(spec.reference_key) +
                    "): beyond, the bound and the fits are not computed in double "
                    "precision");
  }
  return si;
}

// An optional noise magnitude (0 = off) in the sensor's unit, in SI; 0 if absent.
double ReadOptionalNoise(const Field& noise, NoiseKey key, const SensorSpec& spec,
                         double reference) {
  const Field field = NoiseField(noise, spec, key);
  if (!field.present()) return 0.0;
  return WithinReference(field, spec, spec.to_si(cy::ReadNumber(field, kNonNegative)),
                         reference, 0.0, kMaxMagnitudeOfReference);
}

// The white per-sample sigma: white_sigma, or the density converted here, once,
// to density * sqrt(sample_rate_hz) (sim::WhiteSigmaPerSample), so that every user
// of NoiseModel::white_sigma (the estimators' weight, the bound) sees it.
double ReadWhiteSigma(const Field& noise, const SensorSpec& spec,
                      const SensorContext& context, double reference) {
  const Field sigma = NoiseField(noise, spec, NoiseKey::kWhiteSigma);
  const Field density = NoiseField(noise, spec, NoiseKey::kWhiteDensity);
  std::string both = "'";  // (appends: GCC 12 warns falsely on "'" + std::string)
  both.append(NoiseKeyOf(spec.kind, NoiseKey::kWhiteSigma)).append("' (per sample) or '");
  both.append(NoiseKeyOf(spec.kind, NoiseKey::kWhiteDensity)).append("'");
  if (sigma.present() && density.present()) {
    density.FailAtKey("give either " + both + ", not both");
  }
  // The estimators weight by 1/sigma^2: sigma = 0 is not a noise-free sensor here.
  if (sigma.present()) {
    return WithinReference(sigma, spec, spec.to_si(cy::ReadNumber(sigma, kPositive)),
                           reference, kMinWhiteOfReference, kMaxMagnitudeOfReference);
  }
  if (!density.present()) sigma.FailAtKey("missing (required): give " + both);
  sim::NoiseModel white;
  white.white_density_per_sqrt_hz = spec.to_si(cy::ReadNumber(density, kPositive));
  return WithinReference(density, spec,
                         sim::WhiteSigmaPerSample(white, context.sample_rate_hz),
                         reference, kMinWhiteOfReference, kMaxMagnitudeOfReference);
}

// The bias instability: sigma and tau together, or neither.
void ReadBiasInstability(const Field& noise, const SensorSpec& spec, double reference,
                         sim::NoiseModel& model) {
  const Field bias = NoiseField(noise, spec, NoiseKey::kBiasInstability);
  const Field tau = NoiseField(noise, spec, NoiseKey::kBiasInstabilityTau);
  if (bias.present() != tau.present()) {
    (bias.present() ? tau : bias)
        .FailAtKey("missing: give '" +
                   std::string(NoiseKeyOf(spec.kind, NoiseKey::kBiasInstability)) +
                   "' and '" +
                   std::string(NoiseKeyOf(spec.kind, NoiseKey::kBiasInstabilityTau)) +
                   "' together (or neither)");
  }
  if (!bias.present()) return;
  model.bias_instability_sigma =
      WithinReference(bias, spec, spec.to_si(cy::ReadNumber(bias, kNonNegative)),
                      reference, 0.0, kMaxMagnitudeOfReference);
  model.bias_instability_tau_s = cy::ReadNumber(tau, kPositive);
}

// The noise section in SI (sim/sensor_truth.h), one read per process.
sim::NoiseModel ReadNoise(const Field& noise, const SensorSpec& spec,
                          const SensorContext& context, double reference) {
  sim::NoiseModel model;
  model.white_sigma = ReadWhiteSigma(noise, spec, context, reference);
  ReadBiasInstability(noise, spec, reference, model);
  model.random_walk_per_sqrt_s =
      ReadOptionalNoise(noise, NoiseKey::kRandomWalk, spec, reference);
  model.turn_on_sigma = ReadOptionalNoise(noise, NoiseKey::kTurnOn, spec, reference);
  model.quantization_step =
      ReadOptionalNoise(noise, NoiseKey::kQuantization, spec, reference);
  if (model.quantization_step > 0.0 &&
      context.noise_generation != sim::NoiseGeneration::kRaw) {
    NoiseField(noise, spec, NoiseKey::kQuantization)
        .FailValue(
            "needs noise_generation: raw (aggregate mode draws the position means, "
            "never the samples to quantize)");
  }
  return model;
}

// The rig section (absent: the ideal rig); the keys of the gyroscope's turntable
// are not in the accelerometer's schema. `reference` is the sensor's, in SI.
sim::RigErrors ReadRig(const Field& rig, double reference, const SensorContext& context) {
  sim::RigErrors errors;
  if (!rig.present()) return errors;
  const Field pose = rig.Child("pose_error_deg");
  if (pose.present())
    errors.pose_sigma_rad = DegToRad(cy::ReadNumber(pose, kNonNegative));
  const Field rate = rig.Child("rate_error_ppm");
  if (rate.present()) errors.rate_error = kPpm * cy::ReadNumber(rate, kRateErrorPpm);
  const Field jitter = rig.Child("rate_jitter_ppm");
  if (jitter.present()) {
    errors.rate_jitter_sigma = kPpm * cy::ReadNumber(jitter, kNonNegative);
  }
  const Field both = rig.Child("both_directions");
  errors.both_directions = both.present() && cy::ReadBool(both);
  const Field latitude = rig.Child("site_latitude_deg");
  if (latitude.present()) {
    errors.latitude_rad = DegToRad(cy::ReadNumber(latitude, kLatitude));
    if (!(std::abs(reference) / context.sample_rate_hz < std::numbers::pi)) {
      latitude.FailAtKey(
          "needs the table to turn less than half a turn per sample "
          "(|turntable_rate_dps| < 180 * sample_rate_hz)");
    }
  }
  return errors;
}

// The three groups of the paper's nine as a sensor section names them: their key,
// where they start in xi and their unit to SI.
struct ParameterGroup {
  std::string_view key;
  int first;
  double (*to_si)(double);
};
std::array<ParameterGroup, 3> GroupsOf(const SensorSpec& spec) {
  return {{{"scale_factor", estimators::kSfX, Identity},
           {spec.bias_key, estimators::kBiasX, spec.to_si},
           {"nonorthogonality_deg", estimators::kThetaYz, DegToRad}}};
}

// The largest |z| of the population's draws (sim/normal.h, PreciseNormals): a
// truth mean + z sd is always within the rules of the truth keys when
// |mean| + kMaxDrawnZ sd is.
constexpr double kMaxDrawnZ = 8.57;

// `population_sd`: the spread of each true parameter over the population [SI].
estimators::ParamVector ReadPopulationSd(const Field& section, const SensorSpec& spec,
                                         const SensorStudyConfig& sensor) {
  estimators::ParamVector sd = estimators::ParamVector::Zero();
  if (!section.present()) return sd;
  const Eigen::Vector3d limit_of[] = {
      Eigen::Vector3d::Constant(0.5),
      Eigen::Vector3d::Constant(kMaxMagnitudeOfReference * std::abs(sensor.reference)),
      Eigen::Vector3d::Constant(DegToRad(10.0))};
  std::size_t g = 0;
  for (const ParameterGroup& group : GroupsOf(spec)) {
    const Field f = section.Child(group.key);
    const Eigen::Vector3d limit = limit_of[g++];
    if (!f.present()) continue;
    const Eigen::Vector3d v = cy::ReadVector3(f, kNonNegative).unaryExpr(group.to_si);
    const Eigen::Vector3d mean = sensor.truth.xi().segment<3>(group.first);
    if (((mean.cwiseAbs() + kMaxDrawnZ * v).array() >= limit.array()).any()) {
      f.FailAtKey(
          "the mean +- 8.57 sd (the widest draw) must stay within the truth key's "
          "range: a sensor drawn there would break the model (1 + SF > 0, small angles)");
    }
    sd.segment<3>(group.first) = v;
  }
  return sd;
}

// `spec`: the largest acceptable |estimate - truth| of each parameter given [SI].
std::array<std::optional<double>, estimators::kNumParams> ReadSpec(
    const Field& section, const SensorSpec& spec) {
  std::array<std::optional<double>, estimators::kNumParams> limits{};
  if (!section.present()) return limits;
  for (const ParameterGroup& group : GroupsOf(spec)) {
    const Field f = section.Child(group.key);
    if (!f.present()) continue;
    const Eigen::Vector3d v = cy::ReadVector3(f, kPositive).unaryExpr(group.to_si);
    for (int a = 0; a < 3; ++a) limits[static_cast<std::size_t>(group.first + a)] = v[a];
  }
  return limits;
}

SensorStudyConfig ReadSensor(const Field& section, const SensorSpec& spec,
                             const SensorContext& context) {
  SensorStudyConfig sensor;
  sensor.kind = spec.kind;
  const Field method = section.Child("method");
  sensor.integration =
      spec.kind == sim::SensorKind::kGyroscope && cy::ReadString(method) == kIntegration;
  sensor.method = sensor.integration ? Method::kNorm : ReadMethod(method, spec.kind);
  sensor.weighting = ReadWeighting(section.Child("weighting"), sensor.method, spec.kind);
  sensor.reference = ReadReference(section, spec);
  const Eigen::Vector3d scale_factor =
      cy::ReadVector3(section.Child("scale_factor"), kScaleFactor);
  const Field bias_field = section.Child(spec.bias_key);
  const Eigen::Vector3d bias =
      cy::ReadVector3(bias_field, cy::kAnyFinite).unaryExpr(spec.to_si);
  WithinReference(bias_field, spec, bias.cwiseAbs().maxCoeff(), sensor.reference, 0.0,
                  kMaxMagnitudeOfReference, "each |value| ");
  const Eigen::Vector3d theta_rad =
      cy::ReadVector3(section.Child("nonorthogonality_deg"), kAngleDeg)
          .unaryExpr(&DegToRad);
  sensor.truth = estimators::CalibrationModel::FromParts(scale_factor, bias, theta_rad);
  const Field rotation = section.Child("frame_rotation_deg");  // the gyroscope's only
  if (rotation.present()) {
    sensor.frame_rotation_rad = cy::ReadVector3(rotation, kAngleDeg).unaryExpr(&DegToRad);
  }
  sensor.noise = ReadNoise(section.Child("noise"), spec, context, sensor.reference);
  sensor.rig = ReadRig(section.Child("rig"), sensor.reference, context);
  sensor.population_sd = ReadPopulationSd(section.Child("population_sd"), spec, sensor);
  sensor.spec = ReadSpec(section.Child("spec"), spec);
  return sensor;
}

}  // namespace

std::vector<SensorStudyConfig> ReadSensors(const Field& root,
                                           const SensorContext& context) {
  std::vector<SensorStudyConfig> sensors;
  for (const SensorSpec& spec : kSensors) {
    const Field section = root.Child(SensorName(spec.kind));
    if (section.present()) sensors.push_back(ReadSensor(section, spec, context));
  }
  if (sensors.empty()) {
    root.FailRaw("no sensor: give an 'accelerometer' or a 'gyroscope' section (or both)");
  }
  return sensors;
}

std::string MethodOverride(sim::SensorKind kind, Method method) {
  std::string text(SensorName(kind));
  return text.append(".method=").append(MethodLabel(kind, method));
}

}  // namespace mpcal::experiments
