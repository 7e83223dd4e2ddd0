// SPDX-License-Identifier: BSD-3-Clause
// What `mpcal plan` scores each method by and how it sets the turntable: SPM by its
// estimator's own covariance (which the Cramer-Rao bound of its faces understates),
// so that a plan choosing SPM meets its targets in its own Monte Carlo check; the
// gyroscope's rate, the fastest allowed, and its senses, one or both for the least
// time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "estimators/base/units.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/study_yaml.h"
#include "experiments/studies/plan_report.h"
#include "experiments/studies/study_bound.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

using estimators::Method;

StudyConfig Table1() {
  return ParseStudyConfig(
      Concat({Table1Header("plan", 1, 1), kAccelerometerYaml, kGyroscopeYaml}),
      "plan test study");
}

PlanOptions Options(std::vector<std::string> targets, PlanRig rig) {
  PlanOptions options;
  options.rig = rig;
  options.transition_s = 10.0;
  options.remount_s = 10.0;
  for (const std::string& t : targets) options.targets.push_back(ParsePlanTarget(t));
  return options;
}

// The full-noise bound of parameter `index` of the accelerometer in `rows` [SI].
double AccelerometerBound(const std::vector<CrlbRow>& rows, int index) {
  const ParameterLabel label = LabelOf(sim::SensorKind::kAccelerometer, index);
  for (const CrlbRow& row : rows) {
    if (row.sensor == "accelerometer" && row.label.parameter == label.parameter &&
        row.label.axis == label.axis) {
      return *row.crlb_full_noise_std / label.si_to_display;
    }
  }
  ADD_FAILURE() << "no row of " << label.parameter << " " << label.axis;
  return 0.0;
}

// Table 1's accelerometer (4.7 mg a sample) on the six faces: 50 ppm of scale factor
// takes N = (4.7e-3 / 50e-6)^2 / 2 = 4418 samples, where SPM's bias has the std
// 4.7 mg / sqrt(2 N) = 0.050 mg, within 0.06 mg; MSPM is no faster (the same
// scale-factor std), so SPM, the simpler, is chosen. Its printed bias bound is SPM's
// own, sqrt(3) times the Cramer-Rao bound of the faces (to rounding, 1e-12), and its
// Monte Carlo RMS sits on it: n = 2000 fits, relative standard error 1/sqrt(2n) =
// 1.6 %, k = 5 of it for any seed; the RMS is within the target (the bound is 0.83
// of it, 10 standard errors below).
TEST(PlanMethods, ScoresSpmByItsOwnCovarianceAndMeetsTheTargetInItsCheck) {
  for (const PlanRig rig : {PlanRig::kFixture, PlanRig::kTurntable}) {
    SCOPED_TRACE(PlanRigName(rig));
    const PlanOptions options =
        Options({"accelerometer.scale_factor<=50ppm", "accelerometer.bias<=0.06mg"}, rig);
    const Plan plan = MakePlan(Table1(), options, {.trials = 2000, .threads = 2});
    ASSERT_TRUE(plan.reached());
    const PlanChoice& best = plan.result.choices.front();
    ASSERT_EQ(best.candidate.methods.front(), Method::kSixPosition);
    EXPECT_EQ(best.candidate.set_label, "six");
    const std::vector<CrlbRow> crlb = StudyCrlbRows(plan.study);
    double worst_crlb = 0.0;
    for (const int index : options.targets[1].indices) {
      worst_crlb = std::max(worst_crlb, AccelerometerBound(crlb, index));
    }
    EXPECT_NEAR(best.bound_si[1], std::sqrt(3.0) * worst_crlb, 1e-12 * best.bound_si[1]);
    ASSERT_EQ(plan.checks.size(), 2u);
    for (std::size_t t = 0; t < 2; ++t) {
      const TargetCheck& c = plan.checks[t];
      EXPECT_EQ(c.bound_si, best.bound_si[t]) << options.targets[t].text;
      EXPECT_NEAR(c.ratio, 1.0, 5.0 / std::sqrt(2.0 * 2000)) << options.targets[t].text;
      EXPECT_LE(c.rms_si, options.targets[t].limit_si) << options.targets[t].text;
    }
    EXPECT_NE(PlanMarkdown(plan).find("SPM: its estimator's own covariance"),
              std::string::npos);
  }
}

// A bias target alone: SPM needs three times MSPM's samples on the same faces for
// the same bias std (sqrt(3) in std), so MSPM is chosen; SPM's bound at MSPM's dwell
// is sqrt(3) times MSPM's, per axis or for all three.
TEST(PlanMethods, LeavesSpmForABiasTargetThatMspmMeetsSooner) {
  for (const std::string target :
       {"accelerometer.bias<=0.05mg", "accelerometer.bias.y<=0.05mg"}) {
    SCOPED_TRACE(target);
    const PlanOptions options = Options({target}, PlanRig::kFixture);
    const Plan plan = MakePlan(Table1(), options, {.trials = 0, .threads = 1});
    ASSERT_TRUE(plan.reached());
    PlanChoice best = plan.result.choices.front();
    ASSERT_EQ(best.candidate.methods.front(), Method::kKnownOrientationLsq);
    ASSERT_EQ(best.candidate.set_label, "six");
    best.candidate.methods.front() = Method::kSixPosition;
    const std::vector<double> spm =
        TargetBounds(PlanStudy(plan.base, best), options.targets);
    EXPECT_NEAR(spm[0], std::sqrt(3.0) * plan.result.choices.front().bound_si[0],
                1e-12 * spm[0]);
    EXPECT_GT(spm[0], options.targets[0].limit_si);
  }
}

// The rate of a plan's study [deg/s] and whether it turns both ways.
struct Turntable {
  double rate_dps = 0.0;
  bool both = false;
};
Turntable TurntableOf(const StudyConfig& study) {
  const SensorStudyConfig* gyro = FindSensor(study, sim::SensorKind::kGyroscope);
  return {RadToDeg(std::abs(gyro->reference)), gyro->rig.both_directions};
}

const std::vector<std::string> kGyroTargets = {"gyroscope.scale_factor<=300ppm",
                                               "gyroscope.bias<=0.02dps"};

// J = S M S (plan_candidates.h): at twice the rate the scale factors' and angles'
// bounds halve and the biases' stay, to the rounding of the bound's eigen-solve
// (1e-12), under white noise and under drift; so no rate below the fastest is ever
// faster.
TEST(PlanRate, TheBoundFallsAsOneOverTheRateForScaleFactorsAndAngles) {
  const StudyConfig drift =
      LoadStudyConfig(std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/drift.yaml");
  for (const StudyConfig& study : {Table1(), drift}) {
    SCOPED_TRACE(study.name);
    const PlanOptions options = Options({"gyroscope.bias<=1dps"}, PlanRig::kTurntable);
    const StudyConfig base = PlanBaseStudy(study, options);
    PlanCandidate candidate = PlanCandidates(base, options).front();
    PlanChoice at{.candidate = candidate,
                  .samples_per_position = 2000,
                  .total_s = 0.0,
                  .bound_si = {}};
    const std::vector<CrlbRow> slow = StudyEstimatorRows(PlanStudy(base, at));
    at.candidate.turntable_rate_radps *= 2.0;
    const std::vector<CrlbRow> fast = StudyEstimatorRows(PlanStudy(base, at));
    ASSERT_EQ(slow.size(), fast.size());
    for (std::size_t k = 0; k < slow.size(); ++k) {
      const bool bias = slow[k].label.parameter == std::string_view("bias");
      const double ratio = *fast[k].crlb_full_noise_std / *slow[k].crlb_full_noise_std;
      EXPECT_NEAR(ratio, bias ? 1.0 : 0.5, 1e-12)
          << slow[k].label.parameter << " " << slow[k].label.axis;
    }
  }
}

// --max-rate-dps: the plan's rate is the fastest allowed, plan.yaml carries it and its
// senses, and its bound there is the one printed; a faster table never takes longer,
// and a limit a plan meets at is never refused at a higher one.
TEST(PlanRate, TakesTheFastestRateAllowedAndNeverRefusesOne) {
  double previous_s = std::numeric_limits<double>::infinity();
  for (const double max_rate_dps : {15.0, 30.0, 60.0, 120.0}) {
    SCOPED_TRACE(max_rate_dps);
    PlanOptions options = Options(kGyroTargets, PlanRig::kTurntable);
    options.max_rate_radps = DegToRad(max_rate_dps);
    const Plan plan = MakePlan(Table1(), options, {.trials = 0, .threads = 1});
    ASSERT_TRUE(plan.reached());
    const PlanChoice& best = plan.result.choices.front();
    const StudyConfig read_back =
        ParseStudyConfig(WriteStudyYaml(plan.study), "plan.yaml");
    EXPECT_NEAR(TurntableOf(read_back).rate_dps, max_rate_dps, 1e-12 * max_rate_dps);
    EXPECT_EQ(TurntableOf(read_back).both, best.candidate.both_senses);
    EXPECT_EQ(TargetBounds(read_back, options.targets), best.bound_si);
    EXPECT_LE(best.total_s, previous_s);
    previous_s = best.total_s;
    EXPECT_NE(PlanMarkdown(plan).find("the fastest within --max-rate-dps"),
              std::string::npos);
  }
  const Plan study_rate = MakePlan(Table1(), Options(kGyroTargets, PlanRig::kTurntable),
                                   {.trials = 0, .threads = 1});
  EXPECT_DOUBLE_EQ(TurntableOf(study_rate.study).rate_dps, 30.0);
}

// A gyroscope of 100 deg/s full scale (the study's log): the rate stays where every
// reading |(T K u)_a + b_a| fits, (100 - 0.05) / |row a of T| deg/s, at any higher
// --max-rate-dps; the plan is met there, not refused.
TEST(PlanRate, StaysWithinTheGyroscopesFullScale) {
  StudyConfig study = Table1();
  study.log.gyroscope_full_scale_radps = DegToRad(100.0);
  PlanOptions options = Options(kGyroTargets, PlanRig::kTurntable);
  options.max_rate_radps = DegToRad(1000.0);
  const Plan plan = MakePlan(study, options, {.trials = 0, .threads = 1});
  ASSERT_TRUE(plan.reached());
  const SensorStudyConfig& gyro = *FindSensor(plan.study, sim::SensorKind::kGyroscope);
  double largest = 0.0;  // the largest reading over every axis and direction
  for (int a = 0; a < 3; ++a) {
    largest = std::max(largest, std::abs(gyro.reference) * gyro.truth.T().row(a).norm() +
                                    std::abs(gyro.truth.bias()[a]));
  }
  EXPECT_LE(largest, DegToRad(100.0) * (1.0 + 1e-15));
  EXPECT_GT(TurntableOf(plan.study).rate_dps, 99.0);
}

// Turning both ways at N samples a sense has at least the information of one sense
// at 2N (the pair cancels the cross-information of biases and scale factors), so
// without a stop between the senses no set takes longer both ways (beyond one
// sample a visit of rounding: 2 ceil(x / 2) <= x + 1); a long stop makes one sense
// the faster. With a site latitude only both senses are searched.
TEST(PlanSenses, SearchesBothWaysAndOneForTheLeastTime) {
  PlanOptions options = Options(kGyroTargets, PlanRig::kTurntable);
  options.reverse_s = 0.0;
  const StudyConfig base = PlanBaseStudy(Table1(), options);
  const std::vector<PlanCandidate> all = PlanCandidates(base, options);
  for (std::size_t k = 0; k + 1 < all.size(); k += 2) {
    ASSERT_FALSE(all[k].both_senses);
    ASSERT_TRUE(all[k + 1].both_senses);
    ASSERT_EQ(all[k].set_label, all[k + 1].set_label);
    const PlanResult one = SearchPlan(base, {&all[k], 1}, options.targets, options);
    const PlanResult both = SearchPlan(base, {&all[k + 1], 1}, options.targets, options);
    if (one.choices.empty()) continue;
    ASSERT_FALSE(both.choices.empty()) << all[k].set_label;
    const double n = static_cast<double>(all[k].positions.directions.size());
    EXPECT_LE(both.choices.front().total_s, one.choices.front().total_s + n / 819.2)
        << all[k].set_label;
  }
  options.reverse_s = 100.0;
  const Plan slow_reverse = MakePlan(Table1(), options, {.trials = 0, .threads = 1});
  ASSERT_TRUE(slow_reverse.reached());
  EXPECT_FALSE(slow_reverse.result.choices.front().candidate.both_senses);
  EXPECT_FALSE(TurntableOf(slow_reverse.study).both);

  StudyConfig earth = Table1();
  earth.sensors.back().rig.latitude_rad = DegToRad(56.5);
  options.reverse_s = 2.0;
  const Plan plan = MakePlan(earth, options, {.trials = 0, .threads = 1});
  ASSERT_TRUE(plan.reached());
  for (const PlanChoice& c : plan.result.choices) EXPECT_TRUE(c.candidate.both_senses);
  EXPECT_TRUE(TurntableOf(plan.study).both);
  EXPECT_NE(PlanMarkdown(plan).find("both senses at every position"), std::string::npos);
}

}  // namespace
}  // namespace mpcal::experiments::testing
