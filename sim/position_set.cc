// SPDX-License-Identifier: BSD-3-Clause
#include "sim/position_set.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "estimators/base/config_error.h"
#include "estimators/base/digest.h"
#include "estimators/base/number_text.h"
#include "estimators/base/text_file.h"
#include "estimators/base/units.h"
#include "estimators/model/unit_vector.h"
#include "sim/normal.h"

namespace mpcal::sim {
namespace {

using estimators::kUnitVectorTolerance;
constexpr const char* kKnownSets =
    "six, cube26, cube18, cube14, cube20, edges12, corners8, fibonacci:N, cap:N:DEG, "
    "random:N, "
    "random:N:SEED, PATH.csv";

using Directions = std::vector<Eigen::Vector3d>;

Directions Faces() {
  return {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
          Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY(),
          Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()};
}

// For each pair of axes (x,y), (x,z), (y,z): signs (+,+), (+,-), (-,+), (-,-).
Directions Edges() {
  constexpr int kPairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  constexpr double kSigns[4][2] = {{1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
  Directions edges;
  for (const auto& pair : kPairs) {
    for (const auto& sign : kSigns) {
      Eigen::Vector3d u = Eigen::Vector3d::Zero();
      u[pair[0]] = sign[0];
      u[pair[1]] = sign[1];
      edges.push_back(u.normalized());
    }
  }
  return edges;
}

// (sx, sy, sz) / sqrt(3) with x the slowest sign: (+,+,+), (+,+,-), ..., (-,-,-).
Directions Corners() {
  Directions corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d u((i & 4) ? -1.0 : 1.0, (i & 2) ? -1.0 : 1.0,
                            (i & 1) ? -1.0 : 1.0);
    corners.push_back(u.normalized());
  }
  return corners;
}

Directions Concat(std::initializer_list<Directions> parts) {
  Directions all;
  for (const Directions& part : parts) all.insert(all.end(), part.begin(), part.end());
  return all;
}

// Fibonacci (golden-angle) lattice [Gonzalez2010]:
//   z_i = 1 - (2 i + 1) / N,  phi_i = i pi (3 - sqrt 5),  i = 0 .. N-1
//   u_i = (sqrt(1 - z_i^2) cos phi_i, sqrt(1 - z_i^2) sin phi_i, z_i)
Directions Fibonacci(int n) {
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  Directions points;
  points.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double rho = std::sqrt(1.0 - z * z);
    const double phi = golden_angle * i;
    points.emplace_back(rho * std::cos(phi), rho * std::sin(phi), z);
  }
  return points;
}

// The Fibonacci lattice on the spherical cap within max_deg of +z: z uniform in
// [cos max_deg, 1] (equal areas), the same golden-angle azimuths. A design for a rig
// that cannot tilt further, or a deliberately uninformative cluster.
Directions Cap(int n, double max_deg) {
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  const double z_min = std::cos(DegToRad(max_deg));
  Directions points;
  points.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (i + 0.5) / n * (1.0 - z_min);
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden_angle * i;
    points.emplace_back(rho * std::cos(phi), rho * std::sin(phi), z);
  }
  return points;
}

// Uniform on the sphere: a standard normal triple, normalised [Muller1959]. Point
// i is PreciseNormals variates 0..2 of key (seed, 0), stream (i, 0,
// kRandomPositions); its norm is never 0 (see PreciseNormals).
Directions Random(int n, std::uint32_t seed) {
  const RandomKey key = MakeRandomKey(seed, 0);
  Directions points;
  points.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d z;
    PreciseNormals(
        key, StreamId{static_cast<std::uint32_t>(i), 0, StreamTag::kRandomPositions}, 0,
        std::span<double>(z.data(), 3));
    points.push_back(z.normalized());
  }
  return points;
}

// Parses the decimal integer `name` of spec's `form` (e.g. "N" of "random:N") and
// checks min <= value <= max; the message names the spec.
std::uint64_t ParseCount(std::string_view spec, std::string_view text, const char* form,
                         const char* name, std::uint64_t min, std::uint64_t max) {
  std::uint64_t value = 0;
  const auto [end, error] =
      std::from_chars(text.data(), text.data() + text.size(), value);
  const bool whole = error == std::errc() && end == text.data() + text.size();
  if (!whole || value < min || value > max) {
    throw std::invalid_argument("position set '" + std::string(spec) + "': " + form +
                                " needs " + std::to_string(min) + " <= " + name +
                                " <= " + std::to_string(max) + ", got '" +
                                std::string(text) + "'");
  }
  return value;
}

// "fibonacci:N", "random:N", "random:N:SEED"; nullopt if spec is not of that form.
std::optional<Directions> MakeGenerated(std::string_view spec) {
  const std::size_t colon = spec.find(':');
  if (colon == std::string_view::npos) return std::nullopt;
  const std::string_view family = spec.substr(0, colon);
  std::string_view rest = spec.substr(colon + 1);
  if (family == "fibonacci") {
    return Fibonacci(
        static_cast<int>(ParseCount(spec, rest, "fibonacci:N", "N", 1, kMaxPositions)));
  }
  if (family == "cap") {
    const std::size_t second = rest.find(':');
    if (second == std::string_view::npos) {
      throw std::invalid_argument("position set '" + std::string(spec) +
                                  "': expected cap:N:DEG (DEG the half-angle about +z)");
    }
    const auto n =
        ParseCount(spec, rest.substr(0, second), "cap:N:DEG", "N", 1, kMaxPositions);
    const auto deg =
        ParseCount(spec, rest.substr(second + 1), "cap:N:DEG", "DEG", 1, 180);
    return Cap(static_cast<int>(n), static_cast<double>(deg));
  }
  if (family != "random") return std::nullopt;
  std::uint64_t seed = 1;
  if (const std::size_t second = rest.find(':'); second != std::string_view::npos) {
    seed = ParseCount(spec, rest.substr(second + 1), "random:N:SEED", "SEED", 0,
                      0xFFFFFFFFu);
    rest = rest.substr(0, second);
  }
  const auto n =
      static_cast<int>(ParseCount(spec, rest, "random:N", "N", 1, kMaxPositions));
  return Random(n, static_cast<std::uint32_t>(seed));
}

std::optional<Directions> MakeCube(std::string_view spec) {
  if (spec == "six") return Faces();
  if (spec == "cube26") return Concat({Faces(), Edges(), Corners()});
  if (spec == "cube18") return Concat({Faces(), Edges()});
  if (spec == "cube14") return Concat({Faces(), Corners()});
  if (spec == "cube20") return Concat({Edges(), Corners()});
  if (spec == "edges12") return Edges();
  if (spec == "corners8") return Corners();
  return std::nullopt;
}

constexpr const char* kHeader = "x,y,z";
constexpr const char* kHeaderWithSamples = "x,y,z,samples";

// The count of a samples field: a whole decimal integer 1 .. 2^31 - 1.
std::optional<int> ParseSampleCount(std::string_view text) {
  int value = 0;
  const auto [end, error] =
      std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < 1) {
    return std::nullopt;
  }
  return value;
}

// One line of a positions CSV after its header into set: x,y,z (and ,samples).
void ReadRow(const std::string& line, bool with_samples, const std::string& where,
             PositionSet& set) {
  std::istringstream fields(line);
  Eigen::Vector3d u;
  char comma1 = 0, comma2 = 0, comma3 = ',';
  std::string count;
  const bool numbers = (fields >> u.x() >> comma1 >> u.y() >> comma2 >> u.z()) &&
                       (!with_samples || (fields >> comma3 >> count)) && comma1 == ',' &&
                       comma2 == ',' && comma3 == ',' && (fields >> std::ws).eof();
  if (!numbers) {
    throw std::invalid_argument(where + ": '" + line + "' is not three numbers x,y,z" +
                                (with_samples ? " and a count of samples" : ""));
  }
  if (!u.allFinite() || std::abs(u.norm() - 1.0) > kUnitVectorTolerance) {
    throw std::invalid_argument(where + ": '" + line + "' is not a unit vector");
  }
  set.directions.push_back(u.normalized());
  if (!with_samples) return;
  const std::optional<int> n = ParseSampleCount(count);
  if (!n) {
    throw std::invalid_argument(where + ": samples '" + count +
                                "' must be an integer in [1, 2147483647]");
  }
  set.samples.push_back(*n);
}

// A samples column for n directions: empty, or n counts >= 1.
void CheckSampleCounts(const std::vector<int>& samples, std::size_t n) {
  if (samples.empty()) return;
  if (samples.size() != n) {
    throw std::invalid_argument("position set CSV: " + std::to_string(samples.size()) +
                                " sample counts for " + std::to_string(n) +
                                " directions; expected one per direction");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (samples[i] < 1) {
      throw std::invalid_argument("position set CSV: samples[" + std::to_string(i) +
                                  "] = " + std::to_string(samples[i]) + " must be >= 1");
    }
  }
}

}  // namespace

PositionSet ParsePositionSetCsv(std::string_view text, const std::string& source) {
  std::istringstream in{std::string(text)};
  PositionSet set{source, {}};
  std::string line;
  std::optional<bool> with_samples;  // known once the header is read
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();  // CRLF line ends
    if (line.empty() || line[0] == '#') continue;
    const std::string where =
        "position set file '" + source + "' line " + std::to_string(number);
    if (!with_samples) {
      if (line != kHeader && line != kHeaderWithSamples) {
        throw std::invalid_argument(where + ": expected the header x,y,z (or " +
                                    kHeaderWithSamples + ")");
      }
      with_samples = line == kHeaderWithSamples;
      continue;
    }
    if (set.directions.size() == kMaxPositions) {
      throw std::invalid_argument(where + ": more than " + std::to_string(kMaxPositions) +
                                  " directions, the most a position set may have");
    }
    ReadRow(line, *with_samples, where, set);
  }
  if (set.directions.empty()) {
    throw std::invalid_argument("position set file '" + source + "': no directions");
  }
  return set;
}

PositionSet ReadPositionSetCsv(const std::string& path) {
  // 10^6 rows of ~60 bytes, with room for comments.
  constexpr TextLimits kLimits{.max_bytes = std::uintmax_t{1} << 28,
                               .max_lines = 4 * kMaxPositions,
                               .max_line_bytes = std::size_t{1} << 16,
                               .lines_advice = {}};
  std::string text;
  try {
    text = ReadTextFile(path, "position set file", kLimits);
  } catch (const ConfigError& e) {
    throw std::invalid_argument(e.what());
  }
  PositionSet set = ParsePositionSetCsv(text, path);
  set.sha256 = Sha256Hex(text);
  return set;
}

std::string PositionSetCsv(const std::vector<Eigen::Vector3d>& directions,
                           const std::string& comment, const std::vector<int>& samples) {
  CheckSampleCounts(samples, directions.size());
  std::ostringstream out;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out << "# " << line << '\n';
  out << (samples.empty() ? kHeader : kHeaderWithSamples) << '\n';
  for (std::size_t i = 0; i < directions.size(); ++i) {
    const Eigen::Vector3d& u = directions[i];
    out << NumberText(u.x()) << ',' << NumberText(u.y()) << ',' << NumberText(u.z());
    if (!samples.empty()) out << ',' << samples[i];
    out << '\n';
  }
  return out.str();
}

PositionSet MakePositionSet(std::string_view spec) {
  if (spec.size() > 4 && spec.substr(spec.size() - 4) == ".csv") {
    return ReadPositionSetCsv(std::string(spec));
  }
  std::optional<Directions> directions = MakeCube(spec);
  if (!directions) directions = MakeGenerated(spec);
  if (!directions) {
    throw std::invalid_argument("unknown position set '" + std::string(spec) +
                                "'; expected one of " + kKnownSets);
  }
  return PositionSet{std::string(spec), std::move(*directions)};
}

namespace {

// u, a unit vector to rounding, normalised again until it is its own normalisation
// (a step or two): a list written with every digit and read back is then the same
// directions, bit for bit.
Eigen::Vector3d OwnNormalisation(Eigen::Vector3d u) {
  for (int step = 0; step < 4; ++step) {
    const Eigen::Vector3d v = u / u.norm();
    if (v == u) break;
    u = v;
  }
  return u;
}

}  // namespace

PositionSet MakePositionSet(const std::vector<Eigen::Vector3d>& directions) {
  if (directions.empty()) {
    throw std::invalid_argument("position list: empty; expected at least one direction");
  }
  if (directions.size() > kMaxPositions) {
    throw std::invalid_argument("position list: " + std::to_string(directions.size()) +
                                " directions, more than the " +
                                std::to_string(kMaxPositions) +
                                " a position set may have");
  }
  PositionSet set{"list", {}};
  set.directions.reserve(directions.size());
  for (std::size_t i = 0; i < directions.size(); ++i) {
    const Eigen::Vector3d& u = directions[i];
    const double norm = u.norm();
    if (!u.allFinite() || std::abs(norm - 1.0) > kUnitVectorTolerance) {
      throw std::invalid_argument(
          "position list: direction " + std::to_string(i) + " = (" + NumberText(u.x()) +
          ", " + NumberText(u.y()) + ", " + NumberText(u.z()) + ") has norm " +
          NumberText(norm) + "; expected a finite unit vector (|norm - 1| <= 1e-6)");
    }
    set.directions.push_back(OwnNormalisation(u / norm));
  }
  return set;
}

}  // namespace mpcal::sim
