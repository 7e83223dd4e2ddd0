// SPDX-License-Identifier: BSD-3-Clause
// `mpcal design`: the search written as a positions CSV, scored against the named
// sets, and the values checked: the written set, its A-criterion recomputed from the
// file, and the printed comparison.
#include "experiments/commands/design_command.h"

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/base/units.h"
#include "estimators/design/design_scores.h"
#include "estimators/design/fixture_pose.h"
#include "estimators/model/unit_vector.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "sim/position_set.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

// The design the command scores every set at (design_command.cc): the Table 1
// accelerometer, 4.7 mg white noise, 4100 samples per position, the ideal sensor.
// The printed fibonacci:N line, recomputed here, checks that these are its values.
constexpr double kK = kStandardGravityMps2;
constexpr double kSigma = 4.7e-3 * kStandardGravityMps2;
constexpr int kSamples = 4100;

// "%.6g" rounds to half a unit of the sixth significant digit: 5e-6 relative.
constexpr double kPrintedRelative = 5e-6;
estimators::DesignScores Scores(const std::vector<Eigen::Vector3d>& directions) {
  const estimators::Design design{directions, kK, kSigma, kSamples};
  return estimators::ScoreDesign(estimators::Method::kNorm,
                                 estimators::CalibrationModel(), design);
}

double ScoredA(const std::vector<Eigen::Vector3d>& directions) {
  const estimators::DesignScores s = Scores(directions);
  EXPECT_TRUE(s.identifiable());
  return s.identifiable() ? s.criteria->a : NAN;
}

// The ridge's relative effect on a criterion of `design`, bounded: the search
// starts from `start` and only lowers its objective on J_s + r I, r = 1e-9
// trace(J_0) / p with J_0 the start's scaled information (design_search.h). Adding
// r moves A = mean 1/lambda_k, and D = exp(mean ln lambda_k), by at most a factor
// 1 + r / lambda_min. The factor 2 on r covers recomputing the start here.
double RidgeSlack(const estimators::DesignScores& design,
                  const estimators::DesignScores& start) {
  const double ridge = 1e-9 * start.scaled_fisher.trace() / estimators::kNumParams;
  const double lambda_min =
      Eigen::SelfAdjointEigenSolver<estimators::ParamMatrix>(design.scaled_fisher)
          .eigenvalues()
          .minCoeff();
  const double slack = 2.0 * ridge / lambda_min;
  EXPECT_LT(slack, 1e-3);  // the ridge is negligible, as design_search.h says
  return slack;
}

// A(design) <= A(start) / (1 - slack): A with the ridge only went down.
void ExpectNoWorseThanItsStart(const std::vector<Eigen::Vector3d>& design,
                               const std::string& start) {
  const estimators::DesignScores d = Scores(design);
  const estimators::DesignScores s = Scores(sim::MakePositionSet(start).directions);
  ASSERT_TRUE(d.identifiable() && s.identifiable());
  EXPECT_LE(d.criteria->a, s.criteria->a / (1.0 - RidgeSlack(d, s))) << start;
}

// The A and D columns of each line of the printed comparison, by set name ("this
// design", "cube26", "fibonacci:12", ...): the name in the first 24 characters,
// then A, then D.
struct Printed {
  double a = 0.0, d = 0.0;
};
std::map<std::string, Printed> PrintedCriteria(const std::string& text) {
  std::map<std::string, Printed> criteria;
  bool table = false;
  for (const std::string& line : Lines(text)) {
    if (line.starts_with("  set ")) {
      table = true;
      continue;
    }
    if (!table || line.size() < 24 || !line.starts_with("  ")) continue;
    std::string name = line.substr(2, 22);
    name.erase(name.find_last_not_of(' ') + 1);
    std::istringstream rest(line.substr(24));
    Printed p;
    if (rest >> p.a >> p.d) criteria[name] = p;
  }
  return criteria;
}
std::map<std::string, double> PrintedA(const std::string& text) {
  std::map<std::string, double> a;
  for (const auto& [name, p] : PrintedCriteria(text)) a[name] = p.a;
  return a;
}

struct Designed {
  std::string text;
  std::string csv;
  std::vector<Eigen::Vector3d> directions;
};

Designed Design(DesignArgs args, const fs::path& dir) {
  args.out_csv = dir / "design.csv";
  args.command_line = "test";
  Designed d;
  d.text = RunDesign(args);
  d.csv = ReadFile(dir / "design.csv");
  d.directions = sim::MakePositionSet((dir / "design.csv").string()).directions;
  return d;
}

// The file holds `count` directions (after its '#' lines and the header x,y,z),
// each of unit norm to rounding (~1e-16: the search normalises, the file holds the
// round-trip text; reading it as a set would normalise it again), and reads back as
// the same set.
void ExpectUnitDirections(const Designed& d, std::size_t count) {
  std::vector<Eigen::Vector3d> written;
  bool header = false;
  for (const std::string& line : Lines(d.csv)) {
    if (line.starts_with("#")) continue;
    if (!header) {
      EXPECT_EQ(line, "x,y,z");
      header = true;
      continue;
    }
    Eigen::Vector3d u;
    char c1 = 0, c2 = 0;
    std::istringstream(line) >> u.x() >> c1 >> u.y() >> c2 >> u.z();
    EXPECT_TRUE(c1 == ',' && c2 == ',') << line;
    EXPECT_NEAR(u.norm(), 1.0, 1e-12) << line;
    written.push_back(u);
  }
  EXPECT_EQ(written.size(), count);
  ASSERT_EQ(d.directions.size(), count);
  for (std::size_t k = 0; k < count && k < written.size(); ++k) {
    EXPECT_TRUE(estimators::IsUnitVector(d.directions[k]));
    EXPECT_LT((d.directions[k] - written[k]).norm(), 1e-12);
  }
}

std::string ErrorOf(const DesignArgs& args, const fs::path& dir) {
  try {
    Design(args, dir);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return "";
}

// The design is written as a positions CSV that a study reads back: N unit
// directions, whose A (recomputed from the file) is the printed one and no worse
// than the lattice the search starts from.
TEST(Design, WritesAPositionsCsvThatStudiesRead) {
  const TempDir dir = FreshTempDir("ps_design");
  DesignArgs args;
  args.count = 12;
  args.starts = 4;
  const Designed d = Design(args, dir);
  ExpectUnitDirections(d, 12);
  const StudyConfig study =
      ParseStudyConfig(Concat({"study: monte_carlo\nname: d\ntrials: 10\nseed: 1\n"
                               "noise_generation: aggregate\nsamples_per_position: 100\n"
                               "sample_rate_hz: 100\npositions: ",
                               (dir / "design.csv").string(), "\n", kAccelerometerYaml}),
                       "design.yaml");
  EXPECT_EQ(study.positions.directions, d.directions);

  const std::map<std::string, double> printed = PrintedA(d.text);
  ASSERT_TRUE(printed.contains("this design")) << d.text;
  ASSERT_TRUE(printed.contains("fibonacci:12")) << d.text;
  const double a = ScoredA(d.directions);
  const double lattice = ScoredA(sim::MakePositionSet("fibonacci:12").directions);
  EXPECT_NEAR(printed.at("this design"), a, kPrintedRelative * a) << d.text;
  EXPECT_NEAR(printed.at("fibonacci:12"), lattice, kPrintedRelative * lattice);
  ExpectNoWorseThanItsStart(d.directions, "fibonacci:12");
  EXPECT_LE(printed.at("this design"), printed.at("fibonacci:12")) << d.text;
}

// At N = 26 the design is compared with the paper's cube26 as well: it does at least
// as well as both the lattice (its start) and cube26 (with these starts and seed;
// cube26 is not a start, so this is what the search found, not a theorem).
TEST(Design, TwentySixPositionsDoNoWorseThanCube26) {
  const TempDir dir = FreshTempDir("ps_design26");
  DesignArgs args;
  args.count = 26;
  args.starts = 2;
  const Designed d = Design(args, dir);
  ExpectUnitDirections(d, 26);
  const std::map<std::string, double> printed = PrintedA(d.text);
  ASSERT_TRUE(printed.contains("cube26")) << d.text;
  ASSERT_TRUE(printed.contains("fibonacci:26")) << d.text;
  const double a = ScoredA(d.directions);
  EXPECT_NEAR(printed.at("this design"), a, kPrintedRelative * a) << d.text;
  ExpectNoWorseThanItsStart(d.directions, "fibonacci:26");
  EXPECT_LE(a, ScoredA(sim::MakePositionSet("cube26").directions));
  EXPECT_LE(printed.at("this design"), printed.at("cube26")) << d.text;
}

// --max-tilt-deg: every direction within the tilt of +z (Cap::Contains allows 1e-9
// on u_z; the CSV's round trip and normalisation add ~1e-16), and no worse than the
// cap's lattice, the search's start.
TEST(Design, KeepsEveryDirectionWithinTheTilt) {
  const TempDir dir = FreshTempDir("ps_design_tilt");
  DesignArgs args;
  args.count = 12;
  args.starts = 4;
  args.max_tilt_deg = 60.0;
  const Designed d = Design(args, dir);
  ExpectUnitDirections(d, 12);
  const double cos_tilt = std::cos(DegToRad(60.0));
  for (const Eigen::Vector3d& u : d.directions) {
    EXPECT_GE(u.z(), cos_tilt - 1e-9) << u.transpose();
  }
  const std::map<std::string, double> printed = PrintedA(d.text);
  ASSERT_TRUE(printed.contains("cap:12:60")) << d.text;
  const double a = ScoredA(d.directions);
  EXPECT_NEAR(printed.at("this design"), a, kPrintedRelative * a) << d.text;
  ExpectNoWorseThanItsStart(d.directions, "cap:12:60");
}

// --reachable: the N best of a given set, each a member of it (the subset search
// returns the candidates themselves; the CSV round trip keeps them to rounding).
TEST(Design, ReachablePicksDistinctMembersOfTheGivenSet) {
  const TempDir dir = FreshTempDir("ps_design_reachable");
  DesignArgs args;
  args.count = 10;
  args.starts = 4;
  args.reachable = "cube26";
  const Designed d = Design(args, dir);
  ExpectUnitDirections(d, 10);
  const std::vector<Eigen::Vector3d> cube = sim::MakePositionSet("cube26").directions;
  std::vector<int> picked(cube.size(), 0);
  for (const Eigen::Vector3d& u : d.directions) {
    int members = 0;
    for (std::size_t k = 0; k < cube.size(); ++k) {
      if ((u - cube[k]).norm() < 1e-12) ++members, ++picked[k];
    }
    EXPECT_EQ(members, 1) << u.transpose();
  }
  for (const int n : picked) EXPECT_LE(n, 1);
  const double a = ScoredA(d.directions);
  EXPECT_NEAR(PrintedA(d.text).at("this design"), a, kPrintedRelative * a) << d.text;
}

// --criterion D: the determinant criterion goes up from the lattice, D(design) >=
// D(start) / (1 + slack), and the printed D is the recomputed one.
TEST(Design, TheDCriterionIsNoWorseThanTheLattice) {
  const TempDir dir = FreshTempDir("ps_design_d");
  DesignArgs args;
  args.count = 12;
  args.starts = 4;
  args.criterion = estimators::DesignCriterion::kD;
  const Designed d = Design(args, dir);
  ExpectUnitDirections(d, 12);
  const estimators::DesignScores design = Scores(d.directions);
  const estimators::DesignScores lattice =
      Scores(sim::MakePositionSet("fibonacci:12").directions);
  ASSERT_TRUE(design.identifiable() && lattice.identifiable());
  EXPECT_GE(design.criteria->d,
            lattice.criteria->d / (1.0 + RidgeSlack(design, lattice)));
  const std::map<std::string, Printed> printed = PrintedCriteria(d.text);
  ASSERT_TRUE(printed.contains("this design")) << d.text;
  EXPECT_NEAR(printed.at("this design").d, design.criteria->d,
              kPrintedRelative * design.criteria->d);
  EXPECT_GE(printed.at("this design").d, printed.at("fibonacci:12").d) << d.text;
}

TEST(Design, BadArgumentsAreConfigErrors) {
  const TempDir dir = FreshTempDir("ps_design_bad");
  DesignArgs args;
  args.count = 12;
  args.starts = 1;
  args.reachable = "six";  // 12 of 6 candidates
  EXPECT_NE(ErrorOf(args, dir).find("design: "), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "design.csv"));
}

// The flags' names parse to their enums; any other name (SPM has no design to search:
// its six faces are fixed) is a parse error that lists the names.
TEST(Design, FlagsParseToTheirEnums) {
  const auto parse = [](const std::string& flags) {
    CLI::App app;
    DesignArgs args;
    AddDesignCommand(app, args);
    app.parse("design --positions 12 " + flags, false);
    return args;
  };
  const DesignArgs d = parse("--criterion D --method mmpm");
  EXPECT_EQ(d.criterion, estimators::DesignCriterion::kD);
  EXPECT_EQ(d.method, DesignMethod::kMmpm);
  EXPECT_EQ(parse("").criterion, estimators::DesignCriterion::kA);
  EXPECT_EQ(parse("--method mspm").method, DesignMethod::kMspm);
  for (const std::string bad : {"--criterion E", "--method spm", "--method 1"}) {
    try {
      parse(bad);
      ADD_FAILURE() << bad << " parsed";
    } catch (const CLI::ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("not in"), std::string::npos) << e.what();
    }
  }
}

// A design the bound calls not identifiable is never recommended: too few positions
// for the nine parameters (MPM: one scalar condition each, 5 < 9), or a reachable set
// that cannot determine them (the six faces: MPM's angles unobservable).
TEST(Design, NeverRecommendsANonIdentifiableDesign) {
  const TempDir dir = FreshTempDir("ps_design_unidentifiable");
  DesignArgs args;
  args.starts = 1;
  args.method = DesignMethod::kMpm;
  args.count = 5;
  const std::string too_few = ErrorOf(args, dir);
  EXPECT_NE(too_few.find("no identifiable 5-position design for mpm"), std::string::npos)
      << too_few;
  args.count = 6;
  args.reachable = "six";
  const std::string faces = ErrorOf(args, dir);
  EXPECT_NE(faces.find("no identifiable 6-position design for mpm"), std::string::npos)
      << faces;
  EXPECT_FALSE(fs::exists(dir / "design.csv"));
}

// Without --out the design is printed, the same file text as --out would write, and
// nothing is written.
TEST(Design, WithoutAnOutputFilePrintsTheDesign) {
  const TempDir dir = FreshTempDir("ps_design_printed");
  DesignArgs args;
  args.starts = 2;
  args.count = 12;
  const Designed written = Design(args, dir);
  args.command_line = "test";  // as Design gives it
  const std::string printed = RunDesign(args);
  EXPECT_NE(printed.find("nothing written"), std::string::npos) << printed;
  EXPECT_TRUE(printed.ends_with(written.csv)) << printed;
}

// The line that follows `name`'s row in the comparison ("" when it is the last).
std::string LineAfter(const std::string& text, const std::string& name) {
  const std::vector<std::string> lines = Lines(text);
  for (std::size_t k = 0; k + 1 < lines.size(); ++k) {
    if (lines[k].starts_with("  " + name + " ")) return lines[k + 1];
  }
  return "";
}

// A named set the tilt limit excludes is marked below its row, with how many of its
// positions tilt further and how far: cube14 has -z (180 deg) and four lower corners
// (125.26 deg) beyond 90 deg, its four side faces at exactly 90 deg within; cube26
// adds four lower edges (135 deg). The cap's lattice is within; without the limit, or
// with 180 deg, nothing is marked.
TEST(Design, NamedSetsBeyondTheTiltAreMarkedOutOfReach) {
  const TempDir dir = FreshTempDir("ps_design_reach");
  DesignArgs args;
  args.starts = 1;
  args.count = 14;
  args.max_tilt_deg = 90.0;
  const std::string text = Design(args, dir).text;
  EXPECT_EQ(LineAfter(text, "cube14"),
            "    out of reach of --max-tilt-deg 90: 5 of its 14 positions tilt further "
            "(to 180 deg)")
      << text;
  EXPECT_EQ(LineAfter(text, "cube26"),
            "    out of reach of --max-tilt-deg 90: 9 of its 26 positions tilt further "
            "(to 180 deg)")
      << text;
  EXPECT_TRUE(LineAfter(text, "fibonacci:14").starts_with("    out of reach")) << text;
  EXPECT_FALSE(LineAfter(text, "cap:14:90").starts_with("    out of reach")) << text;
  args.max_tilt_deg = 130.0;
  EXPECT_EQ(LineAfter(Design(args, dir).text, "cube14"),
            "    out of reach of --max-tilt-deg 130: 1 of its 14 positions tilt further "
            "(to 180 deg)");
  for (const std::optional<double> tilt :
       {std::optional<double>(), std::optional(180.0)}) {
    args.max_tilt_deg = tilt;
    EXPECT_EQ(Design(args, dir).text.find("out of reach"), std::string::npos);
  }
}

// The rows of the printed visiting order: u, roll and pitch [deg] as printed.
struct PrintedPose {
  Eigen::Vector3d u;
  double roll_deg = 0.0, pitch_deg = 0.0;
};
std::vector<PrintedPose> PrintedPoses(const std::string& text) {
  std::vector<PrintedPose> poses;
  for (const std::string& line : Lines(text)) {
    if (!line.starts_with("| ") || line.starts_with("| #")) continue;
    std::vector<std::string> cells;
    std::istringstream row(line.substr(1));
    for (std::string cell; std::getline(row, cell, '|');) cells.push_back(cell);
    PrintedPose p;
    p.u = {std::stod(cells[1]), std::stod(cells[2]), std::stod(cells[3])};
    p.roll_deg = std::stod(cells[4]);
    p.pitch_deg = std::stod(cells[5]);
    poses.push_back(p);
  }
  return poses;
}

// Each position of the design is printed once, in a visiting order that starts
// nearest level and turns less than the CSV's order, with fixture angles that put
// the reference along its u. Tolerances: u is printed to 1e-4 (half a unit 5e-5 per
// component), the angles to 0.01 deg (5e-3 deg = 8.7e-5 rad of half a unit each, so
// u(roll, pitch) moves by at most ~1.8e-4); 3e-4 covers both.
TEST(Design, PrintsFixtureAnglesInANearestNeighbourOrder) {
  const TempDir dir = FreshTempDir("ps_design_order");
  for (const std::optional<double> tilt :
       {std::optional<double>(), std::optional(90.0)}) {
    DesignArgs args;
    args.starts = 2;
    args.count = 12;
    args.max_tilt_deg = tilt;
    const Designed d = Design(args, dir);
    const std::vector<PrintedPose> poses = PrintedPoses(d.text);
    ASSERT_EQ(poses.size(), d.directions.size()) << d.text;
    std::vector<bool> used(d.directions.size(), false);
    for (const PrintedPose& p : poses) {
      const Eigen::Vector3d from_angles = estimators::ReferenceDirectionOf(
          {.roll_rad = DegToRad(p.roll_deg), .pitch_rad = DegToRad(p.pitch_deg)});
      EXPECT_LT((from_angles - p.u).lpNorm<Eigen::Infinity>(), 3e-4) << p.u.transpose();
      std::size_t match = 0;
      while (match < d.directions.size() &&
             (used[match] ||
              (d.directions[match] - p.u).lpNorm<Eigen::Infinity>() > 5.1e-5)) {
        ++match;
      }
      ASSERT_LT(match, d.directions.size())
          << "no design position at " << p.u.transpose();
      used[match] = true;
    }
    for (const Eigen::Vector3d& u : d.directions)
      EXPECT_GE(poses[0].u.z(), u.z() - 5.1e-5);
    const std::regex turns(
        R"(: ([0-9.]+) deg of turns in all, ([0-9.]+) deg in the CSV's order)");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(d.text, m, turns)) << d.text;
    EXPECT_LT(std::stod(m[1]), std::stod(m[2]));
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
