// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A published table of relative RMS errors, e.g. [Paper, Table 1]: a CSV with the
// header sensor,parameter,axis,relative_rms_pct and one row per cell.

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "sim/sensor_truth.h"

namespace mpcal::experiments {

struct PublishedCell {
  sim::SensorKind sensor = sim::SensorKind::kAccelerometer;
  int parameter = 0;  // index into xi
  double relative_rms_pct = 0.0;
  int line = 0;  // in the file, for messages
};

// Reads and checks the table (known sensor, parameter and axis names, a finite
// value > 0, no cell twice). Throws ConfigError naming the file, line and field.
std::vector<PublishedCell> ReadPublishedTable(const std::filesystem::path& path);
// The same from a stream; `source` names it in messages.
std::vector<PublishedCell> ReadPublishedTable(std::istream& in,
                                              const std::string& source);

}  // namespace mpcal::experiments
