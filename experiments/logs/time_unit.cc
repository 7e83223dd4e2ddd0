// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/time_unit.h"

#include <array>

#include "estimators/base/config_error.h"
#include "estimators/base/number_text.h"

namespace mpcal::experiments {
namespace {

constexpr std::array<TimeUnit, 4> kUnits = {TimeUnit::kSeconds, TimeUnit::kMilliseconds,
                                            TimeUnit::kMicroseconds,
                                            TimeUnit::kNanoseconds};

// The band of rates that picks one unit below seconds: three decades wide.
constexpr double kBandLowHz = 5.0;
constexpr double kBandHighHz = 5e3;

bool Plausible(double rate_hz) { return rate_hz >= kMinRateHz && rate_hz <= kMaxRateHz; }

double RateOf(double period, TimeUnit unit) {
  return 1.0 / (period * SecondsPerUnit(unit));
}

std::optional<TimeUnit> Detect(double period) {
  if (Plausible(RateOf(period, TimeUnit::kSeconds))) return TimeUnit::kSeconds;
  for (std::size_t k = 1; k < kUnits.size(); ++k) {
    const double rate = RateOf(period, kUnits[k]);
    if (rate >= kBandLowHz && rate < kBandHighHz) return kUnits[k];
  }
  for (std::size_t k = 1; k < kUnits.size(); ++k) {
    if (Plausible(RateOf(period, kUnits[k]))) return kUnits[k];
  }
  return std::nullopt;
}

std::string PlausibleRange() {
  return NumberText(kMinRateHz) + " Hz to " + NumberText(kMaxRateHz / 1e3) + " kHz";
}

}  // namespace

std::string_view TimeUnitName(TimeUnit unit) {
  switch (unit) {
    case TimeUnit::kSeconds:
      return "s";
    case TimeUnit::kMilliseconds:
      return "ms";
    case TimeUnit::kMicroseconds:
      return "us";
    case TimeUnit::kNanoseconds:
      return "ns";
  }
  return "s";
}

double SecondsPerUnit(TimeUnit unit) {
  switch (unit) {
    case TimeUnit::kSeconds:
      return 1.0;
    case TimeUnit::kMilliseconds:
      return 1e-3;
    case TimeUnit::kMicroseconds:
      return 1e-6;
    case TimeUnit::kNanoseconds:
      return 1e-9;
  }
  return 1.0;
}

std::optional<TimeUnit> TimeUnitNamed(std::string_view text) {
  if (text == "\xC2\xB5s" || text == "\xCE\xBCs") return TimeUnit::kMicroseconds;
  for (const TimeUnit unit : kUnits) {
    if (text == TimeUnitName(unit)) return unit;
  }
  return std::nullopt;
}

LogTimeUnit ResolveTimeUnit(double period, const std::optional<LogTimeUnit>& declared,
                            const std::string& source) {
  const std::string median = source + ": the median period between rows is " +
                             NumberText(period) + " in the time column's numbers";
  if (declared) {
    const double rate = RateOf(period, declared->unit);
    if (Plausible(rate)) return *declared;
    throw ConfigError(median + ", a rate of " + NumberText(rate) + " Hz in " +
                      TimeUnitText(*declared) + ": not a plausible IMU rate (" +
                      PlausibleRange() + "); give the time column's unit with " +
                      "--time-unit s|ms|us|ns");
  }
  if (const std::optional<TimeUnit> unit = Detect(period)) {
    return {.unit = *unit, .origin = TimeUnitOrigin::kDetected};
  }
  throw ConfigError(median +
                    ": no time unit (s, ms, us, ns) makes it a plausible IMU "
                    "rate (" +
                    PlausibleRange() +
                    "); is the first column the time? Give its unit with --time-unit "
                    "s|ms|us|ns, or the columns with --columns");
}

std::string TimeUnitText(const LogTimeUnit& unit) {
  const std::string name(TimeUnitName(unit.unit));
  switch (unit.origin) {
    case TimeUnitOrigin::kGiven:
      return name + " (--time-unit)";
    case TimeUnitOrigin::kHeader:
      return name + " (from the header)";
    case TimeUnitOrigin::kDetected:
      return name + " (detected from the median period)";
  }
  return name;
}

}  // namespace mpcal::experiments
