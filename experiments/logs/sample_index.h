// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Logs without times: rows counted by a sample index at a known rate R
// (--sample-rate-hz), as some toolkits record a session (imucal's "n_samples").
//
//   an index column     t_k = n_k / R   n_k integers, each exactly 1 more than the
//                                       one before (a gap or a repeat is refused:
//                                       a log with dropped samples needs its times)
//   no time column      t_k = k / R     k the row, from 0 (a spec of three axes)
//
// Without R, a column named as an index (IsSampleIndexName) is refused as a time,
// naming --sample-rate-hz. An unnamed column that counts 0, 1, 2, ... is read as
// times (seconds at 1 Hz, or milliseconds at 1 kHz with --time-unit ms): a name is
// the only sign of an index that times do not also give.

#include <optional>
#include <string>
#include <string_view>

#include "experiments/logs/recorded_log.h"

namespace mpcal::experiments {

// The rates --sample-rate-hz takes [Hz] (those of time_unit.h).
double CheckedSampleRate(double rate_hz);

// A header name a sample index goes by (any case): n, n_samples, n_sample, sample,
// samples, sample_index, sample_nr, sample_number, index, idx, counter.
bool IsSampleIndexName(std::string_view name);

// The problem of index `value` after `previous` (none for the first row): "" when it
// is an integer 1 more than previous, else what is wrong ("'0.005' is not an
// integer ...", "a gap: 3 samples missing ...", "a repeat ...", "goes back ...").
std::string SampleIndexProblem(double value, std::string_view text,
                               std::optional<double> previous, int previous_line);

// The flags that say how the rows get their times, against the log's time column
// (its columns resolved, its rows not yet read). Throws ConfigError: a rate outside
// CheckedSampleRate's; a rate with a time unit (naming both flags); a rate with a
// time column whose header unit is one of time ("<source>:<line>: ...", naming the
// column, its unit and --sample-rate-hz); no rate and no time unit for a column
// named as a sample index (naming --sample-rate-hz).
void CheckLogTiming(const RecordedLog& log, const LogTiming& timing,
                    const std::string& source, int line);

}  // namespace mpcal::experiments
