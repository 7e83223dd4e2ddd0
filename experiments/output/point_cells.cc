// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/output/point_cells.h"

#include <array>
#include <utility>

#include "estimators/base/number_format.h"

namespace mpcal::experiments {
namespace {

// The parameters a multi-point report shows: one of each kind.
constexpr std::array<std::pair<std::string_view, std::string_view>, 3> kKeyParameters = {
    {{"scale_factor", "x"}, {"bias", "x"}, {"nonorthogonality", "zx"}}};

constexpr std::array<std::string_view, 3> kKeyNames = {"SF_x", "b_x", "θ_zx"};

// The row of a key parameter of `sensor`, if the rows hold it.
const SummaryRow* KeyRow(const std::vector<SummaryRow>& rows, std::string_view sensor,
                         std::size_t key) {
  const auto& [parameter, axis] = kKeyParameters[key];
  for (const SummaryRow& r : rows) {
    if (r.bound.sensor == sensor && r.bound.label.parameter == parameter &&
        r.bound.label.axis == axis) {
      return &r;
    }
  }
  return nullptr;
}

std::string RmsAndBound(const std::optional<double>& rms,
                        const std::optional<double>& bound) {
  return ThreeDigits(rms) + " (" + ThreeDigits(bound) + ")";
}

}  // namespace

std::string KeyParameterCells(const std::vector<SummaryRow>& rows,
                              std::string_view sensor) {
  std::string cells;
  for (std::size_t k = 0; k < kKeyParameters.size(); ++k) {
    if (const SummaryRow* r = KeyRow(rows, sensor, k)) {
      cells += " | " + RmsAndBound(r->relative_rms_pct, r->bound.relative_crlb_pct);
    }
  }
  return cells;
}

std::string KeyParameterAbsoluteHeader(const std::vector<SummaryRow>& rows,
                                       std::string_view sensor) {
  std::string cells;
  for (std::size_t k = 0; k < kKeyParameters.size(); ++k) {
    if (const SummaryRow* r = KeyRow(rows, sensor, k)) {
      cells.append(" | ").append(kKeyNames[k]);
      if (r->bound.label.unit != "1") cells.append(", ").append(r->bound.label.unit);
    }
  }
  return cells;
}

std::string KeyParameterAbsoluteCells(const std::vector<SummaryRow>& rows,
                                      std::string_view sensor) {
  std::string cells;
  for (std::size_t k = 0; k < kKeyParameters.size(); ++k) {
    if (const SummaryRow* r = KeyRow(rows, sensor, k)) {
      cells += " | " + RmsAndBound(r->rms_error, r->bound.crlb_std);
    }
  }
  return cells;
}

std::string JointYieldCell(const SensorStudyConfig& sensor,
                           const SensorAccumulator& accumulator) {
  const std::int64_t trials = accumulator.ok() + accumulator.failed();
  if (!sensor.has_spec() || trials == 0) return "–";
  const Yield y = BinomialYield(accumulator.all_within_spec, trials);
  return ThreeDigits(y.pct) + " (" + ThreeDigits(y.ci_low_pct) + " – " +
         ThreeDigits(y.ci_high_pct) + ")";
}

}  // namespace mpcal::experiments
