// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/sensor_setup.h"

#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>

#include "estimators/base/config_error.h"
#include "estimators/bound/six_position_covariance.h"
#include "estimators/design/design_scores.h"
#include "experiments/config/navigation_settings.h"
#include "experiments/engine/navigation_trial.h"
#include "experiments/engine/population.h"
#include "experiments/studies/study_log.h"
#include "sim/mean_covariance.h"
#include "sim/rig.h"

namespace mpcal::experiments {

namespace {

// The design of the gyroscope by integration (SensorStudyConfig::integration): the
// study's accelerometer and gyroscope, poses, samples, rate and `log` motion.
IntegrationDesign IntegrationDesignOf(const StudyConfig& config,
                                      const SensorStudyConfig& gyroscope) {
  IntegrationDesign d;
  for (const SensorStudyConfig& s : config.sensors) {
    if (s.kind == sim::SensorKind::kAccelerometer) {
      d.log.accelerometer = {s.truth, PerSampleNoise(s, config.sample_rate_hz)};
      d.log.gravity_mps2 = std::abs(s.reference);
    }
  }
  d.log.gyroscope = {gyroscope.truth, PerSampleNoise(gyroscope, config.sample_rate_hz)};
  d.log.gyroscope_rotation_rad = gyroscope.frame_rotation_rad;
  d.log.positions = config.positions;
  d.log.samples_per_position = config.samples_per_position;
  d.log.sample_rate_hz = config.sample_rate_hz;
  const LogSettings& log = config.log;
  d.log.motion = {log.initial_static_s, log.motion_s, log.handheld_rad, log.twist_rad,
                  log.timestamp_jitter};
  if (log.motion) d.motion = log.motion->motion;
  d.motions_left_out = log.motions_left_out;
  d.options.bias = gyroscope.integration_bias;
  return d;
}

// The design of the gyroscope by known angles (SensorStudyConfig::known_angle): the
// log of the integration's design (the same poses, samples, rate and `log` motion)
// with the `log` turns.
KnownAngleDesign KnownAngleDesignOf(const StudyConfig& config,
                                    const SensorStudyConfig& gyroscope) {
  KnownAngleDesign d{IntegrationDesignOf(config, gyroscope).log};
  const LogSettings& log = config.log;
  if (log.known_angle_turn_rad) {
    d.log.known_angle_turns = sim::LogTurns{.angle_rad = *log.known_angle_turn_rad,
                                            .turn_s = log.known_angle_turn_s,
                                            .both_senses = log.known_angle_both_senses};
  }
  return d;
}

// The covariance of one axis' position means under the sensor's whole noise model
// (sim::PositionMeanCovariance), the visits in the order SensorDesign lists them:
// the full weight of the norm method's fit and the full-noise bound.
estimators::PositionCovariance SensorMeanCovariance(const StudyConfig& config,
                                                    const SensorStudyConfig& sensor) {
  const std::vector<int> samples = sim::VisitSampleCounts(
      config.positions, config.samples_per_position, sensor.rig.both_directions);
  return estimators::PositionCovariance(sim::PositionMeanCovariance(
      {sensor.noise, config.sample_rate_hz, config.transition_s}, samples));
}

// "key 'positions': value 'six' (6 directions)".
std::string PositionsKey(const StudyConfig& config) {
  return "key 'positions': value '" + config.positions.name + "' (" +
         std::to_string(config.positions.directions.size()) + " directions)";
}

// What makes the integration's motion: the recorded motion's key, or the positions.
std::string MotionOf(const StudyConfig& config) {
  if (!config.log.motion) return PositionsKey(config) + " with the log's motion";
  return "key 'log.motion': value '" + config.log.motion->motion->name + "'";
}

// The integration calibrates the accelerometer by MPM on the same poses first (its
// error is in the gyroscope's weight): poses that do not determine it are refused,
// naming what they leave open.
void RequireDeterminedAccelerometer(const StudyConfig& config, const std::string& where) {
  for (const SensorStudyConfig& s : config.sensors) {
    if (s.kind != sim::SensorKind::kAccelerometer) continue;
    const std::string names = UnobservableNames(SensorCrlb(config, s));
    if (names.empty()) return;
    throw ConfigError(where + ": " + PositionsKey(config) +
                      ": the gyroscope's integration calibrates the accelerometer by "
                      "mpm on these poses, and they do not determine its " +
                      names +
                      ": give at least 9 positions, not all on one plane or cone");
  }
}

// The integration's bound, all twelve [SI]; ConfigError naming the key for a study
// whose log or poses it cannot be computed for.
estimators::GyroParamMatrix IntegrationCovariance(const StudyConfig& config,
                                                  const SensorStudyConfig& gyroscope) {
  const std::string where = "study '" + config.name + "'";
  RequireDeterminedAccelerometer(config, where);
  try {
    return IntegrationBound(IntegrationDesignOf(config, gyroscope), config.seed);
  } catch (const sim::LogOptionsError& e) {
    ThrowAtStudyKey(e, where);
  } catch (const UndeterminedIntegration& e) {
    throw ConfigError(where + ": " + MotionOf(config) + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    if (!config.log.motion) throw;
    throw ConfigError(
        where + ": " + MotionOf(config) +
        ": the integration cannot be fitted on its rests and motions: " + e.what());
  }
}

// The known-angle method's bound, all twelve [SI]; ConfigError naming the key for a
// study whose log it cannot be computed for (poses without one along each axis).
estimators::GyroParamMatrix KnownAngleCovariance(const StudyConfig& config,
                                                 const SensorStudyConfig& gyroscope) {
  try {
    return KnownAngleTrialBound(KnownAngleDesignOf(config, gyroscope), config.seed);
  } catch (const sim::LogOptionsError& e) {
    ThrowAtStudyKey(e, "study '" + config.name + "'");
  }
}

// The bound of the twelve of a gyroscope from its own log (from_log()).
estimators::GyroParamMatrix GyroscopeLogCovariance(const StudyConfig& config,
                                                   const SensorStudyConfig& gyroscope) {
  return gyroscope.integration ? IntegrationCovariance(config, gyroscope)
                               : KnownAngleCovariance(config, gyroscope);
}

}  // namespace

std::string UnobservableNames(const estimators::Crlb& bound) {
  std::ostringstream names;
  for (int j = 0; j < estimators::kNumParams; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (bound.estimated[k] && !bound.observable[k]) {
      names << (names.tellp() > 0 ? " " : "") << estimators::ParamName(j);
    }
  }
  return names.str();
}

std::vector<SensorSetup> MakeSensorSetups(const StudyConfig& config) {
  std::vector<SensorSetup> setups;
  for (const SensorStudyConfig& s : config.sensors) {
    sim::GeneratorOptions g;
    g.sensor = s.kind;
    g.truth = {s.truth, PerSampleNoise(s, config.sample_rate_hz)};
    g.positions = config.positions;
    g.rig = s.rig;
    g.reference = s.reference;
    g.samples_per_position = config.samples_per_position;
    g.sample_rate_hz = config.sample_rate_hz;
    g.transition_s = config.transition_s;
    g.mode = config.noise_generation;
    std::shared_ptr<const estimators::PositionCovariance> full_weight;
    if (s.weighting == Weighting::kFull) {
      full_weight = std::make_shared<const estimators::PositionCovariance>(
          SensorMeanCovariance(config, s));
    }
    std::shared_ptr<const IntegrationDesign> integration;
    if (s.integration) {
      integration =
          std::make_shared<const IntegrationDesign>(IntegrationDesignOf(config, s));
    }
    std::shared_ptr<const KnownAngleDesign> known_angle;
    if (s.known_angle) {
      known_angle =
          std::make_shared<const KnownAngleDesign>(KnownAngleDesignOf(config, s));
    }
    setups.push_back({.generator = sim::Generator(g),
                      .method = s.method,
                      .K = std::abs(s.reference),
                      .full_weight = std::move(full_weight),
                      .integration = std::move(integration),
                      .known_angle = std::move(known_angle),
                      .frame_rotation_rad = s.frame_rotation_rad,
                      .population_sd = s.population_sd,
                      .spec = s.spec});
  }
  return setups;
}

// Every navigation section a study may have (config/) makes a plan a trial can run
// (engine/): the two layers do not see each other, so their limits meet here.
static_assert(kMaxNavigationDurations <= kMaxPlanDurations);

std::shared_ptr<const NavigationPlan> NavigationPlanOf(const StudyConfig& config) {
  if (!config.navigation) return nullptr;
  const NavigationSettings& n = *config.navigation;
  sim::NavigationScenario stationary;
  stationary.gravity_mps2 = std::abs(config.sensors.front().reference);
  sim::NavigationScenario moving = stationary;
  moving.speed_mps = n.speed_mps;
  moving.turn_rad = n.turn_rad;
  moving.turn_rate_radps = n.turn_rate_radps;
  moving.mount_roll_rad = n.mount_roll_rad;
  moving.mount_pitch_rad = n.mount_pitch_rad;
  sim::CheckNavigationScenario(moving);
  return std::make_shared<const NavigationPlan>(
      NavigationPlan{{"stationary", "moving"}, {stationary, moving}, n.durations_s});
}

estimators::Design SensorDesign(const StudyConfig& config,
                                const SensorStudyConfig& sensor) {
  const sim::PositionSet& positions = config.positions;
  const bool both = sensor.rig.both_directions;
  estimators::Design design{sim::NominalDirections(positions, sensor.reference, both),
                            std::abs(sensor.reference),
                            PerSampleNoise(sensor, config.sample_rate_hz).white_sigma,
                            config.samples_per_position};
  // A mount's count is that of both its visits, as the generator takes them.
  if (!positions.samples.empty()) {
    design.samples = sim::VisitSampleCounts(positions, config.samples_per_position, both);
  }
  return design;
}

estimators::Crlb SensorCrlb(const StudyConfig& config, const SensorStudyConfig& sensor) {
  if (!sensor.from_log()) {
    return estimators::ComputeCrlb(sensor.method, sensor.truth,
                                   SensorDesign(config, sensor));
  }
  constexpr int n = estimators::kNumParams;
  estimators::Crlb crlb;
  crlb.covariance = GyroscopeLogCovariance(config, sensor).topLeftCorner<n, n>();
  crlb.std = crlb.covariance.diagonal().cwiseSqrt();
  crlb.fisher = crlb.covariance.inverse();
  crlb.estimated.set();
  crlb.observable.set();
  crlb.rank = n;
  return crlb;
}

namespace {

// The population's truths the bound is averaged over: those of trials
// 0 .. kPopulationBoundDraws - 1 at the study's seed.
constexpr int kPopulationBoundDraws = 64;

// The bound's covariance averaged over the draws, its std the root of the mean
// variance: the RMS error an efficient estimator has over the population,
// E_xi[CRLB(xi)], the number an RMS over the population's trials is set against.
// Observability and rank are those of the population's mean.
void AverageOverDraws(estimators::Crlb& crlb, const estimators::ParamMatrix& sum) {
  crlb.covariance = sum / static_cast<double>(kPopulationBoundDraws);
  crlb.std = crlb.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
}

}  // namespace

SensorBounds SensorBoundsOf(const StudyConfig& config, const SensorStudyConfig& sensor) {
  if (sensor.drawn()) {
    SensorStudyConfig mean = sensor;
    mean.population_sd.setZero();
    SensorBounds bounds = SensorBoundsOf(config, mean);
    estimators::ParamMatrix white = estimators::ParamMatrix::Zero();
    estimators::ParamMatrix full = estimators::ParamMatrix::Zero();
    for (int q = 0; q < kPopulationBoundDraws; ++q) {
      SensorStudyConfig draw = mean;
      draw.truth = estimators::CalibrationModel(
          DrawTruth(sensor.truth.xi(), sensor.population_sd, sensor.kind, config.seed,
                    static_cast<std::uint64_t>(q)));
      const SensorBounds b = SensorBoundsOf(config, draw);
      white += b.white.covariance;
      full += b.full_noise.covariance;
    }
    AverageOverDraws(bounds.white, white);
    AverageOverDraws(bounds.full_noise, full);
    return bounds;
  }
  SensorBounds bounds{SensorCrlb(config, sensor), {}, std::nullopt};
  if (sensor.from_log()) {
    bounds.full_noise = bounds.white;  // the bound of white noise only
    bounds.frame_rotation_std =
        GyroscopeLogCovariance(config, sensor).diagonal().tail<3>().cwiseSqrt();
    return bounds;
  }
  if (!sim::CorrelatesPositions(sensor.noise)) {
    bounds.full_noise = bounds.white;
    return bounds;
  }
  estimators::Design design = SensorDesign(config, sensor);
  design.covariance = SensorMeanCovariance(config, sensor);
  bounds.full_noise = estimators::ComputeCrlb(sensor.method, sensor.truth, design);
  return bounds;
}

namespace {

// The bound's covariance and std replaced by SPM's covariance, when SPM has one
// (without every face the bound is unobservable already).
void TakeCovariance(estimators::Crlb& crlb,
                    const std::optional<estimators::ParamMatrix>& covariance) {
  if (!covariance) return;
  crlb.covariance = *covariance;
  crlb.std = covariance->diagonal().cwiseSqrt();
}

}  // namespace

SensorBounds SensorEstimatorBounds(const StudyConfig& config,
                                   const SensorStudyConfig& sensor) {
  SensorBounds bounds = SensorBoundsOf(config, sensor);
  if (sensor.method != estimators::Method::kSixPosition) return bounds;
  // Linear in the means with weights that do not depend on the truth: the same for
  // every sensor of a population.
  estimators::Design design = SensorDesign(config, sensor);
  TakeCovariance(bounds.white, estimators::SixPositionCovariance(design));
  if (sim::CorrelatesPositions(sensor.noise)) {
    design.covariance = SensorMeanCovariance(config, sensor);
  }
  TakeCovariance(bounds.full_noise, estimators::SixPositionCovariance(design));
  return bounds;
}

CriteriaRow BuildCriteriaRow(const StudyConfig& config, const SensorStudyConfig& sensor,
                             std::string position_set) {
  const estimators::Design design = SensorDesign(config, sensor);
  return {std::move(position_set),
          design.directions.size(),
          config.samples_per_position,
          SensorName(sensor.kind),
          MethodLabelOf(sensor),
          sensor.from_log()
              ? estimators::ScoreBound(SensorCrlb(config, sensor), design.K)
              : estimators::ScoreDesign(sensor.method, sensor.truth, design)};
}

void RequireNoMountingRotation(const StudyConfig& config) {
  for (const SensorStudyConfig& s : config.sensors) {
    if (s.mounting_rotation_rad.isZero(0.0)) continue;
    throw ConfigError(
        "accelerometer.mounting_rotation_deg: only simulate-log's logs carry it "
        "(calibrate --method mspm --mounting-rotation estimate fits them); the "
        "positions' generator of run and crlb does not turn the known directions by "
        "it: set it to [0, 0, 0] here");
  }
}

}  // namespace mpcal::experiments
