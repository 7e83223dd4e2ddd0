// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// How a technician sets up a position: the roll and pitch of a two-axis fixture that
// puts the reference (gravity "up", or the turntable's axis) along a position's unit
// direction u in the sensor frame (design_search.h's convention: u = +z is the sensor
// level with z up), the cube face, edge or corner a cube set's position is, and an
// order of visiting the positions that keeps the turns between them short.
//
//   u(roll, pitch) = (-sin(pitch), sin(roll) cos(pitch), cos(roll) cos(pitch))
//
//   pitch  rotation of the sensor about its y axis, in [-90, 90] deg
//   roll   then about its x axis, in (-180, 180] deg
// (the specific force at rest of a sensor turned by roll about x after pitch about y,
// z-up; the yaw about the vertical does not change u). At pitch +-90 deg roll is
// free and given as 0.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

namespace mpcal::estimators {

struct FixtureAngles {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
};

// The angles that put u (normalised here) along the reference. Throws
// std::invalid_argument for a zero or non-finite u.
FixtureAngles FixtureAnglesOf(const Eigen::Vector3d& u);
// u(roll, pitch) above: the inverse of FixtureAnglesOf.
Eigen::Vector3d ReferenceDirectionOf(const FixtureAngles& angles);

// The cube feature u points at, when it is one (within 1e-9 per component): "face
// +z", "edge +x-y", "corner +x+y-z"; "" for any other direction.
std::string CubeFeatureName(const Eigen::Vector3d& u);

// A visiting order of `directions` (a permutation of 0 .. n-1), greedy nearest
// neighbour: start at the position nearest level (largest u_z; the first of equals),
// then always the unvisited position at the least angle from the current one (the
// first of equals). It shortens the turns between positions, not always to the
// shortest tour (a travelling-salesman problem).
std::vector<int> NearestNeighbourOrder(std::span<const Eigen::Vector3d> directions);

// The sum of the angles between consecutive positions of `order` [rad].
double TotalTurnRad(std::span<const Eigen::Vector3d> directions,
                    std::span<const int> order);

}  // namespace mpcal::estimators
