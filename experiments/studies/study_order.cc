// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/study_order.h"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "estimators/base/config_error.h"
#include "experiments/output/summary.h"
#include "experiments/studies/sensor_setup.h"

namespace mpcal::experiments {
namespace {

// B_s of every sensor of `config`, its positions in the order they are listed.
std::vector<double> MeanBounds(const StudyConfig& config) {
  std::vector<double> means;
  for (const SensorStudyConfig& s : config.sensors) {
    const std::vector<CrlbRow> rows = BuildCrlbRows(s, SensorBoundsOf(config, s));
    double sum = 0.0;
    for (int j = 0; j < estimators::kNumParams; ++j) {
      const CrlbRow& r = rows[static_cast<std::size_t>(j)];
      if (!r.relative_crlb_full_noise_pct) {
        throw ConfigError(
            "study '" + config.name + "': mpcal order: " + std::string(r.sensor) + " " +
            std::string(r.label.parameter) + " " + std::string(r.label.axis) +
            " has no relative full-noise bound (unobservable, or its true "
            "value is 0), so the mean over the nine cannot rank orders");
      }
      sum += *r.relative_crlb_full_noise_pct;
    }
    means.push_back(sum / estimators::kNumParams);
  }
  return means;
}

// `work`'s positions (directions, and counts if any) set to `base`'s in `order`.
void Reorder(const sim::PositionSet& base, std::span<const int> order,
             sim::PositionSet& work) {
  if (order.size() != base.directions.size()) {
    throw std::invalid_argument("order: " + std::to_string(order.size()) +
                                " entries for " + std::to_string(base.directions.size()) +
                                " positions");
  }
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto from = static_cast<std::size_t>(order[k]);
    work.directions[k] = base.directions.at(from);
    if (!base.samples.empty()) work.samples[k] = base.samples[from];
  }
}

void RequireMonteCarlo(const StudyConfig& config) {
  if (config.kind() != StudyKind::kMonteCarlo) {
    throw ConfigError("study '" + config.name + "'" +
                      ": mpcal order takes a monte_carlo study (one "
                      "design point), not " +
                      std::string(StudyKindName(config.kind())));
  }
}

}  // namespace

std::vector<double> MeanRelativeFullNoiseBounds(const StudyConfig& config,
                                                std::span<const int> order) {
  StudyConfig work = config;
  Reorder(config.positions, order, work.positions);
  return MeanBounds(work);
}

SetOrder SearchStudyOrder(const StudyConfig& config,
                          const estimators::OrderSearchOptions& options) {
  RequireMonteCarlo(config);
  SetOrder result;
  result.positions = config.positions.name;
  result.count = static_cast<int>(config.positions.directions.size());
  result.samples_per_position = config.samples_per_position;
  const std::vector<double> reference = MeanBounds(config);
  StudyConfig work = config;
  const auto objective = [&](std::span<const int> order) {
    Reorder(config.positions, order, work.positions);
    const std::vector<double> b = MeanBounds(work);
    double j = 0.0;
    for (std::size_t s = 0; s < b.size(); ++s) j += b[s] / reference[s];
    return j / static_cast<double>(b.size());
  };
  result.search = estimators::SearchOrder(result.count, objective, options);
  result.listed_bounds = reference;
  result.searched_bounds =
      MeanRelativeFullNoiseBounds(config, result.search.searched.order);
  for (const estimators::EvaluatedOrder& r : result.search.random) {
    result.random_bounds.push_back(MeanRelativeFullNoiseBounds(config, r.order));
  }
  Reorder(config.positions, result.search.searched.order, work.positions);
  result.searched_directions = work.positions.directions;
  return result;
}

double StudyTotalTime(const StudyConfig& config) {
  if (!config.positions.samples.empty()) {
    throw ConfigError("study '" + config.name +
                      "': mpcal order --equal-time: the positions '" +
                      config.positions.name +
                      "' carry their own sample counts, so the study has no one dwell "
                      "to share out; give a set without a samples column");
  }
  const auto n = static_cast<double>(config.positions.directions.size());
  return n * (config.samples_per_position / config.sample_rate_hz + config.transition_s);
}

int EqualTimeSamples(double total_s, int n, double sample_rate_hz, double transition_s) {
  return static_cast<int>(std::floor((total_s / n - transition_s) * sample_rate_hz));
}

std::vector<SetOrder> SearchEqualTimeOrders(
    const StudyConfig& config, const std::vector<std::string>& specs,
    const estimators::OrderSearchOptions& options) {
  RequireMonteCarlo(config);
  const double total = StudyTotalTime(config);
  estimators::OrderSearchOptions searched = options;
  searched.random_orders = 0;
  std::vector<SetOrder> sets;
  for (const std::string& spec : specs) {
    StudyConfig c = config;
    try {
      c.positions = sim::MakePositionSet(spec);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("mpcal order --equal-time: ") + e.what());
    }
    if (!c.positions.samples.empty()) {
      throw ConfigError("mpcal order --equal-time: '" + spec +
                        "' carries its own sample counts; the dwell at equal time is "
                        "one N for every position");
    }
    const int n = static_cast<int>(c.positions.directions.size());
    c.samples_per_position =
        EqualTimeSamples(total, n, config.sample_rate_hz, config.transition_s);
    if (c.samples_per_position < 1) continue;
    sets.push_back(SearchStudyOrder(c, searched));
  }
  return sets;
}

}  // namespace mpcal::experiments
