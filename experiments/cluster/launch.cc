// SPDX-License-Identifier: BSD-3-Clause
#include <cstdlib>
#include <string>

#include "experiments/cluster/cluster.h"

namespace mpcal::experiments {

int LaunchedRanks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    const char* value = std::getenv(name);
    if (value == nullptr) continue;
    char* end = nullptr;
    const long n = std::strtol(value, &end, 10);
    if (end != value && *end == '\0' && n >= 1 && n <= (1 << 24))
      return static_cast<int>(n);
  }
  return 1;
}

}  // namespace mpcal::experiments
