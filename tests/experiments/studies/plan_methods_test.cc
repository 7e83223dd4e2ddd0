// SPDX-License-Identifier: BSD-3-Clause
// What `mpcal plan` scores each method by and how it sets the turntable: SPM by its
// estimator's own covariance (which the Cramer-Rao bound of its faces understates),
// so that a plan choosing SPM meets its targets in its own Monte Carlo check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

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

}  // namespace
}  // namespace mpcal::experiments::testing
