// SPDX-License-Identifier: BSD-3-Clause
// JoinMpiJob of `mpcal`, which links no MPI (`mpcal-mpi` links mpi_job.cc's).
#include <string>

#include "estimators/base/config_error.h"
#include "experiments/cluster/cluster.h"

namespace mpcal::experiments {

std::unique_ptr<MpiJob> JoinMpiJob() {
  const int ranks = LaunchedRanks();
  if (ranks <= 1) return nullptr;
  throw ConfigError(
      "this mpcal was built without MPI, but the launcher started it as one of " +
      std::to_string(ranks) +
      " ranks: each would run the whole study into the same folder. Launch mpcal-mpi, "
      "the MPI build (package mpcal-mpi; from source: apt-get install libopenmpi-dev "
      "openmpi-bin, cmake -DMPCAL_WITH_MPI=ON), run mpcal as one process, or give each "
      "process a shard (--shard I/N, then mpcal merge)");
}

}  // namespace mpcal::experiments
