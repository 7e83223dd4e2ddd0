// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Sets of static positions: each position is the unit direction of the reference
// (gravity, or the turntable axis) in the sensor frame.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mpcal::sim {

struct PositionSet {
  std::string name;                         // the spec it was made from, or "list"
  std::vector<Eigen::Vector3d> directions;  // unit vectors
  // The samples averaged at each position, aligned with directions, each >= 1: a
  // CSV file's samples column. Empty (every named set and list): each position
  // takes the samples_per_position of its user (GeneratorOptions, a study).
  std::vector<int> samples = {};
  // The SHA-256 of the file it was read from (ReadPositionSetCsv), so that a run
  // records exactly what it used; empty for a named set or a list.
  std::string sha256 = {};

  bool operator==(const PositionSet&) const = default;
};

// The most positions a set may have, however it is given (a name, a CSV file, a
// list): 10^6. The Cramer-Rao bound of that many takes ~1 s and ~80 MB, one trial
// ~0.1 s; a larger set is refused naming its spec.
inline constexpr std::size_t kMaxPositions = 1'000'000;

// A named set:
//   six       the 6 faces of a cube (+x -x +y -y +z -z)
//   cube26    6 faces, then 12 edges, then 8 corners (the paper's 26 positions)
//   cube18    faces + edges      cube14  faces + corners    cube20  edges + corners
//   edges12   the 12 edge mid-points   corners8  the 8 corners
//   fibonacci:N   N >= 1 points of the Fibonacci lattice on the sphere
//   cap:N:DEG     N Fibonacci points on the cap within DEG (integer 1..180) of +z
//   random:N      N >= 1 points uniform on the sphere, seed 1; random:N:SEED
// Orders: edges are (s1 e_a + s2 e_b)/sqrt(2) for the axis pairs (a,b) = (x,y),
// (x,z), (y,z), each with signs (s1,s2) = (+,+), (+,-), (-,+), (-,-); corners are
// (sx, sy, sz)/sqrt(3) with x the slowest sign, from (+,+,+) to (-,-,-). Subsets
// keep this order.
// fibonacci: z_i = 1 - (2i + 1)/N, azimuth i * pi (3 - sqrt 5) [Gonzalez2010].
// random: point i is a normalised triple of PreciseNormals (normal.h) of key
// (SEED, 0), stream (position i, sensor 0, kRandomPositions) [Muller1959]; the same
// spec gives the same points everywhere. N <= 1000000, SEED < 2^32.
//   PATH.csv      the directions in a CSV file (ReadPositionSetCsv), e.g. a design
//                 that `mpcal design` wrote
// Throws std::invalid_argument naming the spec when it is not one of these.
PositionSet MakePositionSet(std::string_view spec);

// A CSV file of directions: a header line `x,y,z`, then one unit vector per line;
// or the header `x,y,z,samples` and every line with a fourth field, the number of
// samples averaged at that position (a decimal integer 1 .. 2^31 - 1, into
// PositionSet::samples). Lines starting with '#' are comments (`mpcal design`
// records how the set was made there). Throws std::invalid_argument naming the file,
// line and value, or when it has more than kMaxPositions directions.
PositionSet ReadPositionSetCsv(const std::string& path);
// The same from the file's text; `source` names it in messages and in the set.
PositionSet ParsePositionSetCsv(std::string_view text, const std::string& source);
// Writes `directions` in that format, each line of `comment` as a '#' line first;
// with `samples` (one count >= 1 per direction) the samples column too. Throws
// std::invalid_argument naming the entry when samples is neither empty nor valid.
std::string PositionSetCsv(const std::vector<Eigen::Vector3d>& directions,
                           const std::string& comment,
                           const std::vector<int>& samples = {});

// An explicit, non-empty list of directions, named "list"; each must be finite and
// of unit norm within 1e-6 (it is then normalised). Throws std::invalid_argument
// naming the index and the value.
PositionSet MakePositionSet(const std::vector<Eigen::Vector3d>& directions);

}  // namespace mpcal::sim
