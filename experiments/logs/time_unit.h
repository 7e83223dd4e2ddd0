// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The unit of a log's time column, and the one conversion of its timestamps to
// seconds. Given (--time-unit), declared by the header ("timestamp [ns]"), or
// detected from the median period between rows, dt (in the column's own numbers):
//
//   seconds      when 1/dt is a plausible IMU rate (kMinRateHz .. kMaxRateHz): a
//                log in seconds, the documented form, stays one
//   ms, us, ns   else the one that puts 1/(dt f_u) within [5 Hz, 5 kHz) (three
//                decades: at most one does), else the first that puts it within
//                the plausible rates
//
// so 0.01 is 100 Hz in s, 10 is 100 Hz in ms, 500 is 2 kHz in us and 5e6 (EuRoC's
// 1403636579758555392, ...) 200 Hz in ns. A period no unit makes plausible is refused,
// naming --time-unit; so is a given or declared unit that makes it implausible.

#include <optional>
#include <string>
#include <string_view>

namespace mpcal::experiments {

enum class TimeUnit { kSeconds, kMilliseconds, kMicroseconds, kNanoseconds };

// "s" | "ms" | "us" | "ns".
std::string_view TimeUnitName(TimeUnit unit);
// f_u: the seconds of one unit.
double SecondsPerUnit(TimeUnit unit);
// The unit a header names: s, ms, us (or µs), ns; none for any other text.
std::optional<TimeUnit> TimeUnitNamed(std::string_view text);

// The rates an IMU log may have [Hz].
inline constexpr double kMinRateHz = 1.0;
inline constexpr double kMaxRateHz = 1e5;

// Where a log's time unit came from.
enum class TimeUnitOrigin { kGiven, kHeader, kDetected };

struct LogTimeUnit {
  TimeUnit unit = TimeUnit::kSeconds;
  TimeUnitOrigin origin = TimeUnitOrigin::kDetected;
};

// The unit for a median period `period` (> 0, in the column's numbers): `declared`
// (given or from the header) checked, or detected as above. Throws ConfigError
// "<source>: ..." naming the period, the rate and --time-unit when the rate is
// implausible or no unit makes it plausible.
LogTimeUnit ResolveTimeUnit(double period, const std::optional<LogTimeUnit>& declared,
                            const std::string& source);

// "ns (from the header)", "ms (detected from the median period)", "s (--time-unit)".
std::string TimeUnitText(const LogTimeUnit& unit);

}  // namespace mpcal::experiments
