// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/internal/observation_checks.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "estimators/base/number_text.h"
#include "estimators/model/unit_vector.h"

namespace mpcal::estimators {
namespace {

// Messages are formatted only on failure: constructing a stream costs microseconds
// and takes the global locale lock, which would serialise the trial loop.
template <typename... Parts>
std::optional<Estimate> Invalid(const Parts&... parts) {
  std::ostringstream m;
  (m << ... << parts);
  return FailedEstimate(Status::kInvalidInput, m.str());
}

std::optional<Estimate> CheckOne(const StaticObservation& o, std::size_t i,
                                 bool need_direction) {
  if (!o.mean.allFinite()) {
    return Invalid("position ", i, ": mean reading ", VectorText(o.mean),
                   " is not finite");
  }
  if (o.sample_count < 1) {
    return Invalid("position ", i, ": sample_count ", o.sample_count, " must be >= 1");
  }
  if (!std::isfinite(o.sigma) || o.sigma <= 0.0) {
    return Invalid("position ", i, ": per-sample sigma ", NumberText(o.sigma),
                   " must be finite and > 0");
  }
  if (!need_direction) return std::nullopt;
  if (!o.direction) {
    return Invalid("position ", i,
                   ": the method needs a known direction and none is given");
  }
  if (!IsUnitVector(*o.direction)) {
    return Invalid("position ", i, ": direction ", VectorText(*o.direction),
                   " must be a finite unit vector (| |u| - 1 | <= ",
                   NumberText(kUnitVectorTolerance), ")");
  }
  return std::nullopt;
}

// Whether CheckOne passes every observation: the same tests in one pass, without a
// branch or a message per test (a study's trials nearly always pass; CheckOne then
// finds the first that fails and names it). sigma > 0 and <= DBL_MAX is finite and
// > 0.
bool AllUsable(std::span<const StaticObservation> observations, bool need_directions) {
  bool usable = true;
  for (const StaticObservation& o : observations) {
    usable &= o.mean.allFinite() & (o.sample_count >= 1) & (o.sigma > 0.0) &
              (o.sigma <= std::numeric_limits<double>::max());
    if (need_directions) usable &= o.direction && IsUnitVector(*o.direction);
  }
  return usable;
}

}  // namespace

std::optional<Estimate> CheckObservations(std::span<const StaticObservation> observations,
                                          double K,
                                          const ObservationRequirements& needs) {
  if (!std::isfinite(K) || K <= 0.0) {
    return Invalid("reference magnitude K = ", NumberText(K), " must be finite and > 0");
  }
  if (static_cast<int>(observations.size()) < needs.min_positions) {
    return Invalid(observations.size(), " positions given; the method needs at least ",
                   needs.min_positions);
  }
  if (AllUsable(observations, needs.need_directions)) return std::nullopt;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    if (auto bad = CheckOne(observations[i], i, needs.need_directions)) return bad;
  }
  return std::nullopt;
}

}  // namespace mpcal::estimators
