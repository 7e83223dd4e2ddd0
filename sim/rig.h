// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The calibration rig: how each position is really set up, against what the
// known-orientation methods (SPM, MSPM) assume. The norm methods (MPM, MMPM) never
// read a direction; only the magnitude of the input reaches them.
//
// A position set lists mounts: u_k, the nominal direction of the reference in the
// sensor frame (the reaction to gravity for an accelerometer; the turntable axis,
// vertical and pointing up, for a gyroscope). A mount is visited once or, for a
// turntable turning both ways, twice in a row: sense s = +1, then s = -1. Visit i of
// mount k, with v_k = R_k u_k the true direction and w_i = s_i w the table's
// nominal signed rate (w = GeneratorOptions::reference):
//
//   accelerometer  x_i = g v_k
//   gyroscope      x_i = w_i (1 + e + sigma_e z_i) v_k     the table's rate
//                      + W sin(lat) v_k                   Earth rate, axial
//                      + W cos(lat) rho_i h_i             Earth rate, horizontal
//   nominal        d_i = sign(s_i reference) u_k, the input's direction as the
//                  known-orientation methods assume it
//
// R_k = exp([phi_k]x), phi_k ~ N(0, sigma_p^2 I_3): a random small rotation, new for
//   every mount and trial (the angle between v_k and u_k has RMS sqrt(2) sigma_p);
//   both visits of a mount share it. Rodrigues' formula turns u_k.
// e, sigma_e: the table's systematic relative rate error and the scatter of each
//   visit's rate about it; z_i ~ N(0, 1).
// W = 7.292115e-5 rad/s (WGS 84), lat the site latitude. The axial component turns
//   with the table and the sensor, so the sensor sees it as a constant. The
//   horizontal one is fixed in the laboratory, so the sensor sees it turn at -w_i
//   about v_k; the mean of the N_i samples of visit i, taken 1/fs apart, is
//   W cos(lat) rho_i h_i, with h_i a unit vector perpendicular to v_k at a heading
//   uniform on the circle (the table's heading when the window starts) and the
//   Dirichlet kernel
//
//     rho_i = sin(N_i D / 2) / (N_i sin(D / 2)),   D = w_i (1 + e + sigma_e z_i) / fs
//
//   (rho = 1 as D -> 0; 0 when the window spans whole turns), N_i the count of the
//   visit's mount (PositionSet::samples, else samples_per_position; both visits of a
//   mount share it: VisitSampleCounts). Turning both ways cancels the axial
//   component in the pair: x_+ + x_- = 2 W sin(lat) v_k + the two horizontal means,
//   so |x_+| - |w| and |x_-| - |w| have opposite signs.
//
// Randomness (normal.h), FastNormals of the key (seed, trial), streams
// (0, sensor, tag): kPoseError variate 3 k + axis is phi_k[axis] / sigma_p;
// kTurntableRate variate i is z_i; kEarthHeading variates 2 i, 2 i + 1 are the
// coordinates of h_i (normalised) in the basis of estimators::PerpendicularBasis(v_k).
// (The fast transform's 1.5e-7 relative error is far below what any study resolves, and
// the precise one made the rig cost more than the solve.) An error that is off draws
// nothing.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "estimators/base/units.h"
#include "sim/normal.h"
#include "sim/position_set.h"
#include "sim/sensor_truth.h"

namespace mpcal::sim {

// Every member zero / off by default: the ideal rig that SPM and MSPM assume.
struct RigErrors {
  double pose_sigma_rad = 0.0;  // sigma_p >= 0
  // Turntable only (gyroscope):
  bool both_directions = false;    // visit every mount turning +w, then -w
  double rate_error = 0.0;         // e, relative, finite and > -1
  double rate_jitter_sigma = 0.0;  // sigma_e, relative, >= 0
  std::optional<double> latitude_rad =
      std::nullopt;  // in [-pi/2, pi/2]; none: no Earth rate

  bool operator==(const RigErrors&) const = default;
};

// exp([phi]x) u by Rodrigues' formula; u itself when phi = 0.
Eigen::Vector3d RotateBy(const Eigen::Vector3d& phi, const Eigen::Vector3d& u);

// d_i of every visit of `mounts` in the order visited: each mount once, or with
// both_directions twice in a row (s = +1, then -1).
std::vector<Eigen::Vector3d> NominalDirections(const PositionSet& mounts,
                                               double reference, bool both_directions);
// N_i of every visit in the same order: mounts.samples[k] for mount k, or
// samples_per_position for every mount when the set has no counts; with
// both_directions twice in a row (the two visits of a mount share its count). Reads
// the counts as given: the generator validates them.
std::vector<int> VisitSampleCounts(const PositionSet& mounts, int samples_per_position,
                                   bool both_directions);

// rho of (Dirichlet): the mean of cos(beta - k D) over k = 0 .. n-1 is
// rho cos(beta - (n - 1) D / 2); |rho| <= 1. Needs n >= 1.
double DirichletMean(double step_rad, int samples);

// Scratch memory of one thread for Rig::TrueInputs; reuse it across trials.
struct RigWorkspace {
  std::vector<float> normals;                     // the draws of one error
  std::vector<Eigen::Vector3d> mount_directions;  // v_k
  std::vector<double> rates;                      // w_i (1 + e + sigma_e z_i)
};

class Rig {
 public:
  // Throws std::invalid_argument naming the bad field: a rig error not finite or
  // out of range, a turntable error (both_directions, rate_error, rate_jitter_sigma,
  // latitude_rad) for an accelerometer, or with latitude_rad a sample rate not > 0 or
  // a table turning half a turn or more per sample (|w| / fs >= pi). `mounts`, the
  // reference and the sample counts (mounts.samples, else samples_per_position) are
  // the generator's, validated there.
  Rig(const PositionSet& mounts, SensorKind sensor, double reference, RigErrors errors,
      int samples_per_position, double sample_rate_hz);

  int num_visits() const { return static_cast<int>(nominal_.size()); }
  // d_i of every visit, in the order visited.
  const std::vector<Eigen::Vector3d>& nominal_directions() const { return nominal_; }
  // N_i of every visit, in the order visited (VisitSampleCounts).
  const std::vector<int>& visit_samples() const { return visit_samples_; }
  // Whether x_i differs between trials (a pose error, rate scatter or Earth rate).
  bool random() const { return random_; }

  // x_i of every visit of the trial `key` into out (size num_visits()). Allocates
  // nothing once `workspace` has held this rig's draws.
  void TrueInputs(const RandomKey& key, std::span<Eigen::Vector3d> out,
                  RigWorkspace& workspace) const;

 private:
  struct Visit {
    int mount = 0;
    double sense = 1.0;
  };

  // v_k of every mount into workspace.mount_directions.
  void DrawMountDirections(const RandomKey& key, RigWorkspace& workspace) const;
  // The table's true signed rate of every visit into workspace.rates.
  void DrawRates(const RandomKey& key, RigWorkspace& workspace) const;
  // Adds both Earth-rate terms to out.
  void AddEarthRate(const RandomKey& key, std::span<Eigen::Vector3d> out,
                    RigWorkspace& workspace) const;

  std::vector<Eigen::Vector3d> mounts_;   // u_k
  std::vector<Visit> visits_;             // in the order visited
  std::vector<Eigen::Vector3d> nominal_;  // d_i
  SensorKind sensor_;
  double reference_;
  RigErrors errors_;
  std::vector<int> visit_samples_;  // N_i
  bool equal_samples_ = true;       // every N_i the same
  double sample_rate_hz_;
  bool random_ = false;
};

}  // namespace mpcal::sim
