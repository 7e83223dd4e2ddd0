// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Numbers as the CSV tables print them: "%.9g" (nine significant digits: the Monte
// Carlo statistics are resolved to far fewer, and the same value always prints the
// same text), "" when absent or not finite (an empty CSV cell: not applicable).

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

// A number computed for a person to read (a message, report.md, the terminal), by one
// rule: four significant digits, the integer part never cut, no float noise and no
// "-0" ("0.78" for 0.7800000000000011, "100" for 100.00000000009095, "32768" for
// 32768.4, "8174" for 8173.87); the exponent form below 1e-4 and from 1e6
// ("1.235e+06", "1e-09"); "nan", "inf", "-inf". A value the user typed is echoed
// by NumberText (number_text.h) instead, every digit of it.
std::string ReadableNumber(double value);
// A value beside its standard deviation `sigma`, written to the decimal place of the
// second significant digit of sigma [GUM, 7.2.6], trailing zeros kept: 32803.4213
// with sigma 0.2031 reads "32803.42", the sigma itself (value = sigma) "0.20". A sigma
// that is 0 or not finite leaves the value to ReadableNumber's rule.
std::string ReadableNumber(double value, double sigma);

// `value` rounded to `digits` significant decimal digits (the double nearest that
// decimal): 100.00000000009095 at 8 digits is 100.
double RoundedToSignificant(double value, int digits);
// The coarsest decimal step 10^-d, d = 0 .. max_decimals, of which every value is a
// multiple (to 1e-3 of the step: the rounding of reading a decimal text): the
// resolution the text they were read from carries, 1e-4 for "12.3456" and "0.01";
// 10^-max_decimals when none is coarser.
double DecimalResolution(std::span<const double> values, int max_decimals);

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
