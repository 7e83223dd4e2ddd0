// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/plan_search.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <utility>

#include "estimators/design/order_search.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/studies/sensor_setup.h"
#include "experiments/studies/study_bound.h"
#include "sim/mean_covariance.h"
#include "sim/position_set.h"

namespace mpcal::experiments {
namespace {

using estimators::Method;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

bool Meets(std::span<const double> bounds, std::span<const PlanTarget> targets) {
  for (std::size_t t = 0; t < targets.size(); ++t) {
    if (!(bounds[t] <= targets[t].limit_si)) return false;
  }
  return true;
}

// Every parameter each sensor's method estimates is observable (what a run checks
// before its first trial, point_runner.h), also those no target names.
bool Identifiable(const StudyConfig& study) {
  return std::all_of(study.sensors.begin(), study.sensors.end(), [&](const auto& s) {
    return UnobservableNames(SensorCrlb(study, s)).empty();
  });
}

// The most samples per visit within max_total_s (0: not one): T of the header
// solved for N.
int MostSamples(const StudyConfig& base, const PlanCandidate& candidate,
                const PlanOptions& options) {
  const double n = static_cast<double>(candidate.positions.directions.size());
  const double v = SensesOf(candidate);
  const double dwell_s = (options.max_total_s - StartSeconds(base) -
                          (n - 1.0) * BetweenPositionsSeconds(base, options) -
                          n * (v - 1.0) * options.reverse_s) /
                         (n * v);
  return static_cast<int>(std::clamp(std::floor(dwell_s * base.sample_rate_hz), 0.0,
                                     static_cast<double>(INT_MAX)));
}

// The dwell's bounds of one candidate.
class DwellBounds {
 public:
  DwellBounds(const StudyConfig& base, const PlanCandidate& candidate,
              std::span<const PlanTarget> targets)
      : base_(base), candidate_(candidate), targets_(targets) {}

  PlanChoice At(int samples) const {
    PlanChoice choice{.candidate = candidate_,
                      .samples_per_position = samples,
                      .total_s = 0.0,
                      .bound_si = {}};
    choice.bound_si = TargetBounds(PlanStudy(base_, choice), targets_);
    return choice;
  }
  bool Meets(const PlanChoice& choice) const {
    return experiments::Meets(choice.bound_si, targets_);
  }

  // The least dwell in (low, high] that meets, `high` meeting and `low` not (0: no
  // dwell), by bisection: it takes the bound to fall with N in between.
  PlanChoice Bisect(int low, PlanChoice high) const {
    while (high.samples_per_position - low > 1) {
      const int mid = low + (high.samples_per_position - low) / 2;
      PlanChoice at = At(mid);
      if (Meets(at)) {
        high = std::move(at);
      } else {
        low = mid;
      }
    }
    return high;
  }

 private:
  const StudyConfig& base_;
  const PlanCandidate& candidate_;
  std::span<const PlanTarget> targets_;
};

void TakeClosest(const PlanChoice& choice, std::vector<double>& closest) {
  for (std::size_t t = 0; t < closest.size(); ++t) {
    closest[t] = std::min(closest[t], choice.bound_si[t]);
  }
}

// White noise: sigma_t(N) = sigma_t(most) sqrt(most / N) gives the least N, which is
// checked (with N - 1) and bisected when the bound's rounding moved it.
std::optional<PlanChoice> WhiteLeastDwell(const DwellBounds& dwell, PlanChoice at_most,
                                          std::span<const PlanTarget> targets,
                                          std::vector<double>& closest) {
  TakeClosest(at_most, closest);
  if (!dwell.Meets(at_most)) return std::nullopt;
  double ratio = 0.0;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    ratio = std::max(ratio, at_most.bound_si[t] / targets[t].limit_si);
  }
  const int most = at_most.samples_per_position;
  const int guess = std::clamp(
      static_cast<int>(std::ceil(static_cast<double>(most) * ratio * ratio)), 1, most);
  int low = 0;
  PlanChoice high = std::move(at_most);
  for (const int trial : {guess, guess - 1}) {
    if (trial <= low || trial >= high.samples_per_position) continue;
    PlanChoice at = dwell.At(trial);
    if (dwell.Meets(at)) {
      high = std::move(at);
    } else {
      low = trial;
    }
  }
  return dwell.Bisect(low, std::move(high));
}

// Under drift the bound need not fall with N (drift grows with the dwell): the
// octaves N = most, most/2, ... 1 (rounded up), the least that meets, then bisected
// down to the next octave.
std::optional<PlanChoice> DriftLeastDwell(const DwellBounds& dwell, PlanChoice at_most,
                                          std::vector<double>& closest) {
  std::optional<PlanChoice> least;
  int below = 0;
  for (PlanChoice at = std::move(at_most);;) {
    TakeClosest(at, closest);
    const int n = at.samples_per_position;
    if (dwell.Meets(at)) {
      least = std::move(at);
      below = 0;
    } else if (least && below == 0) {
      below = n;
    }
    if (n == 1) break;
    at = dwell.At((n + 1) / 2);
  }
  if (!least) return std::nullopt;
  return dwell.Bisect(below, std::move(*least));
}

// The integration's bound is not the white 1/sqrt(N) (the motions carry the scale
// factors' information, whatever the dwell; the rests the bias and directions):
// bisected on the bound over (0, most]. It falls with N up to a plateau: checked with
// `mpcal crlb --set samples_per_position=N` on experiments/configs/log_imu.yaml's
// sensors and motion (5 deg wobble, 30 deg twist, 10 % jitter) on fibonacci:10,
// fibonacci:14, cube14 and fibonacci:26, N = 1, 4, .. 148, 200, 400, .. 4000, 5000,
// 7500, .. 30000: none of the twelve bounds rose by more than the last of its four
// printed digits (4e-4 relative, where the scale factors and angles have levelled
// off, past N = 3000). So the dwell found meets every target, and is the least to
// within that wobble (plan_handheld_test.cc keeps a sweep of it).
std::optional<PlanChoice> IntegrationLeastDwell(const DwellBounds& dwell,
                                                PlanChoice at_most,
                                                std::vector<double>& closest) {
  TakeClosest(at_most, closest);
  if (!dwell.Meets(at_most)) return std::nullopt;
  return dwell.Bisect(0, std::move(at_most));
}

bool Drifts(const StudyConfig& study) {
  return std::any_of(study.sensors.begin(), study.sensors.end(), [&](const auto& s) {
    return sim::CorrelatesPositions(PerSampleNoise(s, study.sample_rate_hz));
  });
}

// The candidate at its least dwell meeting every target, or nothing; `closest` takes
// the bounds of the dwells evaluated within the time limit.
std::optional<PlanChoice> LeastDwell(const StudyConfig& base,
                                     const PlanCandidate& candidate,
                                     std::span<const PlanTarget> targets,
                                     const PlanOptions& options,
                                     std::vector<double>& closest) {
  const int most = MostSamples(base, candidate, options);
  if (most < 1) return std::nullopt;
  const DwellBounds dwell(base, candidate, targets);
  PlanChoice at_most = dwell.At(most);
  if (!Identifiable(PlanStudy(base, at_most))) return std::nullopt;
  std::optional<PlanChoice> least;
  if (candidate.integration) {
    least = IntegrationLeastDwell(dwell, std::move(at_most), closest);
  } else if (Drifts(base)) {
    least = DriftLeastDwell(dwell, std::move(at_most), closest);
  } else {
    least = WhiteLeastDwell(dwell, std::move(at_most), targets, closest);
  }
  if (least) {
    least->total_s = PlanTotalSeconds(
        candidate.positions.directions.size(), least->samples_per_position,
        base.sample_rate_hz, BetweenPositionsSeconds(base, options),
        {.senses = SensesOf(candidate), .reverse_s = options.reverse_s},
        StartSeconds(base));
  }
  return least;
}

// f(p) of the header: the worst target's bound over its limit.
double WorstRatio(std::span<const double> bounds, std::span<const PlanTarget> targets) {
  double worst = 0.0;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    worst = std::max(worst, bounds[t] / targets[t].limit_si);
  }
  return worst;
}

}  // namespace

PlanOrder SearchPlanOrder(const StudyConfig& base, PlanChoice& choice,
                          std::span<const PlanTarget> targets,
                          const PlanOptions& options) {
  PlanOrder result;
  if (choice.candidate.integration || !Drifts(base)) return result;
  result.searched = true;
  const std::vector<Eigen::Vector3d>& listed = choice.candidate.positions.directions;
  const auto reordered = [&](std::span<const int> order) {
    PlanChoice c = choice;
    std::vector<Eigen::Vector3d> directions;
    for (const int k : order) directions.push_back(listed[static_cast<std::size_t>(k)]);
    c.candidate.positions = sim::MakePositionSet(directions);
    return c;
  };
  const auto f = [&](std::span<const int> order) {
    return WorstRatio(TargetBounds(PlanStudy(base, reordered(order)), targets), targets);
  };
  estimators::OrderSearchOptions search_options;
  search_options.random_orders = 0;  // the searched order alone
  const estimators::OrderSearchResult search =
      estimators::SearchOrder(static_cast<int>(listed.size()), f, search_options);
  result.listed = search.listed.value;
  result.found = search.searched.value;
  result.swaps = search.swaps;
  if (search.swaps == 0) return result;
  const PlanCandidate candidate = reordered(search.searched.order).candidate;
  std::vector<double> closest(targets.size(), kInfinity);
  if (auto again = LeastDwell(base, candidate, targets, options, closest);
      again && again->total_s <= choice.total_s) {
    choice = std::move(*again);
    result.adopted = true;
  }
  return result;
}

double PlanTotalSeconds(std::size_t positions, int samples_per_position,
                        double sample_rate_hz, double between_s, PlanSenses senses,
                        double start_s) {
  const double n = static_cast<double>(positions);
  const double v = senses.senses;
  return start_s + n * v * samples_per_position / sample_rate_hz + (n - 1.0) * between_s +
         n * (v - 1.0) * senses.reverse_s;
}

PlanResult SearchPlan(const StudyConfig& base, std::span<const PlanCandidate> candidates,
                      std::span<const PlanTarget> targets, const PlanOptions& options) {
  PlanResult result;
  result.closest_si.assign(targets.size(), kInfinity);
  result.candidates = static_cast<int>(candidates.size());
  for (const PlanCandidate& candidate : candidates) {
    if (auto choice = LeastDwell(base, candidate, targets, options, result.closest_si)) {
      result.choices.push_back(std::move(*choice));
    }
  }
  std::stable_sort(
      result.choices.begin(), result.choices.end(),
      [](const PlanChoice& a, const PlanChoice& b) { return a.total_s < b.total_s; });
  return result;
}

StudyConfig PlanStudy(const StudyConfig& base, const PlanChoice& choice) {
  StudyConfig study = base;
  study.positions = choice.candidate.positions;
  study.samples_per_position = choice.samples_per_position;
  for (std::size_t i = 0; i < study.sensors.size(); ++i) {
    SensorStudyConfig& s = study.sensors[i];
    s.method = choice.candidate.methods[i];
    if (s.integration) continue;  // the base's integration study (plan_candidates.h)
    if (s.kind == sim::SensorKind::kGyroscope) {
      s.reference = std::copysign(choice.candidate.turntable_rate_radps, s.reference);
      s.rig.both_directions = choice.candidate.both_senses;
    }
    // Under drift the full-noise bound is the full-weight fit's (README, "Drift").
    const bool drift = sim::CorrelatesPositions(PerSampleNoise(s, study.sample_rate_hz));
    s.weighting =
        s.method == Method::kNorm && drift ? Weighting::kFull : Weighting::kDiagonal;
  }
  Validate(study);
  return study;
}

std::vector<double> TargetBounds(const StudyConfig& study,
                                 std::span<const PlanTarget> targets) {
  const std::vector<CrlbRow> rows = StudyEstimatorRows(study);
  std::vector<double> bounds;
  for (const PlanTarget& target : targets) {
    double worst = 0.0;
    for (const int index : target.indices) {
      const ParameterLabel label = LabelOf(target.sensor, index);
      double bound = kInfinity;
      for (const CrlbRow& row : rows) {
        if (row.sensor == SensorName(target.sensor) &&
            row.label.parameter == label.parameter && row.label.axis == label.axis &&
            row.crlb_full_noise_std) {
          bound = *row.crlb_full_noise_std / label.si_to_display;
        }
      }
      worst = std::max(worst, bound);
    }
    bounds.push_back(worst);
  }
  return bounds;
}

}  // namespace mpcal::experiments
