// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// One trial of a calibration as the samples a real logger records: both sensors at
// every sample, through the rests, the turntable dwells and the reorientations
// between them, with the truth of what happened when. The log calibration pipeline
// runs on it as on a real log, against a known answer.
//
// Physics. The sensor's attitude is a unit quaternion q(t), body to world, world z
// up. The sensor turns about its own origin and never translates, so the specific
// force is gravity's reaction alone and the rate is the body angular velocity:
//
//   f_b(t) = q(t)^-1 (0, 0, g) = g up(t),   up(t) = q(t)^-1 e_z        [m/s^2]
//   w_b(t) = vee(q(t)^-1 dq/dt (t)) (twice the vector part)             [rad/s]
//   readings  l_a = T(xi_a) f_b + b_a + noise,  l_g = T(xi_g) R^T w_b + b_g + noise
//             [Paper, Eq. (4)], R = exp([rho]x) the gyroscope's frame relative to
//             the accelerometer's (estimators/gyro/gyro_frame_model.h; rho = 0: R = I
//             exactly, the readings of Eq. (4) alone)
//   mounting  with a mounting rotation phi (the accelerometer's axes, and with them
//             the gyroscope's, held rotated in the fixture whose frame the poses
//             u_k are in; estimators/model/mounting_rotation.h, (M1)), both sensors
//             read the body's f_b and w_b turned into their frame first:
//             l_a = T(xi_a) R_m^T f_b + b_a,  l_g = T(xi_g) R^T R_m^T w_b + b_g,
//             R_m = exp([phi]x); phi = 0 (the default) turns nothing
//
// No rig error (sim/rig.h): the poses are exactly the positions' directions, up to
// rounding. Three misfits of a real IMU that a calibration may not model, each off
// by default (LogMisfits):
//   Earth rate   w_b += q(t)^-1 W_E (cos lat, 0, sin lat), world x north, z up,
//                W_E = 7.292115e-5 rad/s: at rest the gyro reads b + its projection
//   time offset  the gyro's sample k is the rate at t_k + dt (its stream late by -dt
//                against the accelerometer's): near a move, a rest sample of one
//                sensor sees motion
//   full scale   each gyro reading clipped to [-F, F] per axis after the noise, as an
//                ADC at its rails: the fast moves lose rate, and their rotation
//                with it.
//
// The log is a sequence of phases of whole samples, in order (u_k =
// positions.directions[k], n positions, N = samples_per_position, S =
// round(initial_static_s fs), M = round(motion_s fs)):
//
//   static   S samples at u_0 (omitted when S = 0)
//   for k = 0 .. n-1:
//     moving   M samples from u_{k-1} to u_k                      (k > 0 only)
//     dwell    N samples at u_k: static, or turning at w about u_k (turntable);
//              with both_directions: N at +w, a stop (M samples static), N at -w
//     turns    with known_angle_turns, at the first pose along each fixture axis c
//              (u_k = +-e_c, the axis vertical): after its dwell, a turn by theta
//              about e_c (U = round(turn_s fs) samples), then N samples static; with
//              both_senses a turn by -theta and N static more [Ferraris1995]
//
// Phase [b, e) of samples spans the times [(b - 1/2)/fs, (e - 1/2)/fs), so that a
// sample's jittered time t_k = (k + d_k)/fs, |d_k| < j <= 0.45, stays inside its
// own phase: a static sample never sees motion. (t_0 may be negative, by up to
// 0.45/fs.) A motion lasts M/fs: motion_s rounded to whole samples.
//
//   static     q(t) = q_b                        w_b = 0
//   turn       q(t) = q_b exp(s(tau) theta e_c), tau = (t - t_b) / D, D = U / fs,
//              s of (S7) below: w_b = theta s'(tau) / D e_c, f_b = g u_k (e_c is
//              vertical), and int w_b dt = theta e_c over the turn: the rate is 0
//              with its first two derivatives at both ends, at rest
//   turning    q(t) = q_b exp((t - t_b) w u_k)   w_b = w u_k, f_b = g u_k: the table
//              axis is vertical, so gravity stays put in the body frame. The table
//              starts and stops between two samples (its rate is a step; the ramp of
//              a real table belongs to no dwell and is not modelled).
//   moving     q(t) = q_b exp(s(tau) Phi) exp(phi(tau)),  tau = (t - t_b) / D,
//              D = M / fs, with
//     s(tau)   = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7: s(0) = 0, s(1) = 1,
//                s' = s'' = s''' = 0 at both ends                            (S7)
//     exp(Phi) = R(u_k -> u_{k-1}) exp(psi u_k): the rotation that carries up from
//                u_{k-1} to u_k (up = q^-1 e_z turns by the inverse of the body's
//                rotation) after a twist psi about the new up, which the gyro sees
//                and gravity does not; Phi = its rotation vector, |Phi| <= pi.
//                R(a -> b) is the minimal rotation taking a to b, except when
//                1 + a.b <= 1e-6 (within 1.4e-3 rad of antipodal, where its axis
//                a x b is ill-conditioned): then the 90-degree rotation a -> m
//                followed by the minimal m -> b, m a random unit vector
//                perpendicular to a (exactly antipodal: a half turn about a random
//                axis perpendicular to u_k).
//     psi      = twist_rad erf(z_9 / sqrt 2): uniform on (-twist, twist)
//     phi(tau) = (handheld_rad / sqrt 3) sum_{m=1}^{3} c_m h_m(tau),
//                h_m(tau) = sin^4(pi m tau),  c_m ~ N(0, I_3): a smooth random
//                rotation vector, zero with three zero derivatives at both ends;
//                each component's standard deviation is <= handheld_rad at every
//                instant.                                                  (WB)
//     w_b      = exp(phi)^-1 Phi s'(tau) / D + J_r(phi) phi'(tau) / D,       (RATE)
//                J_r(phi) = I - (1 - cos a)/a^2 [phi]x + (a - sin a)/a^3 [phi]x^2,
//                a = |phi| (the right Jacobian of SO(3): d/dt exp(phi) =
//                exp(phi) [J_r phi']x). Closed form, so integrating the gyro over a
//                move recovers exp(Phi) to the integrator's truncation error; and
//                the rate and its first two derivatives are continuous where a
//                move meets a rest, so an integrator of order 4 that steps across
//                the boundary keeps its order (one that steps across a table's
//                start or stop does not: the rate steps there).
//   The attitude starts at q = the minimal rotation taking u_0 to e_z (a fixed
//   perpendicular axis when u_0 = -e_z) and is continuous: each phase starts where
//   the last one ended.
//
// Noise. Per sensor, the NoiseModel's processes run through the whole log, motion
// included, as one raw-mode window of L samples per axis: exactly the samples of
// GenerateNoiseSeries (sim/noise_process.h) of length L, noise_k added to the true
// reading, reading = Q((T x_k + b + c) + y_k). A NoiseModel with every member 0
// draws nothing. Readings are in SI units (m/s^2, rad/s); the conversion to counts
// is the caller's.
//
// Randomness (normal.h), key (seed, trial 0), and for the noise (seed, trial): a
// study's trials share the motion and the sample times (one design) and draw their
// own noise; trial 0 is the log of `mpcal simulate-log`. Every variate has a fixed number
// in its stream, so turning a feature on or off changes no other bits; the noise and the
// jitter draw nothing when off, the motion always draws its 12 per move:
//   noise    the streams of sim/generator.h's raw mode at position 0 with N = L:
//            kWhiteRaw, kBiasInstabilityRaw, kRandomWalkRaw (axis * L + k), and
//            kTurnOnBias, of each sensor (sensor word = SensorKind);
//   jitter   d_k = timestamp_jitter erf(z_k / sqrt 2), z_k = FastNormals variate k
//            of stream (0, 0, kLogTimestampJitter): uniform on (-j, j) (to the
//            fast transform's 1.5e-7);
//   motion   move i (i = 0 for the move into u_1): PreciseNormals variates of stream
//            (i, 0, kLogMotion): 3 (m - 1) + axis the wobble's c_m[axis], 9 the
//            twist's z_9, 10 and 11 the coordinates (normalised) of m in
//            estimators::PerpendicularBasis(u_{k}) for a near-antipodal move.
//            They do not depend on fs: the same seed at another rate is the same
//            path sampled more finely.
// Memory: the output, and O(positions) for the phases (GenerateLogInChunks: a piece
// of the output).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimators/base/units.h"
#include "estimators/gyro/gyro_frame_model.h"
#include "estimators/gyro/integration_data.h"
#include "sim/normal.h"
#include "sim/position_set.h"
#include "sim/recorded_motion.h"
#include "sim/sensor_truth.h"

namespace mpcal::sim {

struct LogMotion {
  double initial_static_s = 40.0;  // rest at the first position before anything moves
  double motion_s = 2.0;      // each reorientation, and the stop between two senses, > 0
  double handheld_rad = 0.0;  // wobble amplitude (WB), >= 0; 0: the geodesic alone
  double twist_rad = 0.0;     // bound of the twist about the new up, >= 0
  double timestamp_jitter = 0.0;  // j in [0, 0.45]: t_k = (k + U(-j, j)) / fs
};

struct LogMisfits {
  std::optional<double> latitude_rad;    // the Earth's rate at this latitude, |.| <= pi/2
  double gyroscope_time_offset_s = 0.0;  // dt, finite, |dt| <= 1 s
  std::optional<double> gyroscope_full_scale_radps;  // F, finite and > 0
};

// Turns of known angle about the fixture's axes (header: turns).
struct LogTurns {
  double angle_rad = 2.0 * std::numbers::pi;  // theta, finite and non-zero
  double turn_s = 4.0;                        // D of each turn, > 0
  bool both_senses = false;                   // a turn back by -theta after each
};

struct LogOptions {
  SensorTruth accelerometer, gyroscope;        // both are always logged
  double gravity_mps2 = kStandardGravityMps2;  // g, finite and > 0
  PositionSet positions;                       // the poses u_k, in order (unit vectors)
  int samples_per_position = 0;                // N >= 1
  double sample_rate_hz = 0.0;                 // fs, finite and > 0
  // Turntable log (MMPM): every dwell turns at this signed rate w [rad/s] (finite,
  // non-zero) about u_k, the table axis; with both_directions (needs the rate) each
  // dwell at +w is followed by a stop and one at -w. Absent: every dwell is at rest
  // (a multi-position log for MPM, MSPM, SPM, and the gyro's rotations between
  // poses for the integration method).
  std::optional<double> turntable_rate_radps;
  bool both_directions = false;
  LogMotion motion;
  // A six-face session's turns (header); the positions need one along each axis.
  std::optional<LogTurns> known_angle_turns;
  // rho [rad] of the gyroscope's readings above (finite).
  Eigen::Vector3d gyroscope_rotation_rad = Eigen::Vector3d::Zero();
  // phi [rad] of the mounting above (finite).
  Eigen::Vector3d mounting_rotation_rad = Eigen::Vector3d::Zero();
  LogMisfits misfits;
};

struct LogSegment {
  enum Kind { kStatic, kRotating, kMoving, kTurn };
  Kind kind = kStatic;
  std::int64_t begin = 0, end = 0;  // sample indices [begin, end)
  // The index in positions of the dwell's pose; of the destination for a move.
  int position = 0;
  // up = q^-1 e_z of a static or rotating segment, as simulated (u_k to rounding);
  // zero for a move.
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  double rate_radps = 0.0;  // the table's signed rate of a rotating segment, else 0
  // theta e_c of a turn [rad] in the fixture's frame, else 0.
  Eigen::Vector3d turn_rad = Eigen::Vector3d::Zero();
};

struct SyntheticLog {
  std::vector<double> t;                       // sample times [s], strictly increasing
  std::vector<Eigen::Vector3d> accelerometer;  // [m/s^2] T_a f_b + b_a + noise
  std::vector<Eigen::Vector3d> gyroscope;      // [rad/s] T_g w_b + b_g + noise
  std::vector<LogSegment> segments;            // cover [0, L) in order
};

// What LogTrajectory throws for a member of LogOptions out of its range: the member
// ("motion.motion_s"), its value as text and the constraint, so that a caller can
// name the setting the member came from; what() is "LogOptions.<member> = <value>:
// <constraint>".
class LogOptionsError : public std::invalid_argument {
 public:
  LogOptionsError(std::string member, std::string value, std::string constraint);
  const std::string& member() const { return member_; }
  const std::string& value() const { return value_; }
  const std::string& constraint() const { return constraint_; }

 private:
  std::string member_, value_, constraint_;
};

// The truth at one instant.
struct LogState {
  Eigen::Quaterniond attitude;          // q(t), body to world
  Eigen::Vector3d rate_radps;           // w_b(t)                               (RATE)
  Eigen::Vector3d specific_force_mps2;  // f_b(t) = g up(t)
};

// The true motion of one log, at any time: what GenerateLog samples (all but the
// sample times and the noise).
class LogTrajectory {
 public:
  // Throws LogOptionsError naming the member: samples_per_position < 1,
  // sample_rate_hz or gravity_mps2 not finite and > 0, turntable_rate_radps not
  // finite or 0, both_directions without a turntable rate, a motion member out of
  // its range (motion_s also when it rounds to 0 samples), more than 2^31 - 1
  // samples (member positions), a gyroscope_rotation_rad or mounting_rotation_rad
  // not finite, a misfit out
  // of its range (misfits.latitude_rad, ...). Throws
  // std::invalid_argument for positions empty or not unit vectors, what
  // ValidateNoiseModel (raw mode) rejects in either sensor's noise, and a seed that
  // does not fit in 32 bits.
  LogTrajectory(const LogOptions& options, std::uint64_t seed);

  std::int64_t num_samples() const { return num_samples_; }  // L
  std::vector<LogSegment> segments() const;
  // The state at t [s]; outside the log's span [-1/(2 fs), (L - 1/2)/fs) that of the
  // first or last phase, continued (both are dwells).
  LogState At(double t_s) const;

 private:
  struct Phase {
    LogSegment segment;
    double begin_s = 0.0;     // t_b = (begin - 1/2) / fs
    double duration_s = 0.0;  // D = (end - begin) / fs
    Eigen::Quaterniond start = Eigen::Quaterniond::Identity();  // q(t_b)
    Eigen::Vector3d rotation = Eigen::Vector3d::Zero();         // Phi of a move
    std::array<Eigen::Vector3d, 3> wobble{};  // (alpha / sqrt 3) c_m of a move (WB)
  };

  // Appends a phase of `samples` samples (none when 0) that starts at q; returns
  // the attitude where it ends.
  Eigen::Quaterniond AddPhase(Phase phase, std::int64_t samples,
                              const Eigen::Quaterniond& q);
  Eigen::Quaterniond AddDwells(int position, const Eigen::Quaterniond& q);
  Eigen::Quaterniond AddMove(int position, const Eigen::Quaterniond& q);
  // The turns about axis c at position k (header: turns).
  Eigen::Quaterniond AddTurns(int position, int axis, const Eigen::Quaterniond& q);
  LogState MovingState(const Phase& phase, double t_s) const;
  LogState TurnState(const Phase& phase, double t_s) const;

  LogOptions options_;
  RandomKey key_;
  std::int64_t motion_samples_;    // M
  std::int64_t turn_samples_ = 0;  // U
  std::int64_t num_samples_ = 0;
  std::vector<Phase> phases_;
};

// The samples of one log: t, both sensors' readings at t_k, and the segments; the
// noise of `trial` (header). Throws what LogTrajectory throws (which includes a
// gyroscope_rotation_rad or mounting_rotation_rad that is not finite), and for a
// trial beyond 32 bits.
SyntheticLog GenerateLog(const LogOptions& options, std::uint64_t seed,
                         std::uint64_t trial = 0);

// GenerateLog's samples in pieces, for a log too long to hold: samples
// [first, first + t.size()), t.size() <= kLogChunk.
inline constexpr std::size_t kLogChunk = 2048;  // RawSampler::kChunk
struct LogChunk {
  std::int64_t first = 0;
  std::span<const double> t;
  std::span<const Eigen::Vector3d> accelerometer, gyroscope;
};

// The samples GenerateLog returns, the same bits, a piece at a time in order.
// Memory: O(kLogChunk + positions), whatever the log's length. The constructor
// throws what GenerateLog throws.
class LogGenerator {
 public:
  LogGenerator(const LogOptions& options, std::uint64_t seed, std::uint64_t trial = 0);
  ~LogGenerator();
  LogGenerator(const LogGenerator&) = delete;
  LogGenerator& operator=(const LogGenerator&) = delete;

  std::int64_t num_samples() const { return trajectory_.num_samples(); }  // L
  const std::vector<LogSegment>& segments() const { return segments_; }
  // The next piece (valid until the next call), or none after the last.
  std::optional<LogChunk> Next();

 private:
  struct Draws;  // the noise and the sample clock

  // A body-frame vector as the sensors' frame sees it, R_m^T v (mounting).
  Eigen::Vector3d InSensorFrame(const Eigen::Vector3d& v) const {
    return fixture_to_sensor_ ? Eigen::Vector3d(*fixture_to_sensor_ * v) : v;
  }

  LogOptions options_;
  LogTrajectory trajectory_;
  estimators::GyroFrameModel gyroscope_;
  // R_m^T of the mounting, fixture to sensor; none when phi = 0.
  std::optional<Eigen::Matrix3d> fixture_to_sensor_;
  std::vector<LogSegment> segments_;
  std::unique_ptr<Draws> draws_;
  std::int64_t next_ = 0;
  std::vector<double> t_;
  std::vector<Eigen::Vector3d> accelerometer_, rate_;
};

// Both sensors' readings on a recorded motion (recorded_motion.h) instead of the
// generated one: at the motion's own times t_k,
//   l_a = T(xi_a) f_k + b_a + noise,  l_g = T(xi_g) R^T w_k + b_g + noise   (4)
// (R of gyroscope_rotation_rad), the noise of `trial` as GenerateLog draws it for a
// log of the motion's length (header: noise; sample_rate_hz its discretisation);
// segments: one kStatic per rest, one kMoving for the rows between two rests (and
// before the first, after the last). Only the sensors, gyroscope_rotation_rad and
// sample_rate_hz of `sensors` are used: the rest of LogOptions makes the generated
// motion. Throws std::invalid_argument for a noise ValidateNoiseModel (raw)
// rejects, a gyroscope_rotation_rad not finite, or a seed or trial beyond 32 bits.
SyntheticLog SimulateMotionReadings(const LogOptions& sensors,
                                    const RecordedMotion& motion, std::uint64_t seed,
                                    std::uint64_t trial);

// The log's rests, one per pose: each run of consecutive static segments as one
// range of samples (the initial stretch and the first dwell are one), in order.
std::vector<estimators::SampleRange> RestRanges(const SyntheticLog& log);

}  // namespace mpcal::sim
