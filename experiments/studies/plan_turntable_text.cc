// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/plan_turntable_text.h"

#include <cmath>

#include "estimators/base/number_format.h"
#include "estimators/base/units.h"

namespace mpcal::experiments {
namespace {

std::string Seconds(double s) { return ReadableNumber(s) + " s"; }

// How the rate was chosen (plan_candidates.h PlanTurntableRate).
std::string RateRule(const Plan& plan) {
  if (!plan.options.max_rate_radps) return "the study's turntable_rate_dps";
  return "the fastest within --max-rate-dps " +
         ReadableNumber(RadToDeg(*plan.options.max_rate_radps)) +
         (plan.base.log.gyroscope_full_scale_radps
              ? " and the gyroscope's full scale (log.gyroscope_full_scale_dps)"
              : "") +
         ", as the bound never rises with the rate";
}

}  // namespace

std::string TurntableWords(const PlanChoice& choice) {
  if (choice.candidate.turntable_rate_radps == 0.0) return "";
  return " at " + ReadableNumber(RadToDeg(choice.candidate.turntable_rate_radps)) +
         " deg/s" + (choice.candidate.both_senses ? ", both senses" : ", one sense");
}

std::string TurntableProcedure(const Plan& plan, const PlanChoice& best) {
  const SensorStudyConfig* gyro = FindSensor(plan.study, sim::SensorKind::kGyroscope);
  if (gyro == nullptr || gyro->integration) return "";  // by hand: no turntable
  const double rate_dps = RadToDeg(gyro->reference);
  const std::string sense = rate_dps > 0 ? "counter-clockwise" : "clockwise";
  const std::string other = rate_dps > 0 ? "clockwise" : "counter-clockwise";
  const std::string samples = std::to_string(best.samples_per_position) + " samples";
  return "Turntable: " + ReadableNumber(std::abs(rate_dps)) + " deg/s, " +
         RateRule(plan) + "; " +
         (best.candidate.both_senses
              ? "both senses at every position: first " + sense + " (" + samples +
                    "), then stopped and turned " + other + " (" + samples + ") after " +
                    Seconds(plan.options.reverse_s)
              : sense + " at every position") +
         ", seen from above (the sense of turntable_rate_dps: positive about the "
         "table's up axis); record the samples while it turns at that constant rate.\n";
}

}  // namespace mpcal::experiments
