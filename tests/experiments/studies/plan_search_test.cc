// SPDX-License-Identifier: BSD-3-Clause
// `mpcal plan`'s search and check on [Paper, Table 1]'s sensors: the chosen plan's
// study read back from its YAML has the bound printed, its dwell is the least that
// meets the targets, its Monte Carlo RMS sits on the bound, no named set is faster,
// and a target out of reach is reported as such.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/base/number_format.h"
#include "estimators/base/units.h"
#include "experiments/config/study_yaml.h"
#include "experiments/studies/plan_report.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

StudyConfig Table1(int trials) {
  return ParseStudyConfig(
      Concat({Table1Header("plan", trials, 1), kAccelerometerYaml, kGyroscopeYaml}),
      "plan test study");
}

PlanOptions Options(std::vector<std::string> targets, PlanRig rig = PlanRig::kTurntable) {
  PlanOptions options;
  options.rig = rig;
  options.remount_s = 10.0;
  options.max_total_s = 3600.0;
  for (const std::string& t : targets) options.targets.push_back(ParsePlanTarget(t));
  return options;
}

const std::vector<std::string> kTargets = {"accelerometer.nonorthogonality<=0.01deg",
                                           "accelerometer.bias.x<=0.5mg",
                                           "gyroscope.bias<=0.02dps"};

// One plan for the tests that read it (the design searches take most of its time).
const Plan& TurntablePlan() {
  static const Plan plan =
      MakePlan(Table1(1), Options(kTargets), {.trials = 300, .threads = 2});
  return plan;
}

TEST(MakePlan, ItsStudyReadBackFromYamlHasTheBoundItPrints) {
  const Plan& plan = TurntablePlan();
  ASSERT_TRUE(plan.reached());
  const StudyConfig read_back = ParseStudyConfig(WriteStudyYaml(plan.study), "plan.yaml");
  const std::vector<double> bounds = TargetBounds(read_back, plan.options.targets);
  const std::string text = PlanText(plan);
  for (std::size_t t = 0; t < kTargets.size(); ++t) {
    const PlanTarget& target = plan.options.targets[t];
    EXPECT_LE(bounds[t], target.limit_si) << target.text;
    const std::regex line(
        "  " +
        std::regex_replace(target.text, std::regex(R"([.^$|()\[\]*+?{}\\])"), R"(\$&)") +
        ": bound ([0-9.e+-]+) " + target.unit + "\n");
    std::smatch printed;
    ASSERT_TRUE(std::regex_search(text, printed, line)) << text;
    EXPECT_EQ(printed[1].str(), ReadableNumber(bounds[t] / target.si_per_unit))
        << target.text;
  }
}

TEST(MakePlan, ChoosesTheLeastDwellThatMeetsEveryTarget) {
  const Plan& plan = TurntablePlan();
  ASSERT_TRUE(plan.reached());
  PlanChoice shorter = plan.result.choices.front();
  ASSERT_GT(shorter.samples_per_position, 1);
  shorter.samples_per_position -= 1;
  const std::vector<double> bounds =
      TargetBounds(PlanStudy(plan.base, shorter), plan.options.targets);
  bool misses = false;
  for (std::size_t t = 0; t < bounds.size(); ++t) {
    misses = misses || bounds[t] > plan.options.targets[t].limit_si;
  }
  EXPECT_TRUE(misses);
  for (std::size_t k = 1; k < plan.result.choices.size(); ++k) {
    EXPECT_LE(plan.result.choices[k - 1].total_s, plan.result.choices[k].total_s);
  }
  const PlanChoice& best = plan.result.choices.front();
  EXPECT_DOUBLE_EQ(best.total_s,
                   PlanTotalSeconds(best.candidate.positions.directions.size(),
                                    best.samples_per_position, 819.2, 10.0));
}

// RMS / bound of n = 300 fits has the relative standard error 1/sqrt(2n) = 4.1 %;
// k = 5 of it for any seed. The bound itself meets the target.
TEST(MakePlan, ItsMonteCarloRmsIsWithinSamplingOfTheBoundThatMeetsTheTarget) {
  const Plan& plan = TurntablePlan();
  ASSERT_EQ(plan.checks.size(), kTargets.size());
  for (std::size_t t = 0; t < kTargets.size(); ++t) {
    const TargetCheck& c = plan.checks[t];
    EXPECT_EQ(c.fits, 300);
    EXPECT_NEAR(c.ratio, 1.0, 5.0 / std::sqrt(2.0 * 300)) << kTargets[t];
    EXPECT_LE(c.bound_si, plan.options.targets[t].limit_si) << kTargets[t];
    EXPECT_LT(c.ratio_low, c.ratio);
    EXPECT_GT(c.ratio_high, c.ratio);
  }
}

TEST(MakePlan, IsNeverSlowerThanTheBestNamedSetAtTheSameDwellSearch) {
  const Plan& plan = TurntablePlan();
  ASSERT_TRUE(plan.reached());
  const std::vector<PlanCandidate> all = PlanCandidates(plan.base, plan.options);
  for (const std::string named : {"cube26", "cube14", "fibonacci:14", "fibonacci:26"}) {
    std::vector<PlanCandidate> only;
    for (const PlanCandidate& c : all) {
      if (c.set_label == named) only.push_back(c);
    }
    ASSERT_FALSE(only.empty()) << named;
    const PlanResult r = SearchPlan(plan.base, only, plan.options.targets, plan.options);
    ASSERT_FALSE(r.choices.empty()) << named;
    EXPECT_LE(plan.result.choices.front().total_s, r.choices.front().total_s) << named;
  }
}

TEST(MakePlan, HalvingATargetCostsTimeAndIsPriced) {
  const Plan& plan = TurntablePlan();
  ASSERT_EQ(plan.tightened.size(), kTargets.size());
  for (std::size_t t = 0; t < kTargets.size(); ++t) {
    ASSERT_TRUE(plan.tightened[t].has_value()) << kTargets[t];
    EXPECT_GE(plan.tightened[t]->total_s, plan.result.choices.front().total_s);
    EXPECT_LE(plan.tightened[t]->bound_si[t], 0.5 * plan.options.targets[t].limit_si);
  }
}

TEST(MakePlan, ReportsATargetOutOfReachWithTheClosestItGets) {
  PlanOptions options = Options({"accelerometer.bias<=0.001mg", "gyroscope.bias<=1dps"});
  options.max_total_s = 600.0;
  const Plan plan = MakePlan(Table1(1), options, {.trials = 0, .threads = 1});
  EXPECT_FALSE(plan.reached());
  EXPECT_GT(plan.result.closest_si[0], options.targets[0].limit_si);
  EXPECT_LE(plan.result.closest_si[1], options.targets[1].limit_si);
  const std::string text = UnreachableText(plan);
  EXPECT_NE(text.find("no plan meets the targets"), std::string::npos) << text;
  EXPECT_NE(
      text.find(
          "accelerometer.bias<=0.001mg: not met; alone, the closest any plan gets is"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("gyroscope.bias<=1dps: met alone"), std::string::npos) << text;
}

// By hand the gyroscope is integrated (plan_handheld_test.cc); a fixture has none.
TEST(MakePlan, FindsNoGyroscopeMethodOnAFixture) {
  const Plan plan =
      MakePlan(Table1(1), Options({"gyroscope.bias<=0.02dps"}, PlanRig::kFixture),
               {.trials = 0, .threads = 1});
  EXPECT_FALSE(plan.reached());
  EXPECT_EQ(plan.result.candidates, 0);
  EXPECT_NE(UnreachableText(plan).find("no method of --rig fixture calibrates the "
                                       "gyroscope"),
            std::string::npos);
}

TEST(MakePlan, KeepsEveryPositionWithinTheTiltLimitOnAFixture) {
  PlanOptions options =
      Options({"accelerometer.scale_factor<=100ppm"}, PlanRig::kFixture);
  options.max_tilt_deg = 90.0;
  const Plan plan = MakePlan(Table1(1), options, {.trials = 0, .threads = 1});
  ASSERT_TRUE(plan.reached());
  EXPECT_EQ(plan.study.sensors.size(), 1u);  // the gyroscope has no target
  for (const PlanChoice& c : plan.result.choices) {
    for (const Eigen::Vector3d& u : c.candidate.positions.directions) {
      EXPECT_GE(u.z(), -1e-12) << c.candidate.set_label;
    }
  }
}

// Under drift (bias instability, rate random walk) the bound need not fall with the
// dwell: the plan's is the least meeting the targets, and the norm methods take the
// full weight whose RMS sits on the full-noise bound. Tolerance as above (n = 300).
TEST(MakePlan, UnderDriftMeetsTheTargetsWithTheFullWeight) {
  const StudyConfig drift =
      LoadStudyConfig(std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/drift.yaml");
  const Plan plan =
      MakePlan(drift, Options({"accelerometer.bias<=0.3mg", "gyroscope.bias<=0.05dps"}),
               {.trials = 300, .threads = 2});
  ASSERT_TRUE(plan.reached());
  for (const SensorStudyConfig& s : plan.study.sensors) {
    EXPECT_EQ(s.weighting, s.method == estimators::Method::kNorm ? Weighting::kFull
                                                                 : Weighting::kDiagonal);
  }
  for (std::size_t t = 0; t < plan.checks.size(); ++t) {
    EXPECT_NEAR(plan.checks[t].ratio, 1.0, 5.0 / std::sqrt(2.0 * 300));
    EXPECT_LE(plan.checks[t].bound_si, plan.options.targets[t].limit_si);
  }
  PlanChoice shorter = plan.result.choices.front();
  shorter.samples_per_position -= 1;
  const std::vector<double> bounds =
      TargetBounds(PlanStudy(plan.base, shorter), plan.options.targets);
  EXPECT_TRUE(bounds[0] > plan.options.targets[0].limit_si ||
              bounds[1] > plan.options.targets[1].limit_si);
}

// Under drift the chosen plan's order is searched (swaps from the nearest-neighbour
// order, for the least worst bound / limit): never worse than that order, the same
// positions, its dwell searched again in that order so that it still meets every
// target, and plan.md says what the order did; under white noise nothing is
// searched and plan.md says the order does not matter.
TEST(MakePlan, SearchesTheOrderUnderDriftAndSaysWhetherItMattered) {
  const StudyConfig drift =
      LoadStudyConfig(std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/drift.yaml");
  const Plan plan =
      MakePlan(drift, Options({"accelerometer.bias<=0.3mg", "gyroscope.bias<=0.05dps"}),
               {.trials = 0, .threads = 1});
  ASSERT_TRUE(plan.reached());
  const PlanOrder& order = plan.order;
  EXPECT_TRUE(order.searched);
  EXPECT_LE(order.found, order.listed);
  const PlanChoice& best = plan.result.choices.front();
  const std::vector<double> bounds = TargetBounds(plan.study, plan.options.targets);
  for (std::size_t t = 0; t < bounds.size(); ++t) {
    EXPECT_LE(bounds[t], plan.options.targets[t].limit_si) << t;
    EXPECT_EQ(bounds[t], best.bound_si[t]) << t;
  }
  const std::vector<PlanCandidate> all = PlanCandidates(plan.base, plan.options);
  const auto same = std::find_if(all.begin(), all.end(), [&](const PlanCandidate& c) {
    return c.set_label == best.candidate.set_label && c.methods == best.candidate.methods;
  });
  ASSERT_NE(same, all.end());
  const std::vector<Eigen::Vector3d>& visited = best.candidate.positions.directions;
  ASSERT_EQ(visited.size(), same->positions.directions.size());
  for (const Eigen::Vector3d& u : same->positions.directions) {
    EXPECT_NE(std::find(visited.begin(), visited.end(), u), visited.end());
  }
  EXPECT_NE(PlanMarkdown(plan).find("Order: under drift the order changes the bound"),
            std::string::npos);
  EXPECT_NE(PlanMarkdown(TurntablePlan())
                .find("Order: under white noise the order does "
                      "not change the bound"),
            std::string::npos);
  EXPECT_FALSE(TurntablePlan().order.searched);
}

TEST(PlanBaseStudy, RefusesATargetOfASensorTheStudyLacks) {
  const StudyConfig accelerometer_only = ParseStudyConfig(
      Concat({Table1Header("plan", 1, 1), kAccelerometerYaml}), "plan test study");
  EXPECT_THROW(PlanBaseStudy(accelerometer_only, Options({"gyroscope.bias<=0.02dps"})),
               ConfigError);
}

// A change of position is a remount on a turntable and a transition on a fixture or
// by hand (plan_candidates.h): each rig's time and its drift model (the study's
// transition_s) take its own, and the other flag changes nothing.
TEST(MakePlan, EachRigChangesPositionByItsOwnMove) {
  const std::vector<std::string> targets = {"accelerometer.bias<=0.5mg"};
  for (const PlanRig rig : {PlanRig::kTurntable, PlanRig::kFixture, PlanRig::kHandheld}) {
    SCOPED_TRACE(PlanRigName(rig));
    PlanOptions options = Options(targets, rig);
    const bool remounts = rig == PlanRig::kTurntable;
    options.remount_s = remounts ? 3.0 : 1000.0;
    options.transition_s = remounts ? 1000.0 : 3.0;
    EXPECT_EQ(RemountsBetweenPositions(rig), remounts);
    const Plan plan = MakePlan(Table1(1), options, {.trials = 0, .threads = 1});
    ASSERT_TRUE(plan.reached());
    const PlanChoice& best = plan.result.choices.front();
    EXPECT_DOUBLE_EQ(best.total_s,
                     PlanTotalSeconds(best.candidate.positions.directions.size(),
                                      best.samples_per_position, 819.2, 3.0));
    EXPECT_EQ(plan.study.transition_s, 3.0);
    const std::string md = PlanMarkdown(plan);
    EXPECT_NE(md.find(remounts ? " remounts of 3 s" : " transitions of 3 s"),
              std::string::npos)
        << md;
    EXPECT_NE(PlanText(plan).find(remounts ? "(a remount of 3 s between positions"
                                           : "(a transition of 3 s between positions"),
              std::string::npos);
  }
}

// --yield 95 of six accelerometer parameters (three biases, three angles): each
// 1-sigma at most L / z with z = Phi^-1((1 + 0.95^(1/6)) / 2) = 2.6310 (to 1e-4:
// the table's rounding), the targets as the plan's spec, and the check's yield with
// its exact interval. By Sidak's inequality the sensors' yield is at least 95 %, so
// the interval of 300 trials (a 95 % one) reaches 95 % unless the plan misses it.
TEST(MakePlan, MeetsAYieldAndChecksItWithItsExactInterval) {
  PlanOptions options =
      Options({"accelerometer.bias<=0.1mg", "accelerometer.nonorthogonality<=0.01deg"});
  options.yield_pct = 95.0;
  const Plan plan = MakePlan(Table1(1), options, {.trials = 300, .threads = 2});
  ASSERT_TRUE(plan.reached());
  for (std::size_t t = 0; t < 2; ++t) {
    const double limit_si = options.targets[t].limit_si;
    EXPECT_NEAR(plan.sigma_targets[t].limit_si * 2.6310, limit_si, 1e-4 * limit_si);
    EXPECT_LE(plan.result.choices.front().bound_si[t], plan.sigma_targets[t].limit_si);
  }
  const SensorStudyConfig& accelerometer = plan.study.sensors.front();
  for (int j = 0; j < estimators::kNumParams; ++j) {
    const auto& limit = accelerometer.spec[static_cast<std::size_t>(j)];
    EXPECT_EQ(limit.has_value(), j >= 3) << j;  // the biases and the angles
    if (limit) {
      EXPECT_EQ(*limit, options.targets[j < 6 ? 0 : 1].limit_si) << j;
    }
  }
  const StudyConfig read_back = ParseStudyConfig(WriteStudyYaml(plan.study), "plan.yaml");
  EXPECT_EQ(read_back.sensors.front().spec, accelerometer.spec);
  ASSERT_EQ(plan.yields.size(), 1u);
  const YieldCheck& y = plan.yields.front();
  EXPECT_EQ(y.trials, 300);
  const Yield exact = BinomialYield(y.within, y.trials);
  EXPECT_EQ(y.yield.pct, exact.pct);
  EXPECT_EQ(y.yield.ci_low_pct, exact.ci_low_pct);
  EXPECT_GE(y.yield.ci_high_pct, 95.0);
  EXPECT_NE(
      PlanText(plan).find("yield of the accelerometer: " + std::to_string(y.within) +
                          " of 300 trials within every target"),
      std::string::npos)
      << PlanText(plan);
  EXPECT_NE(PlanMarkdown(plan).find("Yield: at least 95 %"), std::string::npos);
}

// The 1-sigma limits of a yield: one limited parameter takes Phi^-1((1 + Y) / 2)
// (1.95996 for 95 %), six of two targets of one sensor each Y^(1/6), another
// sensor's its own; no yield leaves the targets as they are.
TEST(SigmaTargets, ShareTheMissAmongASensorsLimitedParameters) {
  const std::vector<PlanTarget> targets = {ParsePlanTarget("accelerometer.bias.x<=1mg")};
  EXPECT_NEAR(SigmaTargets(targets, 95.0)[0].limit_si * 1.959964, targets[0].limit_si,
              1e-6 * targets[0].limit_si);
  EXPECT_EQ(SigmaTargets(targets, std::nullopt)[0].limit_si, targets[0].limit_si);
  const std::vector<PlanTarget> three = {
      ParsePlanTarget("accelerometer.bias<=1mg"),
      ParsePlanTarget("accelerometer.scale_factor<=50ppm"),
      ParsePlanTarget("gyroscope.bias.z<=0.01dps")};
  const std::vector<PlanTarget> sigma = SigmaTargets(three, 99.0);
  // Phi^-1((1 + 0.99^(1/6)) / 2) = 3.1428 (to 1e-4); the gyroscope's one: 2.5758.
  EXPECT_NEAR(sigma[0].limit_si * 3.1428, three[0].limit_si, 1e-4 * three[0].limit_si);
  EXPECT_NEAR(sigma[1].limit_si * 3.1428, three[1].limit_si, 1e-4 * three[1].limit_si);
  EXPECT_NEAR(sigma[2].limit_si * 2.5758, three[2].limit_si, 1e-4 * three[2].limit_si);
}

}  // namespace
}  // namespace mpcal::experiments::testing
