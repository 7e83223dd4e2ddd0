// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/output/crlb_table.h"

#include <algorithm>
#include <sstream>
#include <utility>

#include "estimators/base/number_format.h"
#include "experiments/output/report.h"

namespace mpcal::experiments {
namespace {

// A row of aligned columns: each cell padded to its width in characters (UTF-8 code
// points, so that "–" takes one), one space between.
using Cells = std::vector<std::pair<std::string, int>>;
std::string AlignedRow(const Cells& cells) {
  std::string row;
  for (const auto& [text, width] : cells) {
    row += text;
    const auto chars = std::count_if(text.begin(), text.end(),
                                     [](char c) { return (c & 0xC0) != 0x80; });
    row.append(static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, width - chars + 1)),
               ' ');
  }
  row.back() = '\n';
  return row;
}

// The leading cells of a point, each as wide as its column's widest cell, before
// the rest of a row.
struct Leading {
  std::span<const std::string> names;
  std::vector<int> widths;

  Leading(std::span<const std::string> column_names, std::span<const BoundTable> points)
      : names(column_names) {
    for (std::size_t k = 0; k < names.size(); ++k) {
      std::size_t width = names[k].size();
      for (const BoundTable& p : points) width = std::max(width, p.cells.at(k).size());
      widths.push_back(static_cast<int>(width));
    }
  }
  Cells Row(std::span<const std::string> cells, Cells rest) const {
    Cells row;
    for (std::size_t k = 0; k < cells.size(); ++k) row.emplace_back(cells[k], widths[k]);
    row.insert(row.end(), rest.begin(), rest.end());
    return row;
  }
};

// A point's cells as a person reads them: "0.1, mspm".
std::string Joined(std::span<const std::string> cells) {
  std::string text;
  for (const std::string& cell : cells) text += (text.empty() ? "" : ", ") + cell;
  return text;
}

std::string CriterionCell(const std::optional<estimators::DesignCriteria>& c,
                          double estimators::DesignCriteria::*member) {
  return ReadableCell(c ? std::optional<double>((*c).*member) : std::nullopt);
}

// What the table holds: the design point, or every point of a study of several.
std::string CrlbHead(const StudyConfig& config, std::span<const std::string> leading,
                     std::size_t points) {
  std::ostringstream s;
  if (leading.empty()) {
    s << "Cramér–Rao bound, positions " << config.positions.name << " ("
      << config.positions.directions.size() << "), " << SampleCountText(config);
  } else {
    s << "Cramér–Rao bound at each of the " << points << " points of "
      << StudyKindName(config.kind()) << " study " << config.name << " (first column"
      << (leading.size() > 1 ? "s" : "");
    for (std::size_t k = 0; k < leading.size(); ++k) {
      s << (k ? ", " : ": ") << leading[k];
    }
    s << ")";
  }
  s << "\ncrlb_std: under white noise alone; full_noise_std: under the sensor's whole "
       "noise model (drift, turn-on bias), the same when nothing correlates the "
       "positions\n\n";
  return s.str();
}

}  // namespace

std::string RenderCrlbTable(const StudyConfig& config,
                            std::span<const std::string> leading_names,
                            std::span<const BoundTable> points) {
  const Leading lead(leading_names, points);
  std::ostringstream s;
  s << CrlbHead(config, leading_names, points.size());
  s << AlignedRow(lead.Row(leading_names, {{"sensor", 14},
                                           {"parameter", 17},
                                           {"axis", 4},
                                           {"true", 12},
                                           {"unit", 4},
                                           {"crlb_std", 14},
                                           {"rel_crlb_%", 10},
                                           {"full_noise_std", 14},
                                           {"rel_full_%", 10},
                                           {"observable", 0}}));
  for (const BoundTable& p : points) {
    for (const CrlbRow& r : p.rows) {
      const bool offset = r.label.parameter == "bias";  // no relative error: SensorTable
      s << AlignedRow(lead.Row(
          p.cells, {{std::string(r.sensor), 14},
                    {std::string(r.label.parameter), 17},
                    {std::string(r.label.axis), 4},
                    {ReadableCell(r.true_value), 12},
                    {std::string(r.label.unit), 4},
                    {ReadableCell(r.crlb_std), 14},
                    {offset ? "–" : ThreeDigits(r.relative_crlb_pct), 10},
                    {ReadableCell(r.crlb_full_noise_std), 14},
                    {offset ? "–" : ThreeDigits(r.relative_crlb_full_noise_pct), 10},
                    {std::string(ObservabilityName(r.observability)), 0}}));
    }
  }
  s << "\nDesign scores (scaled information, estimators/design/design_scores.h; A "
       "smaller, D "
       "and E larger is better)\n\n";
  s << AlignedRow(lead.Row(leading_names, {{"sensor", 14},
                                           {"method", 6},
                                           {"positions", 9},
                                           {"rank", 4},
                                           {"D", 14},
                                           {"A", 14},
                                           {"E", 14},
                                           {"condition", 0}}));
  using estimators::DesignCriteria;
  for (const BoundTable& p : points) {
    for (const CriteriaRow& r : p.criteria) {
      const auto& c = r.scores.criteria;
      s << AlignedRow(
          lead.Row(p.cells, {{std::string(r.sensor), 14},
                             {std::string(r.method), 6},
                             {std::to_string(r.positions), 9},
                             {std::to_string(r.scores.rank), 4},
                             {CriterionCell(c, &DesignCriteria::d), 14},
                             {CriterionCell(c, &DesignCriteria::a), 14},
                             {CriterionCell(c, &DesignCriteria::e), 14},
                             {CriterionCell(c, &DesignCriteria::condition_number), 0}}));
      if (!r.scores.unobservable.empty()) {
        s << "  " << Joined(p.cells) << (p.cells.empty() ? "" : ": ") << r.sensor << " ("
          << r.method << "): not identifiable; unobservable:";
        for (std::string_view name : r.scores.unobservable) s << ' ' << name;
        s << '\n';
      }
    }
  }
  return s.str();
}

}  // namespace mpcal::experiments
