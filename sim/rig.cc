// SPDX-License-Identifier: BSD-3-Clause
#include "sim/rig.h"

#include <Eigen/Geometry>  // cross
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "estimators/base/number_text.h"
#include "estimators/model/unit_vector.h"

namespace mpcal::sim {
namespace {

[[noreturn]] void Reject(const std::string& field, double value, const char* constraint) {
  throw std::invalid_argument("GeneratorOptions.rig." + field + " = " +
                              NumberText(value) + ": " + constraint);
}

void Validate(const RigErrors& e, SensorKind sensor, double reference,
              double sample_rate_hz) {
  if (!std::isfinite(e.pose_sigma_rad) || e.pose_sigma_rad < 0.0) {
    Reject("pose_sigma_rad", e.pose_sigma_rad, "must be finite and >= 0");
  }
  if (!std::isfinite(e.rate_error) || e.rate_error <= -1.0) {
    Reject("rate_error", e.rate_error, "must be finite and > -1");
  }
  if (!std::isfinite(e.rate_jitter_sigma) || e.rate_jitter_sigma < 0.0) {
    Reject("rate_jitter_sigma", e.rate_jitter_sigma, "must be finite and >= 0");
  }
  if (e.latitude_rad && !(std::abs(*e.latitude_rad) <= 0.5 * std::numbers::pi)) {
    Reject("latitude_rad", *e.latitude_rad, "must be in [-pi/2, pi/2]");
  }
  const bool turntable = e.both_directions || e.rate_error != 0.0 ||
                         e.rate_jitter_sigma > 0.0 || e.latitude_rad.has_value();
  if (turntable && sensor != SensorKind::kGyroscope) {
    throw std::invalid_argument(
        "GeneratorOptions.rig: both_directions, rate_error, rate_jitter_sigma and "
        "latitude_rad describe a turntable: they are for the gyroscope only");
  }
  if (!e.latitude_rad) return;
  if (!(sample_rate_hz > 0.0)) {
    Reject("latitude_rad", *e.latitude_rad,
           "needs sample_rate_hz > 0 (the horizontal Earth rate turns between samples)");
  }
  if (!(std::abs(reference) / sample_rate_hz < std::numbers::pi)) {
    Reject("latitude_rad", *e.latitude_rad,
           "needs |reference| / sample_rate_hz < pi (less than half a turn per sample)");
  }
}

// Below this angle the series of sin and cos below are exact to rounding: their
// first omitted terms, a^6 / 5040 and a^6 / 40320 relative, are < 2e-16 at 1e-2
// (a pose error of 1 mrad is far inside), and a libm call per position cost more
// than the rest of a rig trial.
constexpr double kSeriesAngle = 1e-2;

// sin(a) / a and (1 - cos a) / a^2.
struct RodriguesFactors {
  double sinc;
  double versine;
};
RodriguesFactors FactorsOf(double angle) {
  if (angle < kSeriesAngle) {
    const double a2 = angle * angle;
    return {1.0 - a2 / 6.0 * (1.0 - a2 / 20.0), 0.5 - a2 / 24.0 * (1.0 - a2 / 30.0)};
  }
  return {std::sin(angle) / angle, (1.0 - std::cos(angle)) / (angle * angle)};
}

}  // namespace

Eigen::Vector3d RotateBy(const Eigen::Vector3d& phi, const Eigen::Vector3d& u) {
  const double angle = phi.norm();
  if (angle == 0.0) return u;
  const RodriguesFactors f = FactorsOf(angle);
  const double c = 1.0 - f.versine * angle * angle;
  // Rodrigues, with k = phi / angle: c u + sin(angle) k x u + (1 - c)(k.u) k
  return c * u + f.sinc * phi.cross(u) + (f.versine * phi.dot(u)) * phi;
}

std::vector<Eigen::Vector3d> NominalDirections(const PositionSet& mounts,
                                               double reference, bool both_directions) {
  const double nominal_sign = reference < 0.0 ? -1.0 : 1.0;
  std::vector<Eigen::Vector3d> nominal;
  for (const Eigen::Vector3d& u : mounts.directions) {
    nominal.push_back(nominal_sign * u);
    if (both_directions) nominal.push_back(-nominal_sign * u);
  }
  return nominal;
}

std::vector<int> VisitSampleCounts(const PositionSet& mounts, int samples_per_position,
                                   bool both_directions) {
  std::vector<int> counts;
  for (std::size_t k = 0; k < mounts.directions.size(); ++k) {
    const int n = mounts.samples.empty() ? samples_per_position : mounts.samples[k];
    counts.push_back(n);
    if (both_directions) counts.push_back(n);
  }
  return counts;
}

double DirichletMean(double step_rad, int samples) {
  const double half = 0.5 * step_rad;
  // sin(half) by its series below kSeriesAngle (a turntable step per sample is
  // ~1e-3 rad): half * sinc(half), sinc as in FactorsOf.
  const double sin_half = std::abs(half) < kSeriesAngle
                              ? half * FactorsOf(std::abs(half)).sinc
                              : std::sin(half);
  const double denominator = samples * sin_half;
  // D a multiple 2 pi m of a turn (m = 0: no turning): every sample at one phase,
  // rho = cos((n - 1) pi m) = +-1.
  if (denominator == 0.0) return std::cos((samples - 1) * half);
  return std::sin(samples * half) / denominator;  // (Dirichlet)
}

Rig::Rig(const PositionSet& mounts, SensorKind sensor, double reference, RigErrors errors,
         int samples_per_position, double sample_rate_hz)
    : mounts_(mounts.directions),
      sensor_(sensor),
      reference_(reference),
      errors_(std::move(errors)),
      visit_samples_(
          VisitSampleCounts(mounts, samples_per_position, errors_.both_directions)),
      sample_rate_hz_(sample_rate_hz) {
  Validate(errors_, sensor_, reference_, sample_rate_hz_);
  nominal_ = NominalDirections(mounts, reference_, errors_.both_directions);
  equal_samples_ = std::adjacent_find(visit_samples_.begin(), visit_samples_.end(),
                                      std::not_equal_to<>()) == visit_samples_.end();
  for (std::size_t k = 0; k < mounts_.size(); ++k) {
    visits_.push_back({static_cast<int>(k), 1.0});
    if (errors_.both_directions) visits_.push_back({static_cast<int>(k), -1.0});
  }
  random_ = errors_.pose_sigma_rad > 0.0 || errors_.rate_jitter_sigma > 0.0 ||
            errors_.latitude_rad.has_value();
}

void Rig::DrawMountDirections(const RandomKey& key, RigWorkspace& workspace) const {
  workspace.mount_directions.assign(mounts_.begin(), mounts_.end());
  const double sigma = errors_.pose_sigma_rad;
  if (!(sigma > 0.0)) return;
  workspace.normals.resize(3 * mounts_.size());
  FastNormals(key,
              StreamId{0, static_cast<std::uint32_t>(sensor_), StreamTag::kPoseError}, 0,
              workspace.normals);
  for (std::size_t k = 0; k < mounts_.size(); ++k) {
    const Eigen::Vector3d phi =
        sigma * Eigen::Vector3d(workspace.normals[3 * k], workspace.normals[3 * k + 1],
                                workspace.normals[3 * k + 2]);
    workspace.mount_directions[k] = RotateBy(phi, mounts_[k]);
  }
}

void Rig::DrawRates(const RandomKey& key, RigWorkspace& workspace) const {
  const std::size_t n = visits_.size();
  workspace.rates.resize(n);
  const double sigma = errors_.rate_jitter_sigma;
  if (sigma > 0.0) {
    workspace.normals.resize(n);
    FastNormals(
        key, StreamId{0, static_cast<std::uint32_t>(sensor_), StreamTag::kTurntableRate},
        0, workspace.normals);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double jitter = sigma > 0.0 ? sigma * workspace.normals[i] : 0.0;
    workspace.rates[i] =
        visits_[i].sense * reference_ * (1.0 + errors_.rate_error + jitter);
  }
}

void Rig::AddEarthRate(const RandomKey& key, std::span<Eigen::Vector3d> out,
                       RigWorkspace& workspace) const {
  const double lat = *errors_.latitude_rad;
  const double axial = kEarthRateRadPerS * std::sin(lat);
  const double horizontal = kEarthRateRadPerS * std::cos(lat);
  workspace.normals.resize(2 * visits_.size());
  FastNormals(key,
              StreamId{0, static_cast<std::uint32_t>(sensor_), StreamTag::kEarthHeading},
              0, workspace.normals);
  // rho is even in the rate: one value for every visit unless the rate scatters or
  // the visits have different sample counts.
  const bool one_rho = !(errors_.rate_jitter_sigma > 0.0) && equal_samples_;
  const double fixed_rho = one_rho
                               ? DirichletMean(workspace.rates.front() / sample_rate_hz_,
                                               visit_samples_.front())
                               : 0.0;
  for (std::size_t i = 0; i < visits_.size(); ++i) {
    const Eigen::Vector3d& v =
        workspace.mount_directions[static_cast<std::size_t>(visits_[i].mount)];
    // The direction of a Box-Muller pair is its uniform angle. The fast transform's
    // u rounds to 1 with probability ~3e-8, giving the pair (0, 0); that visit then
    // takes the heading e1 (a bias far below anything a study resolves).
    const Eigen::Vector2d z(workspace.normals[2 * i], workspace.normals[2 * i + 1]);
    const Eigen::Vector2d heading =
        z.squaredNorm() > 0.0 ? z.normalized() : Eigen::Vector2d::UnitX();
    const double rho =
        one_rho ? fixed_rho
                : DirichletMean(workspace.rates[i] / sample_rate_hz_, visit_samples_[i]);
    out[i] +=
        axial * v + horizontal * rho * (estimators::PerpendicularBasis(v) * heading);
  }
}

void Rig::TrueInputs(const RandomKey& key, std::span<Eigen::Vector3d> out,
                     RigWorkspace& workspace) const {
  if (out.size() != visits_.size()) {
    throw std::invalid_argument("Rig::TrueInputs: out has " + std::to_string(out.size()) +
                                " elements, expected " + std::to_string(visits_.size()) +
                                " (one per visit)");
  }
  DrawMountDirections(key, workspace);
  if (sensor_ == SensorKind::kAccelerometer) {
    for (std::size_t i = 0; i < visits_.size(); ++i) {
      out[i] = reference_ *
               workspace.mount_directions[static_cast<std::size_t>(visits_[i].mount)];
    }
    return;
  }
  DrawRates(key, workspace);
  for (std::size_t i = 0; i < visits_.size(); ++i) {
    out[i] = workspace.rates[i] *
             workspace.mount_directions[static_cast<std::size_t>(visits_[i].mount)];
  }
  if (errors_.latitude_rad) AddEarthRate(key, out, workspace);
}

}  // namespace mpcal::sim
