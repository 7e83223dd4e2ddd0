// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/design_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numeric>
#include <sstream>
#include <vector>

#include "estimators/base/activity.h"
#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "estimators/design/design_search.h"
#include "estimators/design/fixture_pose.h"
#include "experiments/commands/internal/flag_choices.h"
#include "experiments/output/fixture_table.h"
#include "experiments/output/output_folder.h"
#include "sim/position_set.h"

namespace mpcal::experiments {

std::string_view CriterionName(estimators::DesignCriterion criterion) {
  return criterion == estimators::DesignCriterion::kA ? "A" : "D";
}

std::string_view DesignMethodName(DesignMethod method) {
  switch (method) {
    case DesignMethod::kMmpm:
      return "mmpm";
    case DesignMethod::kMspm:
      return "mspm";
    case DesignMethod::kMpm:
      break;
  }
  return "mpm";
}

namespace {

// The scale of the problem only sets the printed bounds, not the ranking of designs
// (the criteria are scaled, design_scores.h): the Table 1 accelerometer.
constexpr double kK = kStandardGravityMps2;
constexpr double kSigma = 4.7e-3 * kStandardGravityMps2;
constexpr int kSamples = 4100;

estimators::DesignProblem Problem(const DesignArgs& args) {
  estimators::DesignProblem p;
  p.method = args.method == DesignMethod::kMspm ? estimators::Method::kKnownOrientationLsq
                                                : estimators::Method::kNorm;
  p.criterion = args.criterion;
  p.count = args.count;
  p.K = kK;
  p.sigma = kSigma;
  p.samples_per_position = kSamples;
  p.max_tilt_deg = args.max_tilt_deg;
  return p;
}

std::string Criterion(const estimators::DesignScores& s,
                      estimators::DesignCriterion which) {
  if (!s.criteria) return "not identifiable (" + std::to_string(s.rank) + ")";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g",
                which == estimators::DesignCriterion::kA ? s.criteria->a : s.criteria->d);
  return buffer;
}

// The named sets the design is compared with: those of the same size, cube26, and
// with a tilt limit the Fibonacci lattice of the reachable cap.
std::vector<std::string> Baselines(int count, std::optional<double> max_tilt_deg) {
  std::vector<std::string> names = {"cube26"};
  if (max_tilt_deg && *max_tilt_deg >= 1.0) {
    names.push_back("cap:" + std::to_string(count) + ":" +
                    std::to_string(static_cast<int>(*max_tilt_deg)));
  }
  for (const char* n : {"six", "corners8", "edges12", "cube14", "cube18", "cube20"}) {
    if (sim::MakePositionSet(n).directions.size() == static_cast<std::size_t>(count)) {
      names.push_back(n);
    }
  }
  names.push_back("fibonacci:" + std::to_string(count));
  return names;
}

std::string Line(const std::string& name, const estimators::DesignScores& s) {
  char buffer[200];
  std::snprintf(buffer, sizeof buffer, "  %-22s %-26s %-26s %s\n", name.c_str(),
                Criterion(s, estimators::DesignCriterion::kA).c_str(),
                Criterion(s, estimators::DesignCriterion::kD).c_str(),
                s.criteria ? ReadableNumber(s.criteria->condition_number).c_str() : "-");
  return buffer;
}

// Why the named set is out of reach of --max-tilt-deg, "" when it is within: the
// positions whose tilt (the angle of u from +z, design_search.h) exceeds it. The
// search never proposes such a set, so its scores are no alternative on this rig.
std::string ReachNote(const sim::PositionSet& set, std::optional<double> max_tilt_deg) {
  if (!max_tilt_deg) return "";
  int beyond = 0;
  double widest_deg = 0.0;
  for (const Eigen::Vector3d& u : set.directions) {
    const double tilt_deg =
        RadToDeg(std::acos(std::clamp(u.normalized().z(), -1.0, 1.0)));
    widest_deg = std::max(widest_deg, tilt_deg);
    if (tilt_deg > *max_tilt_deg + 1e-9) ++beyond;  // 1e-9 deg: acos's rounding
  }
  if (beyond == 0) return "";
  return "    out of reach of --max-tilt-deg " + NumberText(*max_tilt_deg) + ": " +
         std::to_string(beyond) + " of its " + std::to_string(set.directions.size()) +
         " positions tilt further (to " + ReadableNumber(widest_deg) + " deg)\n";
}

// The design's positions in the nearest-neighbour visiting order, with the fixture
// angles of each (output/fixture_table.h), and its turns against the listed order's.
std::string VisitingOrder(const std::vector<Eigen::Vector3d>& directions) {
  const std::vector<int> order = estimators::NearestNeighbourOrder(directions);
  std::vector<int> listed(directions.size());
  std::iota(listed.begin(), listed.end(), 0);
  std::vector<Eigen::Vector3d> visited;
  for (const int k : order) visited.push_back(directions[k]);
  return "\nA visiting order, nearest neighbour (from the position nearest level, each "
         "next the nearest one not yet visited): " +
         ReadableNumber(RadToDeg(estimators::TotalTurnRad(directions, order))) +
         " deg of turns in all, " +
         ReadableNumber(RadToDeg(estimators::TotalTurnRad(directions, listed))) +
         " deg in the CSV's order.\n" + FixtureConvention() + "\n\n" +
         FixtureTable(visited);
}

// The flags' ranges, for a caller that did not go through CLI11.
void CheckDesignArgs(const DesignArgs& args) {
  const auto fail = [](const std::string& what) { throw ConfigError("design: " + what); };
  if (args.count < 1 || args.count > kMaxDesignPositions) {
    fail("positions " + std::to_string(args.count) + " must be in [1, " +
         std::to_string(kMaxDesignPositions) + "]");
  }
  if (args.starts < 1 || args.starts > kMaxDesignStarts) {
    fail("starts " + std::to_string(args.starts) + " must be in [1, " +
         std::to_string(kMaxDesignStarts) + "]");
  }
  if (args.seed > static_cast<std::uint64_t>(kMaxSeed)) {
    fail("seed " + std::to_string(args.seed) + " must be in [0, " +
         std::to_string(kMaxSeed) + "]");
  }
  if (args.max_tilt_deg &&
      !(*args.max_tilt_deg >= kMinTiltDeg && *args.max_tilt_deg <= kMaxTiltDeg)) {
    fail("max_tilt_deg " + NumberText(*args.max_tilt_deg) + " must be in [1, 180]");
  }
}

}  // namespace

estimators::DesignSearchResult SearchDesign(const DesignArgs& args) {
  CheckDesignArgs(args);
  const estimators::DesignProblem problem = Problem(args);
  estimators::DesignSearchOptions options;
  options.starts = args.starts;
  options.seed = args.seed;
  estimators::DesignSearchResult best;
  const Activity activity("searching the best design (--positions " +
                          std::to_string(args.count) + ", --starts " +
                          std::to_string(args.starts) + ")");
  try {
    best = args.reachable.empty()
               ? estimators::OptimizeDesign(problem, options)
               : estimators::SelectDesignSubset(
                     problem, sim::MakePositionSet(args.reachable).directions, options);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("design: ") + e.what());
  }
  if (!best.scores.criteria) {
    throw ConfigError(
        "design: no identifiable " + std::to_string(args.count) +
        "-position design for " + std::string(DesignMethodName(args.method)) +
        " was found (the best has " + "rank " + std::to_string(best.scores.rank) +
        " of " + std::to_string(estimators::kNumParams) +
        "): give more --positions, or a wider --max-tilt-deg or "
        "--reachable set; nothing was written");
  }
  return best;
}

std::string DesignCsv(const DesignArgs& args,
                      const estimators::DesignSearchResult& best) {
  std::ostringstream how;
  how << "made by: " << args.command_line << "\n"
      << CriterionName(args.criterion) << "-criterion "
      << Criterion(best.scores, args.criterion)
      << " (scaled information, estimators/design/design_scores.h), method "
      << DesignMethodName(args.method);
  return sim::PositionSetCsv(best.directions, how.str());
}

std::string RunDesign(const DesignArgs& args) {
  const estimators::DesignProblem problem = Problem(args);
  const auto begin = std::chrono::steady_clock::now();
  const estimators::DesignSearchResult best = SearchDesign(args);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  const std::string csv = DesignCsv(args, best);
  if (!args.out_csv.empty()) {
    const std::filesystem::path inputs[] = {args.reachable};
    RefuseInputAsOutput(args.out_csv, inputs);
    EnsureDirectory(args.out_csv.parent_path().empty() ? "."
                                                       : args.out_csv.parent_path());
    WriteFileAtomically(args.out_csv, csv);
  }

  std::ostringstream text;
  text << "best " << args.count << "-position design for "
       << DesignMethodName(args.method) << " (" << CriterionName(args.criterion)
       << "-criterion";
  if (args.max_tilt_deg) text << ", tilt <= " << NumberText(*args.max_tilt_deg) << " deg";
  if (!args.reachable.empty()) text << ", from " << args.reachable;
  text
      << "), found in " << ReadableNumber(seconds) << " s (" << best.evaluations
      << " designs evaluated, "
      << std::llround(static_cast<double>(best.evaluations) / std::max(seconds, 1e-9))
      << " per s); "
      << (args.out_csv.empty() ? "no --out: nothing written (the design is below)"
                               : "wrote " + args.out_csv.string())
      << "\n\n"
      << "  set                    A (smaller is better)      D (larger is better)       "
         "condition\n"
      << Line("this design", best.scores);
  for (const std::string& name : Baselines(args.count, args.max_tilt_deg)) {
    const sim::PositionSet set = sim::MakePositionSet(name);
    const estimators::Design design{set.directions, kK, kSigma, kSamples};
    text << Line(name, estimators::ScoreDesign(problem.method, problem.truth, design,
                                               problem.scoring))
         << ReachNote(set, args.max_tilt_deg);
  }
  text << VisitingOrder(best.directions);
  if (args.out_csv.empty()) {
    text << "\n" << csv;
  } else {
    text << "\nUse it with positions: " << args.out_csv.string() << "\n";
  }
  return text.str();
}

CLI::App* AddDesignCommand(CLI::App& app, DesignArgs& args) {
  CLI::App* design = app.add_subcommand(
      "design",
      "search the N positions that minimise the A- or maximise the D-criterion "
      "of a method's information; writes a positions CSV and compares it with "
      "cube26 and the named sets of N");
  design->add_option("--positions", args.count, "number of positions N")
      ->required()
      ->transform(IntegerInRange(1, kMaxDesignPositions));
  WithChoices(
      design->add_option("--criterion", args.criterion,
                         "A (trace of the bound) or D (determinant of the information)"),
      NamedChoices({estimators::DesignCriterion::kA, estimators::DesignCriterion::kD},
                   CriterionName));
  WithChoices(
      design->add_option("--method", args.method, "mpm, mmpm (norm methods) or mspm"),
      NamedChoices({DesignMethod::kMpm, DesignMethod::kMmpm, DesignMethod::kMspm},
                   DesignMethodName));
  design
      ->add_option("--max-tilt-deg", args.max_tilt_deg,
                   "reachable tilt of the reference from +z (90: the rig cannot turn the "
                   "sensor upside down)")
      ->check(CLI::Range(kMinTiltDeg, kMaxTiltDeg));
  design->add_option("--reachable", args.reachable,
                     "choose the N best of these orientations: a set name (e.g. "
                     "cube26) or a positions CSV (x,y,z)");
  design->add_option("--starts", args.starts, "search starts (default 32)")
      ->transform(IntegerInRange(1, kMaxDesignStarts));
  design->add_option("--seed", args.seed, "seed of the random starts (default 1)")
      ->transform(IntegerInRange(0, kMaxSeed));
  design
      ->add_option("--out", args.out_csv,
                   "output CSV; without it the design is printed and nothing is written")
      ->check(NonEmpty());
  return design;
}

int DesignCommand(const DesignArgs& args) {
  std::cout << RunDesign(args);
  return kExitOk;
}

}  // namespace mpcal::experiments
