// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Numbers as the tables print them: "%.9g" (nine significant digits: the Monte Carlo
// statistics are resolved to far fewer, and the same value always prints the same
// text), "" when absent or not finite (an empty CSV cell: not applicable).

#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>

namespace mpcal {

std::string FormatNumber(const std::optional<double>& value);
// A number as a readable table (Markdown) shows it: three significant digits ("%.3g":
// a relative RMS, a position error), "–" when absent. Also the ends of a range in a
// message ("must be within [1e-09, 1e+06]").
std::string ThreeDigits(const std::optional<double>& value);

// A CSV header: the column names joined by commas, then a line end. Every table
// lists its columns as an array of names, one literal each, so that a column can be
// found by searching for its name.
void WriteCsvHeader(std::ostream& out, std::span<const std::string_view> columns);

// A text cell of a CSV file: as it is, or (RFC 4180) in double quotes with each quote
// doubled when it holds a comma, a quote or a line end, so that every row keeps the
// header's columns.
std::string CsvText(std::string_view text);

// The standard normal 0.975 quantile: the half-width factor of a 95 % interval.
inline constexpr double kZ95 = 1.959963984540054;

}  // namespace mpcal
