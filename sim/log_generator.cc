// SPDX-License-Identifier: BSD-3-Clause
#include "sim/log_generator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include "estimators/base/number_text.h"
#include "estimators/gyro/gyro_frame_model.h"
#include "estimators/model/mounting_rotation.h"
#include "estimators/model/so3.h"
#include "estimators/model/unit_vector.h"
#include "sim/internal/position_checks.h"
#include "sim/noise_process.h"

namespace mpcal::sim {
namespace {

using estimators::RightJacobian;
using estimators::RotationExp;
using estimators::RotationLog;

constexpr double kMaxSamples = std::numeric_limits<int>::max();  // RawWindow's int
static_assert(kLogChunk == RawSampler::kChunk, "a piece is one read of every sampler");
constexpr double kMaxJitter = 0.45;
// 1 + a.b at or below this: a and b within 1.4e-3 rad of antipodal.
constexpr double kNearAntipodal = 1e-6;
// Motion variates per move (header): wobble 0..8, twist 9, antipodal axis 10, 11.
constexpr std::size_t kMoveVariates = 12;

[[noreturn]] void Reject(const std::string& field, const std::string& value,
                         const std::string& constraint) {
  throw LogOptionsError(field, value, constraint);
}

void CheckAtLeast(const std::string& field, double value, double low, bool strict) {
  const bool ok = std::isfinite(value) && (strict ? value > low : value >= low);
  if (!ok) {
    Reject(
        field, NumberText(value),
        std::string("must be finite and ") + (strict ? "> " : ">= ") + NumberText(low));
  }
}

void ValidateMotion(const LogMotion& motion) {
  CheckAtLeast("motion.initial_static_s", motion.initial_static_s, 0.0, false);
  CheckAtLeast("motion.motion_s", motion.motion_s, 0.0, true);
  CheckAtLeast("motion.handheld_rad", motion.handheld_rad, 0.0, false);
  CheckAtLeast("motion.twist_rad", motion.twist_rad, 0.0, false);
  const double j = motion.timestamp_jitter;
  if (!(j >= 0.0 && j <= kMaxJitter)) {
    Reject("motion.timestamp_jitter", NumberText(j),
           "must be in [0, 0.45] (sample periods): the samples stay in order and "
           "inside their phase");
  }
}

void ValidateTurntable(const LogOptions& options) {
  const std::optional<double>& rate = options.turntable_rate_radps;
  if (rate && (!std::isfinite(*rate) || *rate == 0.0)) {
    Reject("turntable_rate_radps", NumberText(*rate), "must be finite and non-zero");
  }
  if (options.both_directions && !rate) {
    Reject("both_directions", "true", "needs turntable_rate_radps");
  }
}

void ValidateMisfits(const LogMisfits& m) {
  if (m.latitude_rad && !(std::abs(*m.latitude_rad) <= std::numbers::pi / 2.0)) {
    Reject("misfits.latitude_rad", NumberText(*m.latitude_rad),
           "must be in [-pi/2, pi/2]");
  }
  if (!(std::abs(m.gyroscope_time_offset_s) <= 1.0)) {
    Reject("misfits.gyroscope_time_offset_s", NumberText(m.gyroscope_time_offset_s),
           "must be finite and in [-1, 1] s");
  }
  if (m.gyroscope_full_scale_radps) {
    CheckAtLeast("misfits.gyroscope_full_scale_radps", *m.gyroscope_full_scale_radps, 0.0,
                 true);
  }
}

// The Earth's rate in the world frame (x north, z up), zero without a latitude.
// R_m^T = exp([phi]x)^T, or none for phi = 0, so that an unmounted log's readings
// are Eq. (4)'s alone, bit for bit.
std::optional<Eigen::Matrix3d> FixtureToSensor(const Eigen::Vector3d& phi_rad) {
  if (phi_rad.isZero(0.0)) return std::nullopt;
  return estimators::MountingMatrix(phi_rad).transpose();
}

Eigen::Vector3d EarthRateWorld(const LogMisfits& m) {
  if (!m.latitude_rad) return Eigen::Vector3d::Zero();
  return kEarthRateRadPerS *
         Eigen::Vector3d(std::cos(*m.latitude_rad), 0.0, std::sin(*m.latitude_rad));
}

void ValidateTurns(const std::optional<LogTurns>& turns) {
  if (!turns) return;
  if (!std::isfinite(turns->angle_rad) || turns->angle_rad == 0.0) {
    Reject("known_angle_turns.angle_rad", NumberText(turns->angle_rad),
           "must be finite and non-zero");
  }
  CheckAtLeast("known_angle_turns.turn_s", turns->turn_s, 0.0, true);
}

void Validate(const LogOptions& options) {
  ValidatePositionSet(options.positions, "LogOptions");
  ValidateTurns(options.known_angle_turns);
  if (options.samples_per_position < 1) {
    Reject("samples_per_position", std::to_string(options.samples_per_position),
           "must be >= 1");
  }
  CheckAtLeast("sample_rate_hz", options.sample_rate_hz, 0.0, true);
  CheckAtLeast("gravity_mps2", options.gravity_mps2, 0.0, true);
  ValidateTurntable(options);
  ValidateMotion(options.motion);
  if (!options.gyroscope_rotation_rad.allFinite()) {
    Reject("gyroscope_rotation_rad", "not finite", "every component must be finite");
  }
  if (!options.mounting_rotation_rad.allFinite()) {
    Reject("mounting_rotation_rad", "not finite", "every component must be finite");
  }
  ValidateMisfits(options.misfits);
  ValidateNoiseModel(options.accelerometer.noise, options.sample_rate_hz, true,
                     "LogOptions.accelerometer.noise", "LogOptions.sample_rate_hz");
  ValidateNoiseModel(options.gyroscope.noise, options.sample_rate_hz, true,
                     "LogOptions.gyroscope.noise", "LogOptions.sample_rate_hz");
}

// round(seconds fs), at least `minimum`.
std::int64_t Samples(const std::string& field, double seconds, double fs,
                     std::int64_t minimum) {
  const double samples = seconds * fs;
  if (!(samples <= kMaxSamples)) {
    Reject(field, NumberText(seconds), "gives more than 2^31 - 1 samples");
  }
  const std::int64_t rounded = std::llround(samples);
  if (rounded < minimum) {
    Reject(field, NumberText(seconds),
           "must round to at least one sample (times sample_rate_hz " + NumberText(fs) +
               ")");
  }
  return rounded;
}

// The first position along each fixture axis (u = +-e_c), for the turns; throws
// naming the axis that has none.
std::array<int, 3> TurnPositions(const PositionSet& positions) {
  const std::vector<Eigen::Vector3d>& u = positions.directions;
  std::array<int, 3> at = {-1, -1, -1};
  for (int k = static_cast<int>(u.size()) - 1; k >= 0; --k) {
    for (int c = 0; c < 3; ++c) {
      if (std::abs(std::abs(u[k][c]) - 1.0) <= estimators::kUnitVectorTolerance)
        at[c] = k;
    }
  }
  for (int c = 0; c < 3; ++c) {
    if (at[c] < 0) {
      Reject("known_angle_turns", positions.name,
             std::string("needs a position along the fixture's ") + "xyz"[c] +
                 " axis (+-e_" + "xyz"[c] + ") for the known-angle turn about it");
    }
  }
  return at;
}

// Throws when L of the header's phase list exceeds kMaxSamples.
void CheckLogLength(const LogOptions& options, std::int64_t initial, std::int64_t motion,
                    std::int64_t turn) {
  const auto n = static_cast<double>(options.positions.directions.size());
  const auto dwell = static_cast<double>(options.samples_per_position);
  const auto rest = static_cast<double>(initial), move = static_cast<double>(motion);
  // In double: exact up to 2^53, and past 2^31 only the comparison matters.
  const double dwells = options.both_directions ? 2.0 * dwell + move : dwell;
  const double turns = options.known_angle_turns
                           ? (options.known_angle_turns->both_senses ? 6.0 : 3.0) *
                                 (static_cast<double>(turn) + dwell)
                           : 0.0;
  const double total = rest + n * dwells + (n - 1.0) * move + turns;
  if (!(total <= kMaxSamples)) {
    Reject("positions", NumberText(n) + " positions",
           "the log would have " + NumberText(total) + " samples, more than 2^31 - 1");
  }
}

// ---- Rotations -----------------------------------------------------------------

Eigen::Vector3d Up(const Eigen::Quaterniond& q) {
  return q.conjugate() * Eigen::Vector3d::UnitZ();  // up = q^-1 e_z
}

// The minimal rotation taking unit a to unit b: normalize(1 + a.b, a x b), for
// 1 + a.b > 0 (well conditioned above kNearAntipodal).
Eigen::Quaterniond MinimalRotation(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Quaterniond q;
  q.w() = 1.0 + a.dot(b);
  q.vec() = a.cross(b);
  return q.normalized();
}

// R(a -> b) of the header: the minimal rotation, or through m (unit, perpendicular
// to a) when a and b are near antipodal.
Eigen::Quaterniond RotationTaking(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& m) {
  if (1.0 + a.dot(b) > kNearAntipodal) return MinimalRotation(a, b);
  return MinimalRotation(m, b) * MinimalRotation(a, m);
}

// ---- Profiles of a move, in tau = (t - t_b) / D ------------------------------------

struct Profile {
  double value = 0.0;
  double rate = 0.0;  // d/dtau
};

Profile Smoothstep(double tau) {
  const double t3 = tau * tau * tau, rest = 1.0 - tau;
  return {t3 * tau * (35.0 + tau * (-84.0 + tau * (70.0 - 20.0 * tau))),  // (S7)
          140.0 * t3 * rest * rest * rest};
}

struct VectorProfile {
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();  // d/dtau
};

// phi(tau) of (WB) and its derivative, from the scaled coefficients:
// h_m = sin^4(pi m tau), h_m' = 2 pi m sin^2(pi m tau) sin(2 pi m tau).
VectorProfile Wobble(const std::array<Eigen::Vector3d, 3>& coefficients, double tau) {
  VectorProfile phi;
  for (int m = 1; m <= 3; ++m) {
    const double angle = std::numbers::pi * m * tau;
    const double sine = std::sin(angle), sine2 = sine * sine;
    phi.value += (sine2 * sine2) * coefficients[m - 1];
    phi.rate += (2.0 * std::numbers::pi * m * sine2 * std::sin(2.0 * angle)) *
                coefficients[m - 1];
  }
  return phi;
}

}  // namespace

LogOptionsError::LogOptionsError(std::string member, std::string value,
                                 std::string constraint)
    : std::invalid_argument("LogOptions." + member + " = " + value + ": " + constraint),
      member_(std::move(member)),
      value_(std::move(value)),
      constraint_(std::move(constraint)) {}

// ---- LogTrajectory ------------------------------------------------------------------

LogTrajectory::LogTrajectory(const LogOptions& options, std::uint64_t seed)
    : options_(options), key_(MakeRandomKey(seed, 0)) {
  Validate(options_);
  for (Eigen::Vector3d& u : options_.positions.directions) u.normalize();
  const double fs = options_.sample_rate_hz;
  const std::int64_t initial =
      Samples("motion.initial_static_s", options_.motion.initial_static_s, fs, 0);
  motion_samples_ = Samples("motion.motion_s", options_.motion.motion_s, fs, 1);
  const std::optional<LogTurns>& turns = options_.known_angle_turns;
  if (turns) turn_samples_ = Samples("known_angle_turns.turn_s", turns->turn_s, fs, 1);
  CheckLogLength(options_, initial, motion_samples_, turn_samples_);
  const std::vector<Eigen::Vector3d>& u = options_.positions.directions;
  const std::array<int, 3> turn_at =
      turns ? TurnPositions(options_.positions) : std::array<int, 3>{-1, -1, -1};
  const auto dwell_and_turns = [&](int k, Eigen::Quaterniond at) {
    at = AddDwells(k, at);
    for (int c = 0; c < 3; ++c) {
      if (turn_at[c] == k) at = AddTurns(k, c, at);
    }
    return at;
  };
  const Eigen::Vector3d fixed_perpendicular = estimators::PerpendicularBasis(u[0]).col(0);
  Eigen::Quaterniond q =
      RotationTaking(u[0], Eigen::Vector3d::UnitZ(), fixed_perpendicular);
  q = AddPhase(Phase{.segment = {.kind = LogSegment::kStatic}}, initial, q);
  q = dwell_and_turns(0, q);
  for (int k = 1; k < static_cast<int>(u.size()); ++k) {
    q = dwell_and_turns(k, AddMove(k, q));
  }
}

Eigen::Quaterniond LogTrajectory::AddPhase(Phase phase, std::int64_t samples,
                                           const Eigen::Quaterniond& q) {
  if (samples == 0) return q;
  const double fs = options_.sample_rate_hz;
  phase.segment.begin = num_samples_;
  phase.segment.end = num_samples_ + samples;
  phase.begin_s = (static_cast<double>(num_samples_) - 0.5) / fs;
  phase.duration_s = static_cast<double>(samples) / fs;
  phase.start = q;
  num_samples_ += samples;
  LogSegment& segment = phase.segment;
  Eigen::Quaterniond end = q;
  if (segment.kind == LogSegment::kMoving) {
    end = q * RotationExp(phase.rotation);
  } else if (segment.kind == LogSegment::kTurn) {
    segment.up = Up(q);
    end = q * RotationExp(segment.turn_rad);
  } else {
    segment.up = Up(q);
    end = q * RotationExp((phase.duration_s * segment.rate_radps) * segment.up);
  }
  phases_.push_back(phase);
  return end;
}

// The dwell (or the two senses and the stop between them) at position k.
Eigen::Quaterniond LogTrajectory::AddDwells(int position, const Eigen::Quaterniond& q) {
  const std::int64_t n = options_.samples_per_position;
  if (!options_.turntable_rate_radps) {
    return AddPhase(Phase{.segment = {.kind = LogSegment::kStatic, .position = position}},
                    n, q);
  }
  const double w = *options_.turntable_rate_radps;
  const auto turning = [&](double rate) {
    return Phase{.segment = {.kind = LogSegment::kRotating,
                             .position = position,
                             .rate_radps = rate}};
  };
  Eigen::Quaterniond end = AddPhase(turning(w), n, q);
  if (!options_.both_directions) return end;
  end = AddPhase(Phase{.segment = {.kind = LogSegment::kStatic, .position = position}},
                 motion_samples_, end);
  return AddPhase(turning(-w), n, end);
}

Eigen::Quaterniond LogTrajectory::AddTurns(int position, int axis,
                                           const Eigen::Quaterniond& q) {
  const LogTurns& turns = *options_.known_angle_turns;
  const auto turn = [&](double angle) {
    return Phase{.segment = {.kind = LogSegment::kTurn,
                             .position = position,
                             .turn_rad = angle * Eigen::Vector3d::Unit(axis)}};
  };
  const Phase rest{.segment = {.kind = LogSegment::kStatic, .position = position}};
  const std::int64_t n = options_.samples_per_position;
  Eigen::Quaterniond end =
      AddPhase(rest, n, AddPhase(turn(turns.angle_rad), turn_samples_, q));
  if (!turns.both_senses) return end;
  return AddPhase(rest, n, AddPhase(turn(-turns.angle_rad), turn_samples_, end));
}

// The move into position k from the attitude q: Phi and the wobble's coefficients
// from the move's variates (header).
Eigen::Quaterniond LogTrajectory::AddMove(int position, const Eigen::Quaterniond& q) {
  std::array<double, kMoveVariates> z;
  PreciseNormals(
      key_, StreamId{static_cast<std::uint32_t>(position - 1), 0, StreamTag::kLogMotion},
      0, z);
  const Eigen::Vector3d a = options_.positions.directions[position];
  const Eigen::Vector3d m =
      (estimators::PerpendicularBasis(a) * Eigen::Vector2d(z[10], z[11])).normalized();
  const double psi = options_.motion.twist_rad * std::erf(z[9] / std::sqrt(2.0));
  const Eigen::Quaterniond rotation =
      RotationTaking(a, Up(q), m) * RotationExp(psi * a);  // R(u_k -> up) exp(psi u_k)
  Phase phase{.segment = {.kind = LogSegment::kMoving, .position = position},
              .rotation = RotationLog(rotation)};
  const double scale = options_.motion.handheld_rad / std::sqrt(3.0);  // (WB)
  for (int c = 0; c < 3; ++c) {
    phase.wobble[c] = scale * Eigen::Vector3d(z[3 * c], z[3 * c + 1], z[3 * c + 2]);
  }
  return AddPhase(phase, motion_samples_, q);
}

std::vector<LogSegment> LogTrajectory::segments() const {
  std::vector<LogSegment> segments;
  segments.reserve(phases_.size());
  for (const Phase& phase : phases_) segments.push_back(phase.segment);
  return segments;
}

LogState LogTrajectory::At(double t_s) const {
  const auto after =
      std::upper_bound(phases_.begin() + 1, phases_.end(), t_s,
                       [](double t, const Phase& phase) { return t < phase.begin_s; });
  const Phase& phase = *(after - 1);
  const LogSegment& segment = phase.segment;
  if (segment.kind == LogSegment::kMoving) return MovingState(phase, t_s);
  if (segment.kind == LogSegment::kTurn) return TurnState(phase, t_s);
  const double g = options_.gravity_mps2;
  const double angle = (t_s - phase.begin_s) * segment.rate_radps;
  return LogState{phase.start * RotationExp(angle * segment.up),
                  segment.rate_radps * segment.up, g * segment.up};
}

// q(t) = q_b exp(s Phi) exp(phi) and w_b by (RATE).
LogState LogTrajectory::MovingState(const Phase& phase, double t_s) const {
  const double d = phase.duration_s;
  const double tau = (t_s - phase.begin_s) / d;
  const Profile s = Smoothstep(tau);
  const VectorProfile phi = Wobble(phase.wobble, tau);
  const Eigen::Quaterniond wobble = RotationExp(phi.value);
  const Eigen::Quaterniond q =
      phase.start * RotationExp(s.value * phase.rotation) * wobble;
  const Eigen::Vector3d rate = wobble.conjugate() * ((s.rate / d) * phase.rotation) +
                               RightJacobian(phi.value) * (phi.rate / d);  // (RATE)
  return LogState{q, rate, options_.gravity_mps2 * Up(q)};
}

// q(t) = q_b exp(s theta e_c), w_b = s' / D theta e_c (header: turn).
LogState LogTrajectory::TurnState(const Phase& phase, double t_s) const {
  const double d = phase.duration_s;
  const Profile s = Smoothstep(std::clamp((t_s - phase.begin_s) / d, 0.0, 1.0));
  const Eigen::Vector3d& turn = phase.segment.turn_rad;
  return LogState{phase.start * RotationExp(s.value * turn), (s.rate / d) * turn,
                  options_.gravity_mps2 * phase.segment.up};
}

// ---- GenerateLog -------------------------------------------------------------------

namespace {

// t_k = (k + d_k) / fs, d_k = j erf(z_k / sqrt 2) (header), read in order.
class SampleClock {
 public:
  SampleClock(const LogOptions& options, const RandomKey& key, std::int64_t samples)
      : fs_(options.sample_rate_hz),
        jitter_(options.motion.timestamp_jitter),
        stream_(key, StreamId{0, 0, StreamTag::kLogTimestampJitter}, 0,
                jitter_ == 0.0 ? 0 : static_cast<std::uint64_t>(samples)) {}

  // The times of samples [first, first + t.size()), t.size() <= kLogChunk.
  void Next(std::int64_t first, std::span<double> t) {
    const std::span<const float> z =
        jitter_ == 0.0 ? std::span<const float>() : stream_.Next(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double d =
          z.empty() ? 0.0
                    : jitter_ * std::erf(static_cast<double>(z[i]) / std::sqrt(2.0));
      t[i] = (static_cast<double>(first) + static_cast<double>(i) + d) / fs_;
    }
  }

 private:
  double fs_, jitter_;
  VariateStream stream_;
};

bool AnyNoise(const NoiseModel& n) {
  return n.white_sigma != 0.0 || n.white_density_per_sqrt_hz != 0.0 ||
         n.bias_instability_sigma != 0.0 || n.random_walk_per_sqrt_s != 0.0 ||
         n.quantization_step != 0.0 || n.turn_on_sigma != 0.0;
}

// One sensor's noise over the log, its three axes in lockstep a piece at a time:
// reading = Q((reading + c) + y_k), the samples of one raw window of L samples per
// axis at position 0, as GenerateNoiseSeries makes them (axis a reads variates
// a L + k of each stream, as a window of that axis alone does). Holds references
// into itself: neither copied nor moved.
class SensorNoise {
 public:
  SensorNoise(const NoiseModel& model, double fs, const RandomKey& key, SensorKind sensor,
              std::int64_t samples)
      : on_(AnyNoise(model)),
        noise_(MakeSampleNoise(model, fs, 0.0, {})),  // no window laws
        turn_on_(TurnOnBias(model, key, sensor)),
        quantum_(model.quantization_step) {
    if (!on_) return;
    samplers_.reserve(3);
    for (int axis = 0; axis < 3; ++axis) {
      samplers_.emplace_back(noise_, key,
                             RawWindow{sensor, 0, static_cast<int>(samples), axis, axis});
    }
  }
  SensorNoise(const SensorNoise&) = delete;
  SensorNoise& operator=(const SensorNoise&) = delete;

  // Adds the noise of the next readings.size() <= kLogChunk samples.
  void Add(std::span<Eigen::Vector3d> readings) {
    if (!on_) return;
    const std::span<double> y = std::span(y_).first(readings.size());
    for (int axis = 0; axis < 3; ++axis) {
      samplers_[static_cast<std::size_t>(axis)].NextNoise(
          y, states_[static_cast<std::size_t>(axis)]);
      for (std::size_t i = 0; i < y.size(); ++i) {
        double& reading = readings[i][axis];
        reading = Quantize((reading + turn_on_[axis]) + y[i], quantum_);  // (Q)
      }
    }
  }

 private:
  bool on_;
  SampleNoise noise_;
  std::array<double, 3> turn_on_;
  double quantum_;
  std::vector<RawSampler> samplers_;  // one per axis; each refers to noise_
  std::array<AxisStates, 3> states_{};
  std::array<double, kLogChunk> y_{};
};

}  // namespace

// The noise and the clock of one log, drawn a piece at a time.
struct LogGenerator::Draws {
  Draws(const LogOptions& options, const RandomKey& key, const RandomKey& noise_key,
        std::int64_t samples)
      : clock(options, key, samples),
        accelerometer(options.accelerometer.noise, options.sample_rate_hz, noise_key,
                      SensorKind::kAccelerometer, samples),
        gyroscope(options.gyroscope.noise, options.sample_rate_hz, noise_key,
                  SensorKind::kGyroscope, samples) {}

  SampleClock clock;
  SensorNoise accelerometer, gyroscope;
};

LogGenerator::LogGenerator(const LogOptions& options, std::uint64_t seed,
                           std::uint64_t trial)
    : options_(options),
      trajectory_(options, seed),
      gyroscope_(options.gyroscope.model, options.gyroscope_rotation_rad),
      fixture_to_sensor_(FixtureToSensor(options.mounting_rotation_rad)),
      segments_(trajectory_.segments()),
      draws_(std::make_unique<Draws>(options, MakeRandomKey(seed, 0),
                                     MakeRandomKey(seed, trial),
                                     trajectory_.num_samples())),
      t_(kLogChunk),
      accelerometer_(kLogChunk),
      rate_(kLogChunk) {}

LogGenerator::~LogGenerator() = default;

std::optional<LogChunk> LogGenerator::Next() {
  const std::int64_t samples = trajectory_.num_samples();
  if (next_ >= samples) return std::nullopt;
  const auto n = static_cast<std::size_t>(
      std::min<std::int64_t>(static_cast<std::int64_t>(kLogChunk), samples - next_));
  const std::span<double> t = std::span(t_).first(n);
  const std::span<Eigen::Vector3d> accelerometer = std::span(accelerometer_).first(n);
  const std::span<Eigen::Vector3d> rate = std::span(rate_).first(n);
  draws_->clock.Next(next_, t);
  const LogMisfits& misfits = options_.misfits;
  const Eigen::Vector3d earth_w = EarthRateWorld(misfits);
  for (std::size_t k = 0; k < n; ++k) {
    const LogState state = trajectory_.At(t[k]);
    accelerometer[k] = options_.accelerometer.model.Forward(
        InSensorFrame(state.specific_force_mps2));  // (4), R_m^T
    const LogState gyro_state = trajectory_.At(t[k] + misfits.gyroscope_time_offset_s);
    const Eigen::Vector3d w =
        gyro_state.rate_radps + gyro_state.attitude.conjugate() * earth_w;
    rate[k] = gyroscope_.Forward(InSensorFrame(w));  // (4), R^T R_m^T
  }
  draws_->accelerometer.Add(accelerometer);
  draws_->gyroscope.Add(rate);
  if (misfits.gyroscope_full_scale_radps) {
    const double f = *misfits.gyroscope_full_scale_radps;
    for (Eigen::Vector3d& g : rate) g = g.cwiseMax(-f).cwiseMin(f);
  }
  const LogChunk chunk{next_, t, accelerometer, rate};
  next_ += static_cast<std::int64_t>(n);
  return chunk;
}

SyntheticLog GenerateLog(const LogOptions& options, std::uint64_t seed,
                         std::uint64_t trial) {
  LogGenerator generator(options, seed, trial);
  SyntheticLog log;
  const auto samples = static_cast<std::size_t>(generator.num_samples());
  log.t.reserve(samples);
  log.accelerometer.reserve(samples);
  log.gyroscope.reserve(samples);
  while (const std::optional<LogChunk> c = generator.Next()) {
    log.t.insert(log.t.end(), c->t.begin(), c->t.end());
    log.accelerometer.insert(log.accelerometer.end(), c->accelerometer.begin(),
                             c->accelerometer.end());
    log.gyroscope.insert(log.gyroscope.end(), c->gyroscope.begin(), c->gyroscope.end());
  }
  log.segments = generator.segments();
  return log;
}

namespace {

// A segment of `kind` over rows [begin, end) (none when empty).
void AddSegment(LogSegment::Kind kind, std::size_t begin, std::size_t end,
                std::vector<LogSegment>& segments) {
  if (begin == end) return;
  segments.push_back({.kind = kind,
                      .begin = static_cast<std::int64_t>(begin),
                      .end = static_cast<std::int64_t>(end)});
}

std::vector<LogSegment> MotionSegments(const RecordedMotion& motion) {
  std::vector<LogSegment> segments;
  std::size_t next = 0;
  for (const estimators::SampleRange& rest : motion.rests) {
    AddSegment(LogSegment::kMoving, next, rest.begin, segments);
    AddSegment(LogSegment::kStatic, rest.begin, rest.end, segments);
    next = rest.end;
  }
  AddSegment(LogSegment::kMoving, next, motion.t.size(), segments);
  return segments;
}

}  // namespace

SyntheticLog SimulateMotionReadings(const LogOptions& sensors,
                                    const RecordedMotion& motion, std::uint64_t seed,
                                    std::uint64_t trial) {
  ValidateNoiseModel(sensors.accelerometer.noise, sensors.sample_rate_hz, true,
                     "LogOptions.accelerometer.noise", "LogOptions.sample_rate_hz");
  ValidateNoiseModel(sensors.gyroscope.noise, sensors.sample_rate_hz, true,
                     "LogOptions.gyroscope.noise", "LogOptions.sample_rate_hz");
  const RandomKey key = MakeRandomKey(seed, trial);
  const auto samples = static_cast<std::int64_t>(motion.t.size());
  SensorNoise accelerometer_noise(sensors.accelerometer.noise, sensors.sample_rate_hz,
                                  key, SensorKind::kAccelerometer, samples);
  SensorNoise gyroscope_noise(sensors.gyroscope.noise, sensors.sample_rate_hz, key,
                              SensorKind::kGyroscope, samples);
  const estimators::GyroFrameModel gyroscope(sensors.gyroscope.model,
                                             sensors.gyroscope_rotation_rad);
  SyntheticLog log{.t = motion.t,
                   .accelerometer = std::vector<Eigen::Vector3d>(motion.t.size()),
                   .gyroscope = std::vector<Eigen::Vector3d>(motion.t.size()),
                   .segments = MotionSegments(motion)};
  for (std::size_t first = 0; first < motion.t.size(); first += kLogChunk) {
    const std::size_t n = std::min(kLogChunk, motion.t.size() - first);
    const std::span<Eigen::Vector3d> a = std::span(log.accelerometer).subspan(first, n);
    const std::span<Eigen::Vector3d> g = std::span(log.gyroscope).subspan(first, n);
    for (std::size_t k = 0; k < n; ++k) {
      a[k] = sensors.accelerometer.model.Forward(motion.specific_force_mps2[first + k]);
      g[k] = gyroscope.Forward(motion.rate_radps[first + k]);  // (4), R^T
    }
    accelerometer_noise.Add(a);
    gyroscope_noise.Add(g);
  }
  return log;
}

std::vector<estimators::SampleRange> RestRanges(const SyntheticLog& log) {
  std::vector<estimators::SampleRange> ranges;
  bool in_rest = false;
  for (const LogSegment& segment : log.segments) {
    const bool rest = segment.kind == LogSegment::kStatic;
    const auto begin = static_cast<std::size_t>(segment.begin);
    const auto end = static_cast<std::size_t>(segment.end);
    if (rest && in_rest) ranges.back().end = end;
    if (rest && !in_rest) ranges.push_back({begin, end});
    in_rest = rest;
  }
  return ranges;
}

}  // namespace mpcal::sim
