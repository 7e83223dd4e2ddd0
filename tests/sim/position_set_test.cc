// SPDX-License-Identifier: BSD-3-Clause
#include "sim/position_set.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "tests/sim/test_util.h"

namespace mpcal::sim::testing {
namespace {

using Eigen::Vector3d;

// Normalising gives |u| = 1 to a few ulps: 4 eps is rounding, not tuning.
constexpr double kUnitTol = 4 * 2.2e-16;

void ExpectUnit(const PositionSet& set) {
  for (std::size_t i = 0; i < set.directions.size(); ++i) {
    EXPECT_NEAR(set.directions[i].norm(), 1.0, kUnitTol) << set.name << " #" << i;
  }
}

bool Contains(const std::vector<Vector3d>& all, const std::vector<Vector3d>& part,
              std::size_t offset) {
  for (std::size_t i = 0; i < part.size(); ++i) {
    if (all[offset + i] != part[i]) return false;
  }
  return true;
}

TEST(PositionSetTest, SixIsTheFacesInOrder) {
  const PositionSet six = MakePositionSet("six");
  EXPECT_EQ(six.name, "six");
  const std::vector<Vector3d> expected = {Vector3d::UnitX(), -Vector3d::UnitX(),
                                          Vector3d::UnitY(), -Vector3d::UnitY(),
                                          Vector3d::UnitZ(), -Vector3d::UnitZ()};
  EXPECT_EQ(six.directions, expected);
}

TEST(PositionSetTest, Cube26IsFacesThenEdgesThenCorners) {
  const PositionSet cube = MakePositionSet("cube26");
  ASSERT_EQ(cube.directions.size(), 26u);
  ExpectUnit(cube);
  EXPECT_TRUE(Contains(cube.directions, MakePositionSet("six").directions, 0));
  const double s2 = 1 / std::sqrt(2.0), s3 = 1 / std::sqrt(3.0);
  for (int i = 6; i < 18; ++i) {  // edges: two components +-1/sqrt 2, one zero
    const Vector3d a = cube.directions[i].cwiseAbs();
    EXPECT_EQ((a.array() == 0).count(), 1) << i;
    EXPECT_NEAR(a.maxCoeff(), s2, 1e-15) << i;
  }
  EXPECT_TRUE(cube.directions[6].isApprox(Vector3d(s2, s2, 0)));
  EXPECT_TRUE(cube.directions[7].isApprox(Vector3d(s2, -s2, 0)));
  EXPECT_TRUE(cube.directions[10].isApprox(Vector3d(s2, 0, s2)));
  EXPECT_TRUE(cube.directions[17].isApprox(Vector3d(0, -s2, -s2)));
  for (int i = 18; i < 26; ++i) {  // corners
    EXPECT_TRUE(cube.directions[i].cwiseAbs().isApprox(Vector3d::Constant(s3))) << i;
  }
  EXPECT_TRUE(cube.directions[18].isApprox(Vector3d(s3, s3, s3)));
  EXPECT_TRUE(cube.directions[19].isApprox(Vector3d(s3, s3, -s3)));
  EXPECT_TRUE(cube.directions[25].isApprox(Vector3d(-s3, -s3, -s3)));
  for (int i = 0; i < 26; ++i) {  // all distinct
    for (int j = 0; j < i; ++j) EXPECT_NE(cube.directions[i], cube.directions[j]);
  }
}

TEST(PositionSetTest, SubsetsKeepTheCube26Order) {
  const std::vector<Vector3d> cube = MakePositionSet("cube26").directions;
  const std::vector<Vector3d> faces(cube.begin(), cube.begin() + 6);
  const std::vector<Vector3d> edges(cube.begin() + 6, cube.begin() + 18);
  const std::vector<Vector3d> corners(cube.begin() + 18, cube.end());
  EXPECT_EQ(MakePositionSet("edges12").directions, edges);
  EXPECT_EQ(MakePositionSet("corners8").directions, corners);
  const auto cube18 = MakePositionSet("cube18").directions;
  ASSERT_EQ(cube18.size(), 18u);
  EXPECT_TRUE(Contains(cube18, faces, 0) && Contains(cube18, edges, 6));
  const auto cube14 = MakePositionSet("cube14").directions;
  ASSERT_EQ(cube14.size(), 14u);
  EXPECT_TRUE(Contains(cube14, faces, 0) && Contains(cube14, corners, 6));
  const auto cube20 = MakePositionSet("cube20").directions;
  ASSERT_EQ(cube20.size(), 20u);
  EXPECT_TRUE(Contains(cube20, edges, 0) && Contains(cube20, corners, 12));
}

TEST(PositionSetTest, Fibonacci) {
  for (int n : {1, 2, 7, 100}) {
    const PositionSet set = MakePositionSet("fibonacci:" + std::to_string(n));
    ASSERT_EQ(set.directions.size(), static_cast<std::size_t>(n));
    ExpectUnit(set);
    for (int i = 0; i < n; ++i) {  // z_i = 1 - (2i + 1)/N, equal-area bands
      EXPECT_NEAR(set.directions[i].z(), 1.0 - (2.0 * i + 1.0) / n, 1e-15);
    }
  }
  EXPECT_TRUE(MakePositionSet("fibonacci:1").directions[0].isApprox(Vector3d::UnitX()));
  // A lattice of many points has its centroid near the centre (it covers the sphere).
  Vector3d sum = Vector3d::Zero();
  for (const Vector3d& u : MakePositionSet("fibonacci:1000").directions) sum += u;
  EXPECT_LT(sum.norm() / 1000, 1e-2);
}

TEST(PositionSetTest, RandomIsReproducibleUnitAndSeeded) {
  const PositionSet a = MakePositionSet("random:50");
  ASSERT_EQ(a.directions.size(), 50u);
  ExpectUnit(a);
  EXPECT_EQ(a.directions, MakePositionSet("random:50").directions);
  EXPECT_EQ(a.directions, MakePositionSet("random:50:1").directions);  // default seed 1
  const PositionSet b = MakePositionSet("random:50:2");
  for (int i = 0; i < 50; ++i) EXPECT_NE(a.directions[i], b.directions[i]) << i;
  // A prefix: point i does not depend on N.
  const auto few = MakePositionSet("random:5").directions;
  EXPECT_TRUE(Contains(a.directions, few, 0));
}

// Uniform on the sphere: each coordinate has mean 0 and variance 1/3, and
// Var(u_x^2) = E u_x^4 - 1/9 = 1/5 - 1/9 = 4/45. Tolerance k = 5 standard errors.
TEST(PositionSetTest, RandomIsUniformOnTheSphere) {
  constexpr int kN = 20000;
  const PositionSet set = MakePositionSet("random:" + std::to_string(kN) + ":99");
  for (int axis = 0; axis < 3; ++axis) {
    double sum = 0, sum_sq = 0;
    for (const Vector3d& u : set.directions) {
      sum += u[axis];
      sum_sq += u[axis] * u[axis];
    }
    EXPECT_NEAR(sum / kN, 0.0, 5 * std::sqrt(1.0 / 3.0 / kN)) << axis;
    EXPECT_NEAR(sum_sq / kN, 1.0 / 3.0, 5 * std::sqrt(4.0 / 45.0 / kN)) << axis;
  }
}

TEST(PositionSetTest, ExplicitListIsNormalised) {
  const PositionSet set =
      MakePositionSet({Vector3d(0, 0, 1 + 5e-7), Vector3d(0.6, 0.8, 0)});
  EXPECT_EQ(set.name, "list");
  ASSERT_EQ(set.directions.size(), 2u);
  ExpectUnit(set);
  EXPECT_EQ(set.directions[0], Vector3d::UnitZ());
}

TEST(PositionSetTest, BadListsThrowNamingTheIndex) {
  const std::string not_unit = InvalidArgumentMessage([] {
    MakePositionSet({Vector3d::UnitX(), Vector3d(0, 2, 0)});
  });
  EXPECT_NE(not_unit.find("direction 1"), std::string::npos) << not_unit;
  EXPECT_NE(not_unit.find("norm 2"), std::string::npos) << not_unit;
  const std::string nan =
      InvalidArgumentMessage([] { MakePositionSet({Vector3d(std::nan(""), 0, 0)}); });
  EXPECT_NE(nan.find("direction 0"), std::string::npos) << nan;
  EXPECT_NE(InvalidArgumentMessage([] { MakePositionSet({Vector3d(0, 0, 1 + 2e-6)}); }),
            "");
  EXPECT_NE(InvalidArgumentMessage([] {
              MakePositionSet(std::vector<Vector3d>{});
            }).find("empty"),
            std::string::npos);
}

// 'spec', built by appending (GCC 12 warns falsely on "'" + std::string(...)).
std::string Quoted(const char* spec) {
  std::string quoted = "'";
  quoted += spec;
  quoted += "'";
  return quoted;
}

TEST(PositionSetTest, BadSpecsThrowNamingTheSpec) {
  const std::string unknown = InvalidArgumentMessage([] { MakePositionSet("cube27"); });
  EXPECT_NE(unknown.find("unknown position set 'cube27'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("expected one of six, cube26"), std::string::npos) << unknown;
  for (const char* spec : {"", "Six", "fibonacci", "random", "edges", "cube26 "}) {
    const std::string message = InvalidArgumentMessage([&] { MakePositionSet(spec); });
    EXPECT_NE(message.find(Quoted(spec)), std::string::npos) << spec << ": " << message;
  }
  const std::string zero = InvalidArgumentMessage([] { MakePositionSet("random:0"); });
  EXPECT_NE(zero.find("'random:0'"), std::string::npos) << zero;
  EXPECT_NE(zero.find("random:N needs 1 <= N"), std::string::npos) << zero;
  EXPECT_NE(zero.find("got '0'"), std::string::npos) << zero;
  for (const char* spec :
       {"fibonacci:0", "fibonacci:-3", "fibonacci:x", "fibonacci:", "fibonacci:5:1",
        "random:5:", "random:5:-1", "random:5:4294967296", "random:1000001",
        "random:99999999999999999999", "walk:3"}) {
    const std::string message = InvalidArgumentMessage([&] { MakePositionSet(spec); });
    EXPECT_NE(message.find(Quoted(spec)), std::string::npos) << spec << ": " << message;
  }
}

// cap:N:DEG: unit vectors within DEG of +z (z >= cos DEG up to rounding), spread
// over the cap: the lowest point is within one lattice step of the rim; the full
// sphere (DEG 180) has the same z grid as fibonacci:N.
TEST(PositionSetTest, CapStaysWithinItsHalfAngle) {
  const PositionSet cap = MakePositionSet("cap:40:30");
  ASSERT_EQ(cap.directions.size(), 40u);
  const double z_min = std::cos(30.0 * std::numbers::pi / 180.0);
  double lowest = 1.0;
  for (const Eigen::Vector3d& u : cap.directions) {
    EXPECT_NEAR(u.norm(), 1.0, 1e-15);
    EXPECT_GE(u.z(), z_min - 1e-15);
    lowest = std::min(lowest, u.z());
  }
  EXPECT_LT(lowest, z_min + (1.0 - z_min) / 40.0);
  const PositionSet sphere = MakePositionSet("cap:12:180");
  const PositionSet fibonacci = MakePositionSet("fibonacci:12");
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_NEAR(sphere.directions[i].z(), fibonacci.directions[i].z(), 1e-15);
  }
  for (const char* spec : {"cap:10", "cap:10:0", "cap:10:181", "cap:0:30"}) {
    const std::string message = InvalidArgumentMessage([&] { MakePositionSet(spec); });
    EXPECT_NE(message.find(Quoted(spec)), std::string::npos) << spec << ": " << message;
  }
}

// The CSV format of `mpcal design`: written (shortest round-trip decimals), read back
// and renormalised, which moves a component by at most a few ulp (4.5e-16 = 2 eps of
// a unit component); comments skipped; bad lines name file and line.
TEST(PositionSetTest, CsvRoundTripAndErrors) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string path =
      (dir / ("mpcal_positions_" + std::to_string(::getpid()) + ".csv")).string();
  const PositionSet fib = MakePositionSet("fibonacci:7");
  {
    std::ofstream out(path);
    out << PositionSetCsv(fib.directions, "a comment\nover two lines");
  }
  const PositionSet back = MakePositionSet(path);
  EXPECT_EQ(back.name, path);
  ASSERT_EQ(back.directions.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_LE((back.directions[i] - fib.directions[i]).cwiseAbs().maxCoeff(), 4.5e-16);
  }
  {
    std::ofstream out(path);
    out << "# saved with CRLF ends\r\nx,y,z\r\n1,0,0\r\n0,0,-1\r\n";
  }
  ASSERT_EQ(ReadPositionSetCsv(path).directions.size(), 2u);
  EXPECT_EQ(ReadPositionSetCsv(path).directions[1], Eigen::Vector3d(0, 0, -1));
  for (const char* bad : {"x,y,z\n1,0\n", "x,y,z\n2,0,0\n", "1,0,0\n", "x,y,z\n"}) {
    {
      std::ofstream out(path);
      out << bad;
    }
    const std::string message = InvalidArgumentMessage([&] { ReadPositionSetCsv(path); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
  }
  std::filesystem::remove(path);
}

// A path of this process's own for one CSV, removed when it goes out of scope.
class TempCsv {
 public:
  explicit TempCsv(const std::string& name)
      : path_((std::filesystem::temp_directory_path() /
               ("mpcal_" + name + "_" + std::to_string(::getpid()) + ".csv"))
                  .string()) {}
  ~TempCsv() { std::filesystem::remove(path_); }
  const std::string& Write(const std::string& text) const {
    std::ofstream(path_) << text;
    return path_;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The samples column: written, read back with the directions; named sets and lists
// have no counts.
TEST(PositionSetTest, CsvCarriesEachPositionsSampleCount) {
  const TempCsv csv("samples");
  const PositionSet fib = MakePositionSet("fibonacci:5");
  const std::vector<int> counts = {4100, 1, 2147483647, 37, 4100};
  const std::string text = PositionSetCsv(fib.directions, "a calibration", counts);
  EXPECT_NE(text.find("\nx,y,z,samples\n"), std::string::npos) << text;
  const PositionSet back = MakePositionSet(csv.Write(text));
  EXPECT_EQ(back.samples, counts);
  ASSERT_EQ(back.directions.size(), 5u);
  EXPECT_LE((back.directions[2] - fib.directions[2]).cwiseAbs().maxCoeff(), 4.5e-16);
  EXPECT_TRUE(ReadPositionSetCsv(csv.Write("x,y,z\n1,0,0\n")).samples.empty());
  EXPECT_EQ(ReadPositionSetCsv(csv.Write("x,y,z,samples\r\n0, 1, 0, 12 \r\n")).samples,
            std::vector<int>{12});
  EXPECT_TRUE(fib.samples.empty());
  EXPECT_TRUE(MakePositionSet(fib.directions).samples.empty());
}

// Each bad line is named by file, line and value.
TEST(PositionSetTest, CsvSampleCountErrorsNameFileLineAndValue) {
  const TempCsv csv("bad_samples");
  const std::pair<const char*, const char*> cases[] = {
      {"x,y,z,samples\n1,0,0,0\n", "line 2: samples '0' must be an integer in [1, "},
      {"# c\nx,y,z,samples\n1,0,0,4.5\n", "line 3: samples '4.5' must be an integer"},
      {"x,y,z,samples\n1,0,0,-3\n", "samples '-3' must be an integer"},
      {"x,y,z,samples\n1,0,0,2147483648\n", "samples '2147483648' must be an integer"},
      {"x,y,z,samples\n1,0,0,ten\n", "samples 'ten' must be an integer"},
      {"x,y,z,samples\n0,1,0,3\n1,0,0\n",
       "line 3: '1,0,0' is not three numbers x,y,z and a count of samples"},
      {"x,y,z,samples\n1,0,0,3,4\n", "samples '3,4' must be an integer"},
      {"x,y,z\n1,0,0,3\n", "line 2: '1,0,0,3' is not three numbers x,y,z"},
      {"x,y,z,count\n1,0,0,3\n", "expected the header x,y,z (or x,y,z,samples)"},
  };
  for (const auto& [text, expected] : cases) {
    const char* const input = text;  // clang 14 cannot capture a structured binding
    const std::string message =
        InvalidArgumentMessage([&] { ReadPositionSetCsv(csv.Write(input)); });
    EXPECT_NE(message.find("position set file '" + csv.path() + "'"), std::string::npos)
        << message;
    EXPECT_NE(message.find(expected), std::string::npos) << text << ": " << message;
  }
}

// The text reader is the file reader without the file: the same set, named by source.
TEST(PositionSetTest, CsvTextReadsLikeTheFile) {
  const TempCsv csv("text");
  const std::string text = "# c\r\nx,y,z,samples\r\n0,0,-1,7\r\n";
  const PositionSet from_file = ReadPositionSetCsv(csv.Write(text));
  const PositionSet from_text = ParsePositionSetCsv(text, "sets.csv");
  EXPECT_EQ(from_text.name, "sets.csv");
  EXPECT_EQ(from_text.directions, from_file.directions);
  EXPECT_EQ(from_text.samples, from_file.samples);
  EXPECT_NE(InvalidArgumentMessage([] {
              ParsePositionSetCsv("x,y,z\n2,0,0\n", "sets.csv");
            }).find("position set file 'sets.csv' line 2: '2,0,0' is not a unit vector"),
            std::string::npos);
}

// kMaxPositions is the limit however a set is given: a spec, a list, a CSV file.
TEST(PositionSetTest, MoreThanTheLimitOfPositionsIsRefusedHoweverGiven) {
  EXPECT_EQ(MakePositionSet("fibonacci:1000000").directions.size(), kMaxPositions);
  EXPECT_NE(InvalidArgumentMessage([] {
              MakePositionSet("random:1000001");
            }).find("needs 1 <= N <= 1000000, got '1000001'"),
            std::string::npos);
  const std::vector<Vector3d> many(kMaxPositions + 1, Vector3d::UnitZ());
  EXPECT_NE(InvalidArgumentMessage([&] {
              MakePositionSet(many);
            }).find("1000001 directions, more than the 1000000"),
            std::string::npos);
  std::string csv = "x,y,z\n";
  for (std::size_t i = 0; i <= kMaxPositions; ++i) csv += "0,0,1\n";
  EXPECT_NE(InvalidArgumentMessage([&] { ParsePositionSetCsv(csv, "big.csv"); })
                .find("position set file 'big.csv' line 1000002: more than 1000000 "
                      "directions"),
            std::string::npos);
}

TEST(PositionSetTest, CsvWriterChecksTheCounts) {
  const std::vector<Vector3d> two = {Vector3d::UnitX(), Vector3d::UnitY()};
  EXPECT_NE(InvalidArgumentMessage([&] {
              PositionSetCsv(two, "", {3});
            }).find("1 sample counts for 2 directions"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] {
              PositionSetCsv(two, "", {3, 0});
            }).find("samples[1] = 0 must be >= 1"),
            std::string::npos);
}

}  // namespace
}  // namespace mpcal::sim::testing
