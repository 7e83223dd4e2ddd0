// SPDX-License-Identifier: BSD-3-Clause
#include "tests/estimators/test_designs.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "sim/generator.h"

namespace mpcal::estimators::testing {
namespace {

constexpr double kMilliG = kGravity * 1e-3;
constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

std::vector<Eigen::Vector3d> Cube26Directions() {
  std::vector<Eigen::Vector3d> faces, edges, corners;
  for (int axis = 0; axis < 3; ++axis) {
    for (double s : {1.0, -1.0}) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[axis] = s;
      faces.push_back(d);
    }
  }
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      for (int k = -1; k <= 1; ++k) {
        const int nonzero = std::abs(i) + std::abs(j) + std::abs(k);
        const Eigen::Vector3d d = Eigen::Vector3d(i, j, k).normalized();
        if (nonzero == 2) edges.push_back(d);
        if (nonzero == 3) corners.push_back(d);
      }
    }
  }
  std::vector<Eigen::Vector3d> all = faces;
  all.insert(all.end(), edges.begin(), edges.end());
  all.insert(all.end(), corners.begin(), corners.end());
  return all;
}

std::vector<Eigen::Vector3d> FaceDirections() {
  const auto all = Cube26Directions();
  return {all.begin(), all.begin() + 6};
}

std::vector<Eigen::Vector3d> CornerDirections() {
  const auto all = Cube26Directions();
  return {all.end() - 8, all.end()};
}

std::vector<Eigen::Vector3d> RandomDirections(int count, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  const auto uniform = [&] {
    return -1.0 + 2.0 * static_cast<double>(engine() >> 11) * 0x1p-53;
  };
  std::vector<Eigen::Vector3d> directions;
  while (static_cast<int>(directions.size()) < count) {
    const Eigen::Vector3d v(uniform(), uniform(), uniform());
    if (v.norm() > 0.1 && v.norm() <= 1.0) directions.push_back(v.normalized());
  }
  return directions;
}

std::vector<Eigen::Vector3d> EquatorDirections(int count) {
  std::vector<Eigen::Vector3d> directions;
  for (int k = 0; k < count; ++k) {
    const double phi = 2 * std::numbers::pi * k / count;
    directions.emplace_back(std::cos(phi), std::sin(phi), 0.0);
  }
  return directions;
}

CalibrationModel Table1Accelerometer() {
  return CalibrationModel::FromParts(Eigen::Vector3d::Constant(5e-4),
                                     Eigen::Vector3d::Constant(2.0 * kMilliG),
                                     Eigen::Vector3d::Constant(0.05 * kDeg));
}

CalibrationModel LargeErrorAccelerometer() {
  return CalibrationModel::FromParts(Eigen::Vector3d(0.05, -0.04, 0.03),
                                     Eigen::Vector3d(50.0, -40.0, 30.0) * kMilliG,
                                     Eigen::Vector3d(2.0, -1.5, 1.0) * kDeg);
}

std::vector<StaticObservation> NoiseFreeObservations(
    const CalibrationModel& truth, const std::vector<Eigen::Vector3d>& directions,
    double K, double sigma, int samples) {
  std::vector<StaticObservation> obs;
  for (const Eigen::Vector3d& u : directions) {
    StaticObservation o;
    o.mean = truth.Forward(K * u);
    o.sample_count = samples;
    o.sigma = sigma;
    o.direction = u;
    obs.push_back(o);
  }
  return obs;
}

std::vector<StaticObservation> NoisyTable1Trial(std::uint64_t seed, std::uint64_t trial) {
  sim::GeneratorOptions options;
  options.truth = {Table1Accelerometer(), {.white_sigma = 4.7e-3 * kGravity}};
  options.positions = sim::MakePositionSet("cube26");
  options.reference = kGravity;
  options.samples_per_position = 4100;
  const sim::Generator generator(options);
  std::vector<StaticObservation> obs(26);
  sim::GeneratorWorkspace workspace;
  generator.Generate(seed, trial, obs, workspace);
  return obs;
}

std::vector<StaticObservation> Cube26WithOneEdgeOff(const CalibrationModel& truth,
                                                    double K) {
  std::vector<StaticObservation> obs =
      NoiseFreeObservations(truth, Cube26Directions(), K);
  obs[6].mean *= 1.01;
  return obs;
}

PositionCovariance DriftLikeCovariance(int n) {
  Eigen::MatrixXd C(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      C(i, j) = 1e-9 * (std::min(i, j) + 1) + 4e-9 + (i == j ? 5e-9 : 0.0);
    }
  }
  return PositionCovariance(C);
}

}  // namespace mpcal::estimators::testing
